#!/usr/bin/env bash
# The main job, headless: the paper's case study (§6), vision-guided precision
# landing. hilsim flies an x500 with a gimballed downward camera over
# worlds/landing.xml; the reference autopilot (hilsim-autopilot, PX4-like,
# lockstep SITL) flies the mission a scripted ground station on node-mavlink
# uploads through hilsim's router (scenarios/vision_landing.plan: takeoff to
# 12 m, a waypoint, the approach point 2 m N and 6 m E of the pad, precision
# land); hilsim-companion sees only the camera's frames and the autopilot's
# MAVLink, finds the pad and guides the landing. Prints progress, then the
# result in the paper's terms, and writes figures under out/case-study/.
#
#   scripts/demo.sh [--guidance landing-target|offboard] [--cpu-cap F] [--rate-hz R] [--pair capture|latest]
#                   [--approach N,E,H] [--seed N] [--wind N,E] [--max-error-cm C] [--max-descent-s S]
#                   [--crossing] [--lighting noon|morning|dusk|overcast|fog|night] [--noise STD]
#                   [--autopilot reference|px4] [--px4 PX4_BUILD_DIR]
#                   [--web [ADDR:]PORT] [--restart-companion S] [--out DIR] [--build DIR] [--no-setup]
# --web: serve the live 3D view while it flies (e.g. --web 8080, then open
# http://127.0.0.1:8080/; docs/web.md).
# --crossing: someone (a 1.7 m box, not solid) walks back and forth across
# the pad during the landing, hiding part of it from the camera.
# --lighting: the cameras' lighting preset (render/lighting.h); --noise: the
# camera's sensor noise in grey levels (1 sigma).
# --autopilot px4: an unmodified PX4 SITL instead of the reference autopilot,
# started by hilsim (--px4, or $HILSIM_PX4_BUILD); docs/case-study.md.
# --approach: the approach point from the pad (default 2,6,12, the paper's);
# --cpu-cap / --rate-hz / --pair: the companion as a slower computer, its
# measurement paired with the estimate at capture or at release (docs/case-study.md).
# --restart-companion S: the companion is killed (SIGKILL) S wall seconds in
# and a new one started 2 s later (its log: companion-restarted.csv); the
# landing must still succeed (docs/reliability.md).
set -uo pipefail
cd "$(dirname "$0")/.."
guidance=landing-target
out=out/case-study
setup=1
companion_extra=()
seed=""
approach=2,6,12
wind=""
build=build
max_error=5
max_descent=25
autopilot=reference
px4_build=${HILSIM_PX4_BUILD:-}
crossing=0
lighting=""
noise=""
web_args=()
restart_companion=""
while [ $# -gt 0 ]; do
  case "$1" in
    --guidance) guidance="$2"; shift 2 ;;
    --cpu-cap) companion_extra+=(--cpu-cap "$2"); shift 2 ;;
    --rate-hz) companion_extra+=(--rate-hz "$2"); shift 2 ;;
    --pair) companion_extra+=(--pair "$2"); shift 2 ;;
    --out) out="$2"; shift 2 ;;
    --seed) seed="$2"; shift 2 ;;
    --approach) approach="$2"; shift 2 ;;
    --wind) wind="$2"; shift 2 ;;
    --build) build="$2"; shift 2 ;;
    --max-error-cm) max_error="$2"; shift 2 ;;
    --max-descent-s) max_descent="$2"; shift 2 ;;
    --autopilot) autopilot="$2"; shift 2 ;;
    --px4) px4_build="$2"; shift 2 ;;
    --crossing) crossing=1; shift ;;
    --lighting) lighting="$2"; shift 2 ;;
    --noise) noise="$2"; shift 2 ;;
    --web) web_args=(--web "$2"); shift 2 ;;
    --restart-companion) restart_companion="$2"; shift 2 ;;
    --no-setup) setup=0; shift ;;
    -h|--help) sed -n 2,30p "$0"; exit 0 ;;
    *) echo "demo: unknown option '$1' (see --help)" >&2; exit 2 ;;
  esac
done
case "$guidance" in
  landing-target) plan_end=land ;;
  offboard) plan_end=loiter ;;
  *) echo "demo: --guidance must be landing-target or offboard, not '$guidance'" >&2; exit 2 ;;
esac
case "$autopilot" in
  reference) ;;
  px4)
    if [ -z "$px4_build" ] || [ ! -x "$px4_build/bin/px4" ]; then
      echo "demo: --autopilot px4 needs a PX4 SITL build: --px4 PX4-Autopilot/build/px4_sitl_default (or HILSIM_PX4_BUILD)" >&2
      exit 2
    fi
    px4_build=$(cd "$px4_build" && pwd) ;;
  *) echo "demo: --autopilot must be reference or px4, not '$autopilot'" >&2; exit 2 ;;
