#!/usr/bin/env bash
# PX4 SITL takes off to MIS_TAKEOFF_ALT (2.5 m) on hilsim (or jMAVSim) and
# holds; a node-mavlink ground station (tools/gcs/takeoff_hold.js) records
# the altitude PX4 reports (GLOBAL_POSITION_INT.relative_alt, on PX4's clock
# = sim time) over a 90 s window after 15 s of settling, and every home move.
# Then PX4's own log of the flight (ULog) over the same window:
# scripts/px4_ulog_summary.py (the hover thrust PX4 learned, the estimator's
# innovations and test ratios, home moves in flight). Two JSON lines on
# stdout. For docs/fidelity.md; not a test.
#
# usage: HILSIM_PX4_BUILD=<build> scripts/px4_takeoff_hold.sh SPEED [MODEL] [PX4_ENV_FILE]
# HOLD_SIM=jmavsim HILSIM_JMAVSIM=<jMAVSim>/out/production: the same with
# jMAVSim (-r 250 -lockstep -no-gui; MODEL and HOLD_SENSORS do not apply).
# HOLD_SENSORS='{gps: {vertical_gm_stddev_m: 0}}' overrides the vehicle's sensors
# (e.g. to take one error source out); KEEP=1 keeps the run's directory (PX4's
# ULog under px4/log/) and prints its path; HOLD_ULOG=FILE copies the flight's ULog there.
set -u
speed=${1:?speed factor} model=${2:-iris} envf=${3:-}
src=$(cd "$(dirname "$0")/.." && pwd)
PX4=${HILSIM_PX4_BUILD:?set HILSIM_PX4_BUILD to a px4_sitl_default build}
B=${HILSIM_BUILD:-$src/build}/apps
sim=${HOLD_SIM:-hilsim}
case "$sim" in
  hilsim) ;;
  jmavsim) [ -f "${HILSIM_JMAVSIM:-}/jmavsim_run.jar" ] || { echo "set HILSIM_JMAVSIM to jMAVSim's out/production" >&2; exit 2; } ;;
  *) echo "HOLD_SIM must be hilsim or jmavsim, not '$sim'" >&2; exit 2 ;;
esac
out=$(mktemp -d)
trap 'pkill -KILL -f "$PX4/bin/px4 -d -i 0" 2>/dev/null; pkill -KILL -f jmavsim_run.jar 2>/dev/null; if [ "${KEEP:-}" = 1 ]; then echo "kept $out" >&2; else rm -rf "$out"; fi' EXIT
mkdir -p "$out/px4"; cd "$out"; ln -s "$PX4/etc" px4/etc
cat > s.yaml <<YAML
scenario: {name: hold, sim_rate_hz: 250, sync: lockstep, speed: $speed, seed: 3, duration_s: 600}
vehicles:
  - {name: v, model: $model, companion: none, link: {kind: px4-sitl}${HOLD_SENSORS:+, sensors: $HOLD_SENSORS}}
ground_stations: []
YAML
node "$src/tools/gcs/takeoff_hold.js" --settle 15 --hold 90 --timeout 240 > hold.json 2> hold.log &
g=$!
if [ "$sim" = hilsim ]; then
  "$B/hilsim" run s.yaml > core.txt 2> core.log &
else
  "$src/scripts/jmavsim_run.sh" "$speed" > "$out/core.log" 2>&1 &
fi
c=$!
sleep 1.5
(cd px4; if [ -n "$envf" ]; then set -a; . "$envf"; set +a; fi
 PX4_SIM_SPEED_FACTOR=$speed PX4_SYS_AUTOSTART=10016 PX4_SIM_MODEL=none_iris exec "$PX4/bin/px4" -d -i 0 "$PX4/etc" > px4.log 2>&1) &
wait $g
pkill -KILL -f "$PX4/bin/px4 -d -i 0"
kill -INT $c 2>/dev/null; sleep 0.5; kill -KILL $c 2>/dev/null; wait $c 2>/dev/null
cat hold.json
# the flight's log: the largest (a disarm before takeoff leaves short ones)
ulg=$(ls -S px4/log/*/*.ulg 2>/dev/null | head -1)
[ -n "$ulg" ] && /usr/bin/python3 "$src/scripts/px4_ulog_summary.py" "$ulg"
[ -n "$ulg" ] && [ -n "${HOLD_ULOG:-}" ] && cp "$ulg" "$HOLD_ULOG"
