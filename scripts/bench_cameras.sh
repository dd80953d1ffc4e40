#!/usr/bin/env bash
# The paper's camera figures (§7.2, Figs. 20-24) on this machine: the
# reference autopilot flies the collision mission of
# scripts/world_collision_test.sh (3 m up through worlds/obstacles.xml, its
# last leg into wall_east) in real time (simulator-driven, no lockstep: the
# cameras never hold the sim back) once without cameras, once per image size
# (320x240, 400x300, 640x480, 1280x720, one downward camera at RATE Hz with
# shadows) and once with two 640x480 cameras, each run with --timing-log;
# then `hilsim report` over all of them: L_image (Fig. 20), T_image
# (Fig. 21), L_impact with and without cameras (Figs. 22-23) and the trend
# with the image size (Fig. 24, camera_trend.png), and a summary table.
# A long command (about 7 minutes): never run by the tests.
#   scripts/bench_cameras.sh [--build DIR] [--out DIR] [--rate HZ]
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=$root/build out=$root/out/bench-cameras rate=30
while [ $# -gt 0 ]; do
  case "$1" in
    --build) build=${2:?}; shift 2 ;;
    --out) out=${2:?}; shift 2 ;;
    --rate) rate=${2:?}; shift 2 ;;
    -h|--help) sed -n '2,13p' "$0"; exit 0 ;;
    *) echo "bench_cameras.sh: unknown argument '$1' (see --help)" >&2; exit 2 ;;
  esac
done
for p in hilsim hilsim-autopilot; do
  [ -x "$build/apps/$p" ] || { echo "bench_cameras.sh: $build/apps/$p not built" >&2; exit 1; }
done
rm -rf "$out"
mkdir -p "$out"
work=$(mktemp -d)
pids=()
cleanup() { for p in "${pids[@]}"; do kill -TERM "$p" 2>/dev/null; done; wait 2>/dev/null; rm -rf "$work"; }
trap cleanup EXIT
gcs_port=34550 port=34560  # away from the tests' ports

run() {  # NAME CAMERAS-YAML
  local name=$1 cams=$2 dir=$out/$1
  {
    echo "scenario: {name: cam-$name, sim_rate_hz: 250, sync: simulator-driven, duration_s: 60, seed: 9}"
    echo "vehicles:"
    echo "  - {name: uav, model: x500, pose: {north_m: 0, east_m: 16}, companion: none,"
    echo "     link: {kind: px4-sitl, port: $port, timeout_s: 2.0, route_mavlink: true}$cams}"
    echo "ground_stations: [udp:127.0.0.1:$gcs_port]"
    echo "world: {file: obstacles.xml}"
  } > "$work/$name.yaml"
  node "$root/tools/gcs/mission_gcs.js" --port "$gcs_port" --vehicles 1 --alt 3 --timeout 70 \
    > "$work/gcs.jsonl" 2> "$work/gcs.log" &
  local gcs=$!
  "$build/apps/hilsim" run "$work/$name.yaml" --timing-log "$dir" > "$dir.txt" 2> "$dir.log" &
  local sim=$!
  "$build/apps/hilsim-autopilot" -i 0 --hil "tcp:127.0.0.1:$port" --gcs none --offboard none --params none \
    --quiet 2> "$work/ap.log" &
  local ap=$!
  pids=("$gcs" "$sim" "$ap")
  wait "$sim" || true
  kill -TERM "$ap" "$gcs" 2>/dev/null || true
  wait "$ap" "$gcs" 2>/dev/null || true
  pids=()
  local hits
  hits=$(grep -c "collision: hit" "$dir.log" || true)
  echo "$name: $(grep -m1 -E '^ +uav +down' "$dir.txt" | sed 's/^ *//' || echo 'no camera'); collisions logged: $hits"
}

cam() {  # NAME W H
  echo ", cameras: [{name: $1, width: $2, height: $3, fov_deg: 70, rate_hz: $rate, shm: true}]"
}
run none ""
for wh in 320x240 400x300 640x480 1280x720; do
  run "cam$wh" "$(cam down "${wh%x*}" "${wh#*x}")"
done
run two640 ", cameras: [{name: down, width: 640, height: 480, fov_deg: 70, rate_hz: $rate},
       {name: front, width: 640, height: 480, fov_deg: 70, rate_hz: $rate, rpy_deg: [0, 0, 0]}]"
"$build/apps/hilsim" report "$out"/none "$out"/cam*x*/ "$out"/two640 --out "$out" | tee "$out/report.txt"
echo "figures and summary.csv in $out"
