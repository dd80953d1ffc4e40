#!/usr/bin/env bash
# A real PX4 SITL killed mid-flight and started again (run by ctest, label
# px4): hilsim in lockstep, PX4 (iris, instance 6) hovering under a
# node-mavlink GCS on UDP 14550; PX4 is killed with SIGKILL. The core must
# turn the motors off and keep stepping the vehicle (by the truth it falls
# and lies on the ground); a new PX4 process on the same instance connects
# to 4566 again, lockstep resumes from the current sim time, and the GCS
# takes it off again.
# usage: px4_restart_test.sh HILSIM_BUILD_DIR
# needs HILSIM_PX4_BUILD=<PX4-Autopilot>/build/px4_sitl_default; without it exit 77 (skipped).
set -u
build=$(cd "$1" && pwd)
instance=6
. "$(dirname "$0")/px4_test_common.sh"
status=0
fail() { echo "FAIL: $*"; status=1; }
cd "$work"
mkdir px4
ln -s "$px4/etc" px4/etc
cat > scenario.yaml <<YAML
scenario: {name: px4-restart, sim_rate_hz: 250, sync: lockstep, speed: 1, seed: 5}
vehicles:
  - {name: uav, model: iris, instance: $instance, companion: none, link: {kind: px4-sitl}}
ground_stations: []
YAML
start_px4() {
  (cd px4 && PX4_SYS_AUTOSTART=10016 PX4_SIM_MODEL=none_iris exec "$px4/bin/px4" -d -i $instance "$px4/etc" \
    >> px4.log 2>&1) &
  px4_pid=$!
  pids+=("$px4_pid")
}
"$build/apps/hilsim" run scenario.yaml --timing-log t > core.txt 2> core.log &
core=$!
pids+=("$core")
sleep 0.5
start_px4
hold() {  # hold NAME: arm, take off, hold 4 s
  node "$src/tools/gcs/takeoff_hold.js" --port 14550 --sysid $((instance + 1)) --settle 6 --hold 4 --timeout 120 \
    > "$1.json" 2> "$1.log"
}
hold first || fail "PX4 did not take off the first time: $(cat first.json)"
echo "before: $(cat first.json)"
pkill -KILL -f "$px4/bin/px4 -d -i $instance"
sleep 6
start_px4
hold again || fail "the restarted PX4 did not take off again: $(cat again.json)"
echo "after:  $(cat again.json)"
kill -TERM "$core"
wait "$core" 2>/dev/null
grep -E "link down|lockstep engaged|real-time pace" core.log
[ "$(grep -c "(autopilot link down)" core.log)" -ge 1 ] || fail "the core did not see PX4 go"
[ "$(grep -c "lockstep engaged" core.log)" -ge 2 ] || fail "lockstep did not resume"
python3 - t/truth_uav.csv <<'PY' || status=1
import csv, sys
phase, seen = 0, []
for r in csv.DictReader(open(sys.argv[1])):
    air, ground = float(r["down_m"]) < -1.5, r["on_ground"] == "1"
    if phase == 0 and air: phase = 1; seen.append(("flying", r["sim_time_us"]))
    elif phase == 1 and ground: phase = 2; seen.append(("on the ground", r["sim_time_us"]))
    elif phase == 2 and air: phase = 3; seen.append(("flying again", r["sim_time_us"]))
print("by the truth:", ", ".join(f"{p} at {int(t) / 1e6:.1f} s" for p, t in seen))
sys.exit(0 if phase == 3 else 1)
PY
[ "$status" -eq 0 ] && echo "ok: PX4 killed and restarted mid-flight" || { echo "--- PX4"; grep -v "param\]" px4/px4.log | tail -12; }
exit "$status"
