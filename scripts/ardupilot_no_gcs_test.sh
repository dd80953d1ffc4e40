#!/usr/bin/env bash
# `hilsim run --ardupilot` with no ground station at all: ArduCopter must boot
# on its own (SERIAL0 without SITL's `wait`), get its GPS fix, and show in the
# live view's vehicle list (GET /api/state) disarmed in STABILIZE with a 3D
# fix and a battery level, from the SERIAL2 telemetry link the launcher adds.
#
# usage: ardupilot_no_gcs_test.sh HILSIM_BUILD_DIR
# needs HILSIM_ARDUPILOT_DIR (docs/autopilots/ardupilot.md); without it: exit 77 (ctest: skipped)
set -u
build=$(cd "$1" && pwd)
. "$(dirname "$0")/ardupilot_test_common.sh"
cd "$work"
web_port=$(/usr/bin/python3 "$src/scripts/vehicle_list.py" free-port)
/usr/bin/python3 "$src/scripts/vehicle_list.py" poll "$web_port" > states.jsonl 2> poll.log &
poller=$!
pids+=("$poller")
# 60 s of sim time at 4x: ArduCopter's GPS and EKF settle in about 20
"$build/apps/hilsim" run "$src/scenarios/iris_ardupilot_json.yaml" --ardupilot "$ap" --ardupilot-out "$work/ap" \
  --speed 4 --duration 60 --quiet --web "127.0.0.1:$web_port" > core.txt 2> core.log
status=$?
kill "$poller" 2>/dev/null
grep "ArduPilot -I" core.log
[ $status -eq 0 ] || { echo "FAIL: hilsim run exited with $status"; tail -5 core.log; exit 1; }
/usr/bin/python3 "$src/scripts/vehicle_list.py" check states.jsonl --mode STABILIZE --disarmed || {
  tail -5 ap/copter/arducopter.log; exit 1; }
if pgrep -f "$ap/build/sitl/bin/arducopter" >/dev/null; then echo "FAIL: an ArduCopter is still running after hilsim stopped"; exit 1; fi
echo "ok: ArduCopter booted with no ground station and the vehicle list showed it"
