#!/usr/bin/env bash
# PX4 SITL takes off to MIS_TAKEOFF_ALT (2.5 m) on hilsim and holds; a
# node-mavlink ground station (tools/gcs/takeoff_hold.js) records the
# altitude PX4 reports (GLOBAL_POSITION_INT.relative_alt, on PX4's clock =
# sim time) over a 90 s window after 15 s of settling, and every home move.
# One JSON line on stdout. For docs/fidelity.md; not a test.
#
# usage: HILSIM_PX4_BUILD=<build> scripts/px4_takeoff_hold.sh SPEED [MODEL] [PX4_ENV_FILE]
set -u
speed=${1:?speed factor} model=${2:-iris} envf=${3:-}
src=$(cd "$(dirname "$0")/.." && pwd)
PX4=${HILSIM_PX4_BUILD:?set HILSIM_PX4_BUILD to a px4_sitl_default build}
B=${HILSIM_BUILD:-$src/build}/apps
out=$(mktemp -d)
trap 'pkill -KILL -f "$PX4/bin/px4 -d -i 0" 2>/dev/null; rm -rf "$out"' EXIT
mkdir -p "$out/px4"; cd "$out"; ln -s "$PX4/etc" px4/etc
cat > s.yaml <<YAML
scenario: {name: hold, sim_rate_hz: 250, sync: lockstep, speed: $speed, seed: 3, duration_s: 600}
vehicles:
  - {name: v, model: $model, companion: none, link: {kind: px4-sitl}}
ground_stations: []
YAML
node "$src/tools/gcs/takeoff_hold.js" --settle 15 --hold 90 --timeout 240 > hold.json 2> hold.log &
g=$!
"$B/hilsim" run s.yaml > core.txt 2> core.log &
c=$!
sleep 0.5
(cd px4; if [ -n "$envf" ]; then set -a; . "$envf"; set +a; fi
 PX4_SIM_SPEED_FACTOR=$speed PX4_SYS_AUTOSTART=10016 PX4_SIM_MODEL=none_iris exec "$PX4/bin/px4" -d -i 0 "$PX4/etc" > px4.log 2>&1) &
wait $g
pkill -KILL -f "$PX4/bin/px4 -d -i 0"
kill -INT $c; wait $c 2>/dev/null
cat hold.json
