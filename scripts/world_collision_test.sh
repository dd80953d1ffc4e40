#!/usr/bin/env bash
# End-to-end test (run by ctest): the reference autopilot flies a mission at
# 3 m through worlds/obstacles.xml (world in-process) from 16 m east of the
# origin; its last leg runs west along N = 0 into wall_east (4 m high at
# E = 20 m). The core must log the hit, with the wall's name and a normal
# pointing east (the wall pushes the vehicle back the way it came).
# With REMOTE=PORT the world is a hilsim-world process on that control port.
#   [REMOTE=PORT] scripts/world_collision_test.sh BUILD_DIR GCS_PORT PORT
set -uo pipefail
build=$1 gcs_port=$2 port=$3 remote=${REMOTE:-}
root=$(cd "$(dirname "$0")/.." && pwd)
work=$(mktemp -d)
pids=()
cleanup() { for p in "${pids[@]}"; do kill -TERM "$p" 2>/dev/null; done; wait 2>/dev/null; rm -rf "$work"; }
trap cleanup EXIT
cat > "$work/scenario.yaml" <<YAML
scenario: {name: collision-test, sim_rate_hz: 250, sync: lockstep, speed: 3, seed: 9, realtime: false}
vehicles:
  - {name: uav, model: x500, pose: {north_m: 0, east_m: 16}, companion: none,
     link: {kind: px4-sitl, port: $port, timeout_s: 2.0, route_mavlink: true}}
ground_stations: [udp:127.0.0.1:$gcs_port]
YAML
if [ -n "$remote" ]; then
  "$build/apps/hilsim-world" --listen "127.0.0.1:$remote" obstacles.xml > "$work/world.txt" 2> "$work/world.log" &
  pids+=("$!")
  echo "world: {address: 127.0.0.1:$remote}" >> "$work/scenario.yaml"
else
  echo "world: {file: obstacles.xml}" >> "$work/scenario.yaml"
fi
node "$root/tools/gcs/mission_gcs.js" --port "$gcs_port" --vehicles 1 --alt 3 --timeout 100 \
  > "$work/gcs.jsonl" 2> "$work/gcs.log" &
pids+=("$!")
"$build/apps/hilsim" run "$work/scenario.yaml" > "$work/core.txt" 2> "$work/core.log" &
pids+=("$!")
"$build/apps/hilsim-autopilot" -i 0 --hil "tcp:127.0.0.1:$port" --gcs none --offboard none --params none --quiet \
  2> "$work/ap.log" &
pids+=("$!")
status=1
for _ in $(seq 1 200); do
  if grep -q "collision: hit 'wall_east'" "$work/core.log"; then status=0; break; fi
  sleep 0.5
done
grep "collision:" "$work/core.log" | head -3
if [ "$status" -ne 0 ]; then
  echo "no collision with wall_east logged"; tail -20 "$work/core.log"; cat "$work/gcs.log" | tail -5
  exit 1
fi
# the vehicle comes from the east: the wall's east face pushes it east
line=$(grep -m1 "collision: hit 'wall_east'" "$work/core.log")
east=$(echo "$line" | sed -E 's/.*normal NED \(([-0-9.]+), ([-0-9.]+), ([-0-9.]+)\).*/\2/')
speed=$(echo "$line" | sed -E 's/.* ([0-9.]+) m\/s.*/\1/')
echo "first hit: normal east component $east, approach $speed m/s"
awk -v e="$east" -v s="$speed" 'BEGIN { exit !(e > 0.9 && s > 0.5) }' || { echo "unexpected normal or speed"; exit 1; }
exit 0
