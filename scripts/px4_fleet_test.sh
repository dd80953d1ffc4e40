#!/usr/bin/env bash
# `hilsim run SCENARIO --px4 BUILD` launches a fleet of three unmodified PX4
# SITL instances (-i 0..2, one working directory and log each); a node-mavlink
# ground station that answers every sender (as QGroundControl) hears all
# three on their own ports 18570..18572, uploads a mission to each, arms
# them and follows them until all have landed. Meanwhile the live view's
# vehicle list (GET /api/state) must show each PX4 armed and in MISSION,
# from the telemetry instance the launcher adds to each PX4 (UDP 17570+N).
#
# usage: px4_fleet_test.sh HILSIM_BUILD_DIR
# needs HILSIM_PX4_BUILD (docs/autopilots/px4.md); without it: exit 77 (ctest: skipped)
set -u
build=$1
src=$(cd "$(dirname "$0")/.." && pwd)
px4=${HILSIM_PX4_BUILD:-}
if [ -z "$px4" ]; then
  echo "SKIP: HILSIM_PX4_BUILD is not set (a PX4 build: <PX4-Autopilot>/build/px4_sitl_default; see docs/autopilots/px4.md)"
  exit 77
fi
work=$(mktemp -d)
core=
cleanup() {
  [ -n "$core" ] && kill -INT "$core" 2>/dev/null
  wait 2>/dev/null
  [ "${KEEP:-}" = 1 ] || rm -rf "$work"
}
trap cleanup EXIT
cd "$work"
cat > fleet.yaml <<YAML
scenario: {name: px4-fleet, sim_rate_hz: 250, sync: lockstep, speed: 1, seed: 9, duration_s: 600}
vehicles:
  - {name: uav, model: x500, count: 3, formation: {shape: line, spacing_m: 6}, companion: none, link: {kind: px4-sitl}}
ground_stations: []
YAML
node "$src/tools/gcs/mission_gcs.js" --port 14550 --vehicles 1,2,3 --side 12 --alt 8 --timeout 240 --land land \
  --reply all > gcs.jsonl 2> gcs.log &
gcs=$!
web_port=$(/usr/bin/python3 "$src/scripts/vehicle_list.py" free-port)
"$build/apps/hilsim" run fleet.yaml --px4 "$px4" --px4-out "$work/px4" --web "127.0.0.1:$web_port" > core.txt 2> core.log &
core=$!
/usr/bin/python3 "$src/scripts/vehicle_list.py" poll "$web_port" > states.jsonl 2> poll.log &
poller=$!
wait "$gcs"
status=$?
kill "$poller" 2>/dev/null
kill -INT "$core"; wait "$core"; core_status=$?; core=
cat gcs.jsonl
grep heard gcs.log
grep "PX4 -i" core.log
[ $status -eq 0 ] || { echo "FAIL: not every vehicle flew its mission"; tail -5 core.log; for d in px4/*/; do echo "--- $d"; grep -v "param\]\|curr:" "$d/px4.log" | tail -8; done; exit 1; }
[ $core_status -eq 0 ] || { echo "FAIL: hilsim run exited with $core_status"; exit 1; }
for i in 0 1 2; do
  grep -q "heard 127.0.0.1:$((18570 + i))" gcs.log || { echo "FAIL: PX4 -i $i never heard on 1857$i"; exit 1; }
  [ -s "px4/uav$((i + 1))/px4.log" ] || { echo "FAIL: no log for uav$((i + 1))"; exit 1; }
done
/usr/bin/python3 "$src/scripts/vehicle_list.py" check states.jsonl --mode MISSION --names uav1,uav2,uav3 || exit 1
if pgrep -f "$px4/bin/px4 -d" >/dev/null; then echo "FAIL: a PX4 is still running after hilsim stopped"; exit 1; fi
echo "ok: hilsim launched three PX4 SITL instances, each flew its mission and the vehicle list showed it"
