#!/usr/bin/env bash
# End-to-end test (run by ctest): N reference autopilots flown by the hilsim
# core in lockstep, a node-mavlink ground station uploading a 4-waypoint
# mission to each through hilsim's Data Router, flying it, landing and
# disarming, every waypoint reached within 1 m (mission_gcs.js exits 0 only then).
# With WORLD (a world file, e.g. obstacles.xml) the vehicles fly in that
# world, in-process, and the run must also end without a single collision;
# with REMOTE=PORT too, the world is served by a hilsim-world process on
# that control port instead. With IMPAIR (a scenario impair: map, e.g.
# "{loss_pct: 5, latency_ms: 30, jitter_ms: 10}") the ground station's link
# loses and delays frames both ways, and the mission must still be flown.
#   [REMOTE=PORT] [IMPAIR=MAP] scripts/mission_test.sh BUILD_DIR N GCS_PORT BASE_PORT [WORLD]
set -uo pipefail
build=$1 n=$2 gcs_port=$3 base=$4 world=${5:-} remote=${REMOTE:-} impair=${IMPAIR:-}
root=$(cd "$(dirname "$0")/.." && pwd)
work=$(mktemp -d)
pids=()
cleanup() { for p in "${pids[@]}"; do kill -TERM "$p" 2>/dev/null; done; wait 2>/dev/null; rm -rf "$work"; }
trap cleanup EXIT
cat > "$work/scenario.yaml" <<YAML
scenario: {name: mission-test, sim_rate_hz: 250, sync: lockstep, speed: 3, seed: 5, realtime: false}
environment: {wind: {mean_ned_m_s: [2.0, 0.0, 0.0]}}
vehicles:
  - {name: uav, model: x500, count: $n, formation: {shape: line, spacing_m: 8}, companion: none,
     link: {kind: px4-sitl, port: $base, timeout_s: 2.0, route_mavlink: true}}
ground_stations: [{endpoint: "udp:127.0.0.1:$gcs_port", impair: ${impair:-{\}}}]
YAML
if [ -n "$world" ] && [ -n "$remote" ]; then
  "$build/apps/hilsim-world" --listen "127.0.0.1:$remote" "$world" > "$work/world.txt" 2> "$work/world.log" &
  pids+=("$!")
  echo "world: {address: 127.0.0.1:$remote}" >> "$work/scenario.yaml"
elif [ -n "$world" ]; then
  echo "world: {file: $world}" >> "$work/scenario.yaml"
fi
node "$root/tools/gcs/mission_gcs.js" --port "$gcs_port" --vehicles "$(seq -s, 1 "$n")" --timeout 150 \
  > "$work/gcs.jsonl" 2> "$work/gcs.log" &
gcs=$!
"$build/apps/hilsim" run "$work/scenario.yaml" --quiet > "$work/core.txt" 2> "$work/core.log" &
core=$!
pids+=("$core")
for ((i = 0; i < n; i++)); do
  "$build/apps/hilsim-autopilot" -i "$i" --hil "tcp:127.0.0.1:$((base + i))" --gcs none --offboard none \
    --params none --quiet 2> "$work/ap$i.log" &
  pids+=("$!")
done
wait "$gcs"
status=$?
cat "$work/gcs.jsonl"
if [ -n "$world" ] && [ "$status" -eq 0 ]; then
  kill -INT "$core" 2>/dev/null
  wait "$core" 2>/dev/null
  grep -E "world|impacts" "$work/core.txt"
  if ! grep -q "impacts 0" "$work/core.txt"; then echo "no world in the core's summary"; status=1; fi
  if grep -E "impacts [1-9]" "$work/core.txt"; then echo "a vehicle hit something"; status=1; fi
  grep "collision:" "$work/core.log" | head -5
fi
if [ -n "$impair" ]; then
  kill -INT "$core" 2>/dev/null
  wait "$core" 2>/dev/null
  grep -A2 "udp:127.0.0.1:$gcs_port" "$work/core.txt" | grep impaired
  grep -q "impaired in (loss" "$work/core.txt" || { echo "no impaired link in the core's summary"; status=1; }
fi
[ "$status" -eq 0 ] || { echo "--- gcs log"; cat "$work/gcs.log"; echo "--- core log"; tail -20 "$work/core.log"; }
exit "$status"
