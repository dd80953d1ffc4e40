#!/usr/bin/env bash
# An unmodified ArduCopter SITL on hilsim's ArduPilot JSON link (run by ctest,
# `ctest -L ardupilot`): hilsim flies scenarios/iris_ardupilot_json.yaml,
# arducopter runs with ArduPilot's own SITL defaults plus
# scenarios/ardupilot/iris.parm, and tools/gcs/copter_takeoff.js (node-mavlink,
# on ArduPilot's TCP 5760) switches to GUIDED, arms, takes off to 5 m, holds
# 10 s within 0.5 m, lands and waits for the disarm.
# Needs HILSIM_ARDUPILOT_DIR: an ArduPilot checkout with build/sitl/bin/arducopter
# (`waf configure --board sitl && waf copter`, docs/protocols/hil-links.md);
# without it the test reports a skip (exit 77).
#   scripts/ardupilot_sitl_test.sh BUILD_DIR [SPEEDUP]
set -uo pipefail
build=$1 speedup=${2:-1}
root=$(cd "$(dirname "$0")/.." && pwd)
ap=${HILSIM_ARDUPILOT_DIR:-}
if [ -z "$ap" ]; then echo "skipped: set HILSIM_ARDUPILOT_DIR to an ArduPilot checkout with an ArduCopter SITL build"; exit 77; fi
bin="$ap/build/sitl/bin/arducopter"
[ -x "$bin" ] || { echo "HILSIM_ARDUPILOT_DIR=$ap has no $bin (waf configure --board sitl && waf copter)"; exit 1; }
work=$(mktemp -d)
pids=()
# ArduCopter SITL ignores SIGTERM: it gets SIGKILL
cleanup() { for p in "${pids[@]}"; do kill -KILL "$p" 2>/dev/null; done; wait 2>/dev/null; rm -rf "$work"; }
trap cleanup EXIT
"$build/apps/hilsim" run "$root/scenarios/iris_ardupilot_json.yaml" --quiet --timing-log "$work/timing" \
  > "$work/core.txt" 2> "$work/core.log" &
core=$!
sleep 0.5
(cd "$work" && exec "$bin" --model JSON:127.0.0.1 --speedup "$speedup" -I0 --home 47.397742,8.545594,488,0 \
  --defaults "$ap/Tools/autotest/default_params/copter.parm,$root/scenarios/ardupilot/iris.parm" > "$work/arducopter.log" 2>&1) &
pids+=("$!")
node "$root/tools/gcs/copter_takeoff.js" --port 5760 --alt 5 --hold 10 --tol 0.5 --timeout 240
status=$?
kill -INT "$core" 2>/dev/null
wait "$core" 2>/dev/null
sed -n '/vehicle /,$p' "$work/core.txt"
[ "$status" -eq 0 ] || { echo "--- core log"; tail -10 "$work/core.log"; echo "--- arducopter log"; tail -10 "$work/arducopter.log"; }
exit "$status"