esac
if [ "$setup" = 1 ]; then
  scripts/setup.sh || exit 1
  cmake --preset default >/dev/null || exit 1
  echo "demo: building (first time: a few minutes)"
  cmake --build --preset default -j "$(nproc)" --target hilsim hilsim-autopilot hilsim-companion >/dev/null || exit 1
fi
bin=$build/apps
build_py=$(sed -n 's/^HILSIM_PYTHON:[A-Z]*=//p' "$build/CMakeCache.txt" 2>/dev/null)
python=${build_py:-/usr/bin/python3}
rm -rf "$out"
mkdir -p "$out/timing" "$out/frames"
# the mission, as a QGroundControl plan (the paper's by default: scenarios/vision_landing.plan)
plan="$out/mission.plan"
"$python" tools/gcs/landing_plan.py "$plan" --approach="$approach" --end "$plan_end" || exit 2
approach_h=${approach##*,}
scenario=scenarios/vision_landing.yaml
if [ -n "$seed" ] || [ -n "$wind" ] || [ "$autopilot" = px4 ] || [ "$crossing" = 1 ] || [ -n "$lighting" ] || [ -n "$noise" ]; then
  # a copy with another seed or mean wind; PX4 serves its own MAVLink, so
  # hilsim does not route the simulator link (the world file is found in the
  # data directory)
  route=true
  [ "$autopilot" = px4 ] && route=false
  noise_sed=""
  [ -n "$noise" ] && noise_sed="s/pitch_deg: -90}}/pitch_deg: -90}, noise_std: $noise}/"

  sed -e "${seed:+s/^  seed: .*/  seed: $seed/}" \
      -e "${wind:+s/mean_ned_m_s: \[[^]]*\]/mean_ned_m_s: [$wind, 0.0]/}" \
      -e "s/route_mavlink: true/route_mavlink: $route/" \
      -e "${lighting:+s/^  file: landing.xml/  file: landing.xml\n  lighting: $lighting/}" \
      -e "$noise_sed" \
      scenarios/vision_landing.yaml > "$out/scenario.yaml"
  if [ "$crossing" = 1 ]; then
    # world: is the scenario's last section
    cat >> "$out/scenario.yaml" <<'YAML'
  objects:
    - {name: walker, shape: box, size_m: [0.5, 0.5, 1.7], position_ned_m: [0, 0, -0.85], rgba: [0.15, 0.2, 0.6, 1],
       collide: false, motion: {type: oscillate, axis_ned: [0, 1, 0], amplitude_m: 4, period_s: 14}}
YAML
  fi
  scenario="$out/scenario.yaml"
fi
pids=()
cleanup() { for p in "${pids[@]}"; do kill -TERM "$p" 2>/dev/null; done; wait 2>/dev/null; }
trap cleanup EXIT

echo "demo: the case study — hilsim core, $autopilot autopilot, companion ($guidance), ground station (logs in $out/)"
if [ "$autopilot" = px4 ]; then
  # hilsim starts PX4 (none_iris airframe + scenarios/px4/x500.env); its log is the "autopilot" log here.
  # The case study's PX4 parameters (scenarios/px4/vision_landing.env: the landing crawl and the
  # velocity loop) reach PX4 through the environment; one already set there wins.
  while IFS='=' read -r key value; do
    case "$key" in PX4_PARAM_*) [ -z "${!key:-}" ] && export "$key=$value" ;; esac
  done < scenarios/px4/vision_landing.env
  "$bin/hilsim" run "$scenario" --timing-log "$out/timing" --quiet --px4 "$px4_build" --px4-out "$out/px4" "${web_args[@]}" \
    > "$out/core.txt" 2> "$out/core.log" &
  core=$!
  pids+=("$core")
  for _ in $(seq 50); do [ -f "$out/px4/x500_0/px4.log" ] && break; sleep 0.2; done
  ln -sf px4/x500_0/px4.log "$out/autopilot.log"
  touch "$out/autopilot.log"
else
  "$bin/hilsim" run "$scenario" --timing-log "$out/timing" --quiet "${web_args[@]}" > "$out/core.txt" 2> "$out/core.log" &
  core=$!
  pids+=("$core")
  "$bin/hilsim-autopilot" -i 0 --gcs none --params none --timing-log "$out/timing" 2> "$out/autopilot.log" &
  pids+=("$!")
  # the camera's calibration as a camera component gives it (CAMERA_INFORMATION,
  # through the autopilot's forwarding and hilsim's router); PX4 serves its own
  # MAVLink, so with PX4 the companion takes the frames' calibration
  companion_extra+=(--intrinsics mavlink)
fi
"$bin/hilsim-companion" -i 0 --guidance "$guidance" --log "$out/companion.csv" --snapshots "$out/frames" \
  --exit-when-landed "${companion_extra[@]}" > "$out/companion.txt" 2> "$out/companion.log" &
companion=$!
pids+=("$companion")
node tools/gcs/mission_gcs.js --port 14550 --vehicles 1 --plan "$plan" --timeout 240 \
  > "$out/gcs.jsonl" 2> "$out/gcs.log" &
