#!/usr/bin/env bash
# Kill and restart, mid-flight (run by ctest): two reference autopilots in
# lockstep at real-time pace, both hovering. uav1's autopilot is killed
# (SIGKILL: no goodbye); the core must notice, turn uav1's motors off and
# keep stepping it (it falls and lies on the ground, by the simulator's
# truth), while uav2 holds its altitude throughout. Then a new autopilot
# process takes uav1's port: lockstep resumes, and a ground station arms it
# and takes it off again. Two GCS ports: one per vehicle's scripted GCS.
# At the end the core is stopped with SIGTERM: its tlog and timing logs,
# through the autopilot's crash, must be complete and readable (the tlog
# parses frame by frame, `hilsim report` reads the timing logs).
#   scripts/restart_test.sh BUILD_DIR GCS_PORT_A GCS_PORT_B BASE_PORT
set -uo pipefail
build=$1 gcs_a=$2 gcs_b=$3 base=$4
root=$(cd "$(dirname "$0")/.." && pwd)
work=$(mktemp -d)
pids=()
cleanup() { for p in "${pids[@]}"; do kill -TERM "$p" 2>/dev/null; done; wait 2>/dev/null; rm -rf "$work"; }
trap cleanup EXIT
fail() { echo "restart_test: $*"; status=1; }
status=0
cat > "$work/scenario.yaml" <<YAML
scenario: {name: restart-test, sim_rate_hz: 250, sync: lockstep, speed: 1, seed: 5, realtime: false}
vehicles:
  - {name: uav, model: x500, count: 2, formation: {shape: line, spacing_m: 8}, companion: none,
     link: {kind: px4-sitl, port: $base, timeout_s: 2.0, route_mavlink: true}}
ground_stations: [udp:127.0.0.1:$gcs_a, udp:127.0.0.1:$gcs_b]
YAML
ap() {  # ap INSTANCE LOG
  "$build/apps/hilsim-autopilot" -i "$1" --hil "tcp:127.0.0.1:$((base + $1))" --gcs none --offboard none \
    --params none --quiet 2> "$2" &
}
"$build/apps/hilsim" run "$work/scenario.yaml" --timing-log "$work/t" --tlog "$work/run.tlog" > "$work/core.txt" 2> "$work/core.log" &
core=$!
pids+=("$core")
ap 0 "$work/ap0.log"; ap0=$!; pids+=("$ap0")
ap 1 "$work/ap1.log"; pids+=("$!")
# uav2 holds for 45 s of sim time through everything that follows
node "$root/tools/gcs/takeoff_hold.js" --port "$gcs_b" --sysid 2 --settle 3 --hold 45 --timeout 120 \
  > "$work/hold2.json" 2> "$work/hold2.log" &
hold2=$!
# uav1 takes off and holds 3 s
node "$root/tools/gcs/takeoff_hold.js" --port "$gcs_a" --sysid 1 --settle 3 --hold 3 --timeout 60 \
  > "$work/first1.json" 2> "$work/first1.log" || fail "uav1 did not take off the first time: $(cat "$work/first1.json")"
echo "uav1 before:  $(cat "$work/first1.json")"
kill -KILL "$ap0"
sleep 6  # the vehicle falls from its hover and lies on the ground
ap 0 "$work/ap0b.log"; pids+=("$!")
node "$root/tools/gcs/takeoff_hold.js" --port "$gcs_a" --sysid 1 --settle 3 --hold 3 --timeout 60 \
  > "$work/again1.json" 2> "$work/again1.log" || fail "the restarted autopilot did not fly uav1: $(cat "$work/again1.json")"
echo "uav1 after:   $(cat "$work/again1.json")"
wait "$hold2" || fail "uav2 did not hold: $(cat "$work/hold2.json")"
echo "uav2 through: $(cat "$work/hold2.json")"
kill -TERM "$core"
wait "$core" 2>/dev/null
# the tlog: 8-byte big-endian microsecond stamps, each followed by one whole MAVLink frame
python3 - "$work/run.tlog" <<'PY' || status=1
import struct, sys
data = open(sys.argv[1], "rb").read()
at, frames, last, systems = 0, 0, 0, set()
while at < len(data):
    if at + 10 > len(data): sys.exit(f"tlog: cut off at byte {at} of {len(data)}")
    (stamp,) = struct.unpack(">Q", data[at:at + 8])
    magic, n = data[at + 8], data[at + 9]
    size = (12 + n + (13 if data[at + 10] & 1 else 0)) if magic == 0xFD else (8 + n)
    if magic not in (0xFD, 0xFE) or at + 8 + size > len(data): sys.exit(f"tlog: no whole frame at byte {at}")
    if stamp < last: sys.exit(f"tlog: time goes back at frame {frames}")
    systems.add(data[at + 8 + (5 if magic == 0xFD else 3)])
    last, frames, at = stamp, frames + 1, at + 8 + size
print(f"tlog: {frames} frames, whole, in time order, from systems {sorted(systems)}")
sys.exit(0 if frames > 1000 and {1, 2} <= systems else 1)
PY
"$build/apps/hilsim" report "$work/t" --out "$work/report" > "$work/report.txt" 2>&1 || { echo "hilsim report could not read the timing logs"; cat "$work/report.txt"; status=1; }
sed -n 1,6p "$work/report.txt"
grep -E "\[uav1\] .*(link down|link up|lockstep engaged|real-time pace)" "$work/core.log"
[ "$(grep -c "\[uav1\] .*(autopilot link down)" "$work/core.log")" -ge 1 ] || fail "the core did not see uav1's autopilot go"
[ "$(grep -c "\[uav1\] .*lockstep engaged" "$work/core.log")" -ge 2 ] || fail "lockstep did not resume on uav1"
if grep -q "\[uav2\] .*(autopilot link down)" "$work/core.log"; then fail "uav2 lost its link"; fi
# uav2 held within 0.5 m of its mean through uav1's fall and restart
python3 - "$work/hold2.json" <<'PY' || status=1
import json, sys
h = json.load(open(sys.argv[1]))
spread = h["alt_max_m"] - h["alt_min_m"]
print(f"uav2 altitude {h['alt_min_m']}..{h['alt_max_m']} m over {h['samples']} samples")
sys.exit(0 if h["samples"] > 100 and spread < 0.5 else 1)
PY
# uav1 by the truth: in the air, then on the ground while no autopilot flew it, then in the air again
python3 - "$work/t/truth_uav1.csv" <<'PY' || status=1
import csv, sys
rows = list(csv.DictReader(open(sys.argv[1])))
phase, seen = 0, []
for r in rows:
    air = float(r["down_m"]) < -1.5
    ground = r["on_ground"] == "1"
    if phase == 0 and air: phase = 1; seen.append(("flying", r["sim_time_us"]))
    elif phase == 1 and ground: phase = 2; seen.append(("on the ground", r["sim_time_us"]))
    elif phase == 2 and air: phase = 3; seen.append(("flying again", r["sim_time_us"]))
print("uav1 by the truth:", ", ".join(f"{p} at {int(t) / 1e6:.1f} s" for p, t in seen))
sys.exit(0 if phase == 3 else 1)
PY
[ "$status" -eq 0 ] || { echo "--- core log"; tail -30 "$work/core.log"; echo "--- ap0b"; tail -5 "$work/ap0b.log"; }
exit "$status"
