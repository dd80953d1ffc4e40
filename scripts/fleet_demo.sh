#!/usr/bin/env bash
# The main job, headless: three reference autopilots (hilsim-autopilot, PX4-like,
# lockstep SITL) flown by the hilsim core; a scripted ground station on
# node-mavlink uploads a square mission to each through hilsim's Data Router
# (UDP 14550), arms them, starts the missions and follows them until they have
# landed and disarmed. Prints per-vehicle results and the timing summary, and
# writes the timing figures (PNG) under out/demo/.
set -uo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh || exit 1
cmake --preset default >/dev/null || exit 1
cmake --build --preset default -j "$(nproc)" --target hilsim hilsim-autopilot >/dev/null || exit 1

out=out/demo
rm -rf "$out"
mkdir -p "$out/timing"
bin=build/apps
vehicles=3
pids=()
cleanup() { for p in "${pids[@]}"; do kill -TERM "$p" 2>/dev/null; done; wait 2>/dev/null; }
trap cleanup EXIT

echo "demo: starting the ground station, the hilsim core and $vehicles autopilots (logs in $out/)"
node tools/gcs/mission_gcs.js --port 14550 --vehicles "$(seq -s, 1 $vehicles)" --side 20 --alt 10 --timeout 300 \
  > "$out/gcs.jsonl" 2> "$out/gcs.log" &
gcs=$!
"$bin/hilsim" run scenarios/demo_mission.yaml --timing-log "$out/timing" --quiet > "$out/core.txt" 2> "$out/core.log" &
core=$!
pids+=("$core")
for ((i = 0; i < vehicles; i++)); do
  "$bin/hilsim-autopilot" -i "$i" --gcs none --offboard none --params none --timing-log "$out/timing" \
    2> "$out/autopilot$i.log" &
  pids+=("$!")
done

# progress while the missions fly
while kill -0 "$gcs" 2>/dev/null; do
  sleep 5
  kill -0 "$gcs" 2>/dev/null && echo "demo: flying... $(grep -c 'mission item reached\|reached' "$out"/autopilot*.log 2>/dev/null | awk -F: '{s+=$2} END {print s+0}') waypoint events so far"
done
wait "$gcs"
gcs_status=$?

# stop the autopilots first, then the core (which writes its timing logs and summary)
for p in "${pids[@]:1}"; do kill -TERM "$p" 2>/dev/null; done
kill -INT "$core" 2>/dev/null
wait "$core" 2>/dev/null
wait 2>/dev/null
pids=()

echo
echo "== per-vehicle results (ground station's view, through hilsim's router) =="
cat "$out/gcs.jsonl"
echo
echo "== framework core =="
cat "$out/core.txt"
echo
echo "== timing (paper Table 1 measures; figures in $out/figures) =="
echo "(the scenario caps lockstep at 2x real time, so L_sim here includes the wait for the"
echo " real-time pace; unpaced latency: build/bench/hilsim-bench-core, see docs/performance.md)"
"$bin/hilsim" report "$out/timing" --out "$out/figures" --warmup 100
echo
if [ "$gcs_status" -eq 0 ]; then
  echo "demo: OK — all $vehicles vehicles flew their missions, landed and disarmed"
else
  echo "demo: FAILED — see $out/gcs.jsonl and $out/*.log"
fi
exit "$gcs_status"
