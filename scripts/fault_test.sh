#!/usr/bin/env bash
# End-to-end fault injection (run by ctest): two reference autopilots flown
# by the hilsim core in lockstep; the scenario's `faults:` list hits vehicle
# uav1 at sim time 30 s with FAULT (a faults: entry's keys, e.g.
# "fault: gps_loss"); a node-mavlink ground station takes both off and
# passes only when uav1 says EXPECT (its failsafe) in the air, then lands
# and disarms, while uav2 flies on untouched, the core logged the fault at
# the scheduled sim time, and the simulator's truth has uav1 on the ground
# and uav2 in the air at the end.
#   scripts/fault_test.sh BUILD_DIR GCS_PORT BASE_PORT "FAULT" ["EXPECT"]
set -uo pipefail
build=$1 gcs_port=$2 base=$3 fault=$4
expect=${5:-Failsafe: no position estimate, landing}
root=$(cd "$(dirname "$0")/.." && pwd)
work=$(mktemp -d)
pids=()
cleanup() { for p in "${pids[@]}"; do kill -TERM "$p" 2>/dev/null; done; wait 2>/dev/null; rm -rf "$work"; }
trap cleanup EXIT
kind=$(sed -E 's/.*fault: *([a-z_]+).*/\1/' <<< "$fault")
cat > "$work/scenario.yaml" <<YAML
scenario: {name: fault-test, sim_rate_hz: 250, sync: lockstep, speed: 4, seed: 5, realtime: false}
environment: {wind: {mean_ned_m_s: [2.0, 0.0, 0.0]}}
vehicles:
  - {name: uav, model: x500, count: 2, formation: {shape: line, spacing_m: 8}, companion: none,
     link: {kind: px4-sitl, port: $base, timeout_s: 2.0, route_mavlink: true}}
ground_stations: [udp:127.0.0.1:$gcs_port]
faults:
  - {vehicle: uav1, at: 30, $fault}
YAML
node "$root/tools/gcs/failsafe_watch.js" --port "$gcs_port" --vehicles 1,2 --faulty 1 --expect "$expect" \
  --timeout 150 > "$work/gcs.jsonl" 2> "$work/gcs.log" &
gcs=$!
"$build/apps/hilsim" run "$work/scenario.yaml" --timing-log "$work/t" > "$work/core.txt" 2> "$work/core.log" &
core=$!
pids+=("$core")
for i in 0 1; do
  "$build/apps/hilsim-autopilot" -i "$i" --hil "tcp:127.0.0.1:$((base + i))" --gcs none --offboard none \
    --params none --quiet 2> "$work/ap$i.log" &
  pids+=("$!")
done
wait "$gcs"
status=$?
cat "$work/gcs.jsonl"
kill -INT "$core" 2>/dev/null
wait "$core" 2>/dev/null
# the truth at the end: uav1 on the ground, uav2 still in the air
for v in uav1 uav2; do
  last=$(tail -1 "$work/t/truth_$v.csv" 2>/dev/null)
  echo "truth $v at the end: ${last:-none}"
  IFS=, read -r t_us n e d _ _ _ _ _ _ _ ground <<< "$last"
  if [ -z "$last" ]; then echo "no truth log for $v"; status=1
  elif [ "$v" = uav1 ] && [ "$ground" != 1 ]; then echo "uav1 is not on the ground (down $d m)"; status=1
  elif [ "$v" = uav2 ] && ! awk -v d="$d" 'BEGIN { exit !(d < -1.5) }'; then echo "uav2 came down (down $d m)"; status=1
  fi
done
line=$(grep "fault: $kind begins" "$work/core.log" | head -1)
echo "core: ${line:-no fault line}"
if ! grep -q "\[uav1\] fault: $kind begins at sim t=30.000 s" "$work/core.log"; then
  echo "the core did not log the fault on uav1 at sim t=30.000 s"
  status=1
fi
if grep -q "\[uav2\] fault:" "$work/core.log"; then
  echo "uav2 got a fault it was not given"
  status=1
fi
# the untouched vehicle's timing around the fault (printed, not asserted: wall-clock figures)
/usr/bin/python3 - "$work/t/core_uav2.csv" <<'PY' || true
import csv, sys
rows = list(csv.DictReader(open(sys.argv[1])))
def gaps(sel):
    t = [int(r["t_sns_tx_ns"]) for r in rows if sel(int(r["sim_time_us"]))]
    d = sorted((b - a) / 1e3 for a, b in zip(t, t[1:]))
    return (d[len(d) // 2], d[int(0.99 * (len(d) - 1))], len(d)) if d else (0, 0, 0)
b, a = gaps(lambda us: 10e6 <= us < 30e6), gaps(lambda us: us >= 30e6)
print(f"uav2 T_sns (speed 4: 1000 us nominal) p50/p99: {b[0]:.1f}/{b[1]:.1f} us before the fault on uav1 ({b[2]}), "
      f"{a[0]:.1f}/{a[1]:.1f} us after ({a[2]})")
PY
[ "$status" -eq 0 ] || { echo "--- gcs log"; cat "$work/gcs.log"; echo "--- core log"; tail -30 "$work/core.log"; }
exit "$status"
