#!/usr/bin/env bash
# The case study three times at once (scenarios/vision_landing_fleet.yaml):
# three x500s with their cameras over three pads 30 m apart, three reference
# autopilots, three hilsim-companion (one per vehicle: camera
# /hilsim-x500_i-down, MAVLink UDP 14540+i) and one ground station that
# uploads each vehicle its own plan through hilsim's router. Prints each
# vehicle's landing error; exit 0 when all three land within --max-error-cm.
#   scripts/case_study_fleet.sh [--guidance landing-target|offboard] [--max-error-cm C] [--out DIR] [--build DIR]
set -uo pipefail
cd "$(dirname "$0")/.."
guidance=landing-target
max_error=5
out=out/case-study-fleet
build=build
while [ $# -gt 0 ]; do
  case "$1" in
    --guidance) guidance="$2"; shift 2 ;;
    --max-error-cm) max_error="$2"; shift 2 ;;
    --out) out="$2"; shift 2 ;;
    --build) build="$2"; shift 2 ;;
    -h|--help) sed -n 2,8p "$0"; exit 0 ;;
    *) echo "case_study_fleet: unknown option '$1'" >&2; exit 2 ;;
  esac
done
end=land
[ "$guidance" = offboard ] && end=loiter
bin=$build/apps
python=/usr/bin/python3
rm -rf "$out"
mkdir -p "$out/timing"
n=3
plans=()
for ((i = 0; i < n; i++)); do
  e=$((30 * i))
  "$python" tools/gcs/landing_plan.py "$out/mission_$i.plan" --start="-2,$((e - 6))" --waypoint="6,$((e - 6))" \
    --pad="0,$e" --approach=2,6,12 --end "$end" || exit 2
  plans+=("$out/mission_$i.plan")
done
pids=()
cleanup() { for p in "${pids[@]}"; do kill -TERM "$p" 2>/dev/null; done; wait 2>/dev/null; }
trap cleanup EXIT
echo "case_study_fleet: three vehicles, three pads, three companions ($guidance); logs in $out/"
"$bin/hilsim" run scenarios/vision_landing_fleet.yaml --timing-log "$out/timing" --quiet > "$out/core.txt" 2> "$out/core.log" &
core=$!
pids+=("$core")
for ((i = 0; i < n; i++)); do
  "$bin/hilsim-autopilot" -i "$i" --gcs none --params none 2> "$out/autopilot$i.log" &
  pids+=("$!")
  "$bin/hilsim-companion" -i "$i" --guidance "$guidance" --intrinsics mavlink --log "$out/companion$i.csv" --exit-when-landed \
    > "$out/companion$i.txt" 2> "$out/companion$i.log" &
  pids+=("$!")
done
node tools/gcs/mission_gcs.js --port 14550 --vehicles 1,2,3 --plan "$(IFS=,; echo "${plans[*]}")" --timeout 300 \
  > "$out/gcs.jsonl" 2> "$out/gcs.log"
gcs_status=$?
sleep 1
for p in "${pids[@]:1}"; do kill -TERM "$p" 2>/dev/null; done
kill -INT "$core" 2>/dev/null
wait 2>/dev/null
pids=()
cat "$out/gcs.jsonl"
status=$gcs_status
for ((i = 0; i < n; i++)); do
  echo "== x500_$i (pad at east $((30 * i)) m) =="
  "$python" tools/report/case_study.py --timing "$out/timing" --vehicle "x500_$i" --companion "$out/companion$i.csv" \
    --out "$out/x500_$i" --pad "0,$((30 * i))" --approach=2,6 --max-error-cm "$max_error" | sed -n 2,4p
  [ "${PIPESTATUS[0]}" -eq 0 ] || status=1
done
[ "$status" -eq 0 ] && echo "case_study_fleet: OK — three landings within $max_error cm" || echo "case_study_fleet: FAILED"
exit "$status"