gcs=$!

if [ ${#web_args[@]} -gt 0 ]; then
  for _ in $(seq 50); do grep -q "live view at" "$out/core.log" && break; sleep 0.1; done
  url=$(sed -n 's/.*live view at \(http[^ ]*\).*/\1/p' "$out/core.log" | head -1)
  echo "demo: live view at $url"
  # screenshots of the view in mid-flight (headless chromium), next to the other figures
  if [ -n "$url" ] && [ -x /usr/bin/chromium ]; then
    node test/node/web_snapshot.js --url "$url" --out "$out/web" --wait 25 > "$out/web_snapshot.log" 2>&1 &
    pids+=("$!")
  fi
fi
# progress while it flies: the autopilot's and the companion's events as they come
shown_a=0
shown_c=0
started=$SECONDS
while kill -0 "$gcs" 2>/dev/null; do
  sleep 2
  if [ -n "$restart_companion" ] && [ $((SECONDS - started)) -ge "$restart_companion" ]; then
    restart_companion=""
    echo "demo: killing the companion (SIGKILL) at $((SECONDS - started)) s; a new one in 2 s"
    kill -KILL "$companion" 2>/dev/null
    wait "$companion" 2>/dev/null
    sleep 2
    "$bin/hilsim-companion" -i 0 --guidance "$guidance" --log "$out/companion-restarted.csv" \
      --exit-when-landed "${companion_extra[@]}" > "$out/companion-restarted.txt" 2>> "$out/companion.log" &
    companion=$!
    pids+=("$companion")
  fi
  if ! kill -0 "$core" 2>/dev/null; then
    echo "demo: the hilsim core stopped: $(tail -1 "$out/core.log")"
    # a crash report (the signal, the thread, a backtrace) is worth reading whole
    grep -q "fatal signal" "$out/core.log" && sed -n '/fatal signal/,$p' "$out/core.log" | head -40 | sed 's/^/  /'
    kill -TERM "$gcs" 2>/dev/null
    break
  fi
  n=$(wc -l < "$out/autopilot.log")
  [ "$n" -gt "$shown_a" ] && sed -n "$((shown_a + 1)),${n}p" "$out/autopilot.log" |
    grep -aiE "armed|mode |landed state|mission|precision|takeoff|target|land" | sed 's/^/  /'
  shown_a=$n
  n=$(wc -l < "$out/companion.log")
  [ "$n" -gt "$shown_c" ] && sed -n "$((shown_c + 1)),${n}p" "$out/companion.log" | grep -v "autopilot:" | sed 's/^/  /'
  shown_c=$n
done
wait "$gcs"
gcs_status=$?
sleep 1
kill -TERM "$companion" 2>/dev/null
wait "$companion" 2>/dev/null
for p in "${pids[@]:1}"; do kill -TERM "$p" 2>/dev/null; done
kill -INT "$core" 2>/dev/null
wait "$core" 2>/dev/null
wait 2>/dev/null
pids=()

echo
echo "== ground station (through hilsim's router) =="
cat "$out/gcs.jsonl"
echo "== companion =="
cat "$out/companion.txt"
restarted_ok=1
if [ -f "$out/companion-restarted.txt" ]; then
  echo "== the restarted companion =="
  cat "$out/companion-restarted.txt"
  # it must have found the pad again (and, with landing-target guidance, told the autopilot)
  seen=$(sed -n 's/.*pad seen in \([0-9.]*\) %.*/\1/p' "$out/companion-restarted.txt")
  sent=$(sed -n 's/.* \([0-9][0-9]*\) LANDING_TARGET sent.*/\1/p' "$out/companion-restarted.txt")
  if ! awk -v p="${seen:-0}" 'BEGIN { exit !(p > 0) }' ||
     { [ "$guidance" = landing-target ] && [ "${sent:-0}" -eq 0 ]; }; then
    echo "demo: FAILED — the restarted companion did not take over (pad seen ${seen:-0} %, ${sent:-0} LANDING_TARGET sent)"
    restarted_ok=0
  fi
fi
echo
"$python" tools/report/case_study.py --timing "$out/timing" --companion "$out/companion.csv" --out "$out" \
  --pad 0,0 --approach="${approach%,*}" --approach-height "$approach_h" --max-error-cm "$max_error" --max-descent-s "$max_descent"
result=$?
"$bin/hilsim" report "$out/timing" --out "$out/timing-figures" --warmup 100 > "$out/timing-report.txt" 2>&1
echo "timing report (L_sim, T_sns, T_se): $out/timing-report.txt, figures in $out/timing-figures/"
[ -f "$out/web/web-top.png" ] && echo "live view screenshots: $out/web/web-follow.png, $out/web/web-top.png"
[ "$restarted_ok" = 1 ] || exit 1
if [ "$gcs_status" -ne 0 ]; then
  echo "demo: FAILED — the ground station did not see the mission through (see $out/gcs.jsonl and $out/*.log)"
  exit 1
fi
exit "$result"
