#!/usr/bin/env bash
# The hilsim-world process killed mid-run and started again (run by ctest):
# a vehicle resting on the floor of a remote world, in lockstep. When the
# world dies the core must say so, step on without contacts instead of
# waiting for reactions that never come, and, once a new hilsim-world serves
# the address, get its vehicle back; the run reaches its duration.
#   scripts/world_restart_test.sh BUILD_DIR WORLD_PORT
set -uo pipefail
build=$1 port=$2
root=$(cd "$(dirname "$0")/.." && pwd)
work=$(mktemp -d)
pids=()
cleanup() { for p in "${pids[@]}"; do kill -TERM "$p" 2>/dev/null; done; wait 2>/dev/null; rm -rf "$work"; }
trap cleanup EXIT
status=0
cat > "$work/scenario.yaml" <<YAML
scenario: {name: world-restart, sim_rate_hz: 250, sync: lockstep, duration_s: 16, realtime: false}
vehicles:
  - {name: uav, model: x500, link: {kind: none}, companion: none}
ground_stations: []
world: {address: "127.0.0.1:$port"}
YAML
world() { "$build/apps/hilsim-world" --listen "127.0.0.1:$port" "$root/worlds/obstacles.xml" > /dev/null 2>> "$work/world.log" & }
world; w1=$!; pids+=("$w1")
sleep 1
"$build/apps/hilsim" run "$work/scenario.yaml" > "$work/core.txt" 2> "$work/core.log" &
core=$!
pids+=("$core")
sleep 4
kill -KILL "$w1"
sleep 4
world; pids+=("$!")
wait "$core"
rc=$?
cat "$work/core.log"
tail -2 "$work/core.txt"
[ "$rc" -eq 0 ] || { echo "the core exited with $rc"; status=1; }
grep -q "world lost: no reaction" "$work/core.log" || { echo "the core did not notice the world go"; status=1; }
grep -q "world back" "$work/core.log" || { echo "the core did not get its vehicle back from the new world"; status=1; }
grep -q "reached the scenario duration" "$work/core.log" || { echo "the run did not reach its duration"; status=1; }
grep -q "lost 1, back 1" "$work/core.txt" || { echo "the summary does not count one loss and one return"; status=1; }
exit "$status"
