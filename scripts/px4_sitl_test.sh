#!/usr/bin/env bash
# A real, unmodified PX4 SITL flies a hilsim scenario: hilsim's core in
# lockstep, PX4 started as a user starts it (PX4_SYS_AUTOSTART=10016,
# none_iris, `px4 -d -i N` from a scratch directory), and a node-mavlink
# ground station on UDP 14550 that answers only the FIRST address it hears
# (as pymavlink's udpin does): it must reach PX4 itself, upload a mission
# (takeoff, 15 m square at 10 m, land), arm, and see every item reached.
#
# With WORLD=FILE (e.g. obstacles.xml) the vehicle flies in that world
# (in-process) and the run must end without a collision.
#
# usage: [WORLD=FILE] px4_sitl_test.sh HILSIM_BUILD_DIR MODEL [PX4_ENV_FILE]
# needs HILSIM_PX4_BUILD=<PX4-Autopilot>/build/px4_sitl_default (docs/autopilots/px4.md);
# without it: exit 77, which ctest reports as skipped, never as passed.
set -u
build=$1 model=$2 envfile=${3:-}
instance=7                      # PX4 -i 7: TCP 4567, sysid 8, MAVLink UDP 18577 -> 14550
. "$(dirname "$0")/px4_test_common.sh"
cd "$work"
mkdir px4
ln -s "$px4/etc" px4/etc
cat > scenario.yaml <<YAML
scenario: {name: px4-test, sim_rate_hz: 250, sync: lockstep, speed: 2, seed: 5, duration_s: 400}
environment:
  wind: {mean_ned_m_s: [1.5, 0.5, 0.0], turbulence: {enabled: true, wind_speed_20ft_m_s: 2.0}}
vehicles:
  - {name: uav, model: $model, instance: $instance, companion: none, link: {kind: px4-sitl}}
ground_stations: []
YAML
[ -n "${WORLD:-}" ] && echo "world: {file: $WORLD}" >> scenario.yaml
node "$src/tools/gcs/mission_gcs.js" --port 14550 --vehicles $((instance + 1)) --side 15 --alt 10 \
  --timeout 150 --land land --reply first > gcs.jsonl 2> gcs.log &
gcs=$!
"$build/apps/hilsim" run scenario.yaml > core.txt 2> core.log &
core=$!
pids+=("$core")
sleep 0.5
(
  cd px4
  if [ -n "$envfile" ]; then set -a; . "$envfile"; set +a; fi
  PX4_SYS_AUTOSTART=10016 PX4_SIM_MODEL=none_iris exec "$px4/bin/px4" -d -i $instance "$px4/etc" > px4.log 2>&1
) &
pids+=("$!")
wait "$gcs"
status=$?
echo "ground station: $(cat gcs.jsonl)"
grep "heard" gcs.log
if [ $status -ne 0 ]; then
  echo "--- PX4 (last lines) ---"; grep -v "param\]\|curr:" px4/px4.log | tail -15
  echo "--- hilsim ---"; tail -5 core.log
  exit 1
fi
# the first sender it heard must be PX4's own MAVLink port, not hilsim
grep -q "heard 127.0.0.1:$((18570 + instance))" gcs.log || { echo "FAIL: the GCS did not hear PX4's port $((18570 + instance))"; exit 1; }
[ "$(grep -c heard gcs.log)" -eq 1 ] || { echo "FAIL: the GCS heard more than one sender"; exit 1; }
if [ -n "${WORLD:-}" ]; then
  kill -INT "$core" 2>/dev/null
  wait "$core" 2>/dev/null
  grep -E "world|impacts" core.txt
  grep -q "impacts 0," core.txt || { echo "FAIL: a collision in $WORLD"; grep collision core.log | head -5; exit 1; }
fi
echo "ok: PX4 SITL flew the mission ($model${WORLD:+ in $WORLD})"
