#!/usr/bin/env bash
# `hilsim run SCENARIO --ardupilot DIR` launches one unmodified ArduCopter SITL
# per vehicle (run by ctest, `ctest -L ardupilot`); tools/gcs/mission_gcs.js
# (node-mavlink) connects to each one's MAVLink TCP port (5760 + 10 N),
# uploads a mission with the mission protocol (home slot, takeoff, a square,
# land), switches to GUIDED, arms, starts it and follows every vehicle until
# it has landed and disarmed. Fails when a vehicle misses a waypoint by more
# than ArduCopter's waypoint radius (WPNAV_RADIUS 2 m), did not land, the
# live view's vehicle list (GET /api/state, from the telemetry link the
# launcher gives each ArduPilot on SERIAL2) never showed it armed in AUTO, or
# an ArduCopter process is left running after hilsim stopped.
#
# usage: ardupilot_mission_test.sh HILSIM_BUILD_DIR SCENARIO VEHICLES [SPEEDUP]
# needs HILSIM_ARDUPILOT_DIR (docs/autopilots/ardupilot.md); without it: exit 77 (ctest: skipped)
set -u
build=$(cd "$1" && pwd) scenario=$(realpath "$2") n=$3 speedup=${4:-1}
. "$(dirname "$0")/ardupilot_test_common.sh"
cd "$work"
ports= ids=
for ((i = 0; i < n; ++i)); do ports+="${ports:+,}$((5760 + 10 * i))"; ids+="${ids:+,}$((i + 1))"; done
web_port=$(/usr/bin/python3 "$src/scripts/vehicle_list.py" free-port)
"$build/apps/hilsim" run "$scenario" --ardupilot "$ap" --ardupilot-out "$work/ap" --speed "$speedup" --quiet \
  --web "127.0.0.1:$web_port" > core.txt 2> core.log &
core=$!
/usr/bin/python3 "$src/scripts/vehicle_list.py" poll "$web_port" > states.jsonl 2> poll.log &
poller=$!
pids+=("$core" "$poller")
node "$src/tools/gcs/mission_gcs.js" --tcp "$ports" --vehicles "$ids" --side 12 --alt 8 --land land --tol 2.0 \
  --timeout 280 > gcs.jsonl 2> gcs.log &
gcs=$!
# a core that could not start (bad scenario, no ArduPilot) ends the test at once
while kill -0 "$gcs" 2>/dev/null && kill -0 "$core" 2>/dev/null; do sleep 0.5; done
if ! kill -0 "$core" 2>/dev/null; then
  kill "$gcs" 2>/dev/null; wait "$core"; echo "FAIL: hilsim run ended early ($?)"; cat core.log; exit 1
fi
wait "$gcs"
status=$?
kill "$poller" 2>/dev/null
kill -INT "$core"; wait "$core"; core_status=$?
cat gcs.jsonl
grep "ArduPilot -I" core.log
sed -n '/vehicle /,$p' core.txt
[ $status -eq 0 ] || { echo "FAIL: not every vehicle flew its mission"; tail -5 core.log; for d in ap/*/; do echo "--- $d"; tail -8 "$d/arducopter.log"; done; exit 1; }
[ $core_status -eq 0 ] || { echo "FAIL: hilsim run exited with $core_status"; exit 1; }
for ((i = 0; i < n; ++i)); do
  grep -q "connected to tcp 127.0.0.1:$((5760 + 10 * i))" gcs.log || { echo "FAIL: ArduPilot -I $i never answered on $((5760 + 10 * i))"; exit 1; }
done
/usr/bin/python3 "$src/scripts/vehicle_list.py" check states.jsonl --mode AUTO || exit 1
if pgrep -f "$ap/build/sitl/bin/arducopter" >/dev/null; then echo "FAIL: an ArduCopter is still running after hilsim stopped"; exit 1; fi
echo "ok: hilsim launched $n ArduCopter SITL instance(s), each flew its mission and the vehicle list showed it"
