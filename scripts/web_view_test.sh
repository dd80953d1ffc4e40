#!/usr/bin/env bash
# The live view end to end (run by ctest): hilsim runs the landing field with
# the reference autopilot, a driven cart and a small camera, serving the view
# on a port the OS picks; test/node/web_view_test.js drives Debian's chromium
# (playwright-core) against it with its own node-mavlink ground station.
# Screenshots land in OUT (default out/web).
#   scripts/web_view_test.sh BUILD_DIR GCS_PORT HIL_PORT [OUT]
set -uo pipefail
build=$1 gcs_port=$2 hil_port=$3 out=${4:-out/web}
root=$(cd "$(dirname "$0")/.." && pwd)
chromium=${HILSIM_CHROMIUM:-/usr/bin/chromium}
if [ ! -x "$chromium" ]; then
  echo "web view test: no chromium at $chromium (scripts/setup.sh installs Debian's)"; exit 1
fi
work=$(mktemp -d)
pids=()
cleanup() { for p in "${pids[@]}"; do kill -TERM "$p" 2>/dev/null; done; wait 2>/dev/null; rm -rf "$work"; }
trap cleanup EXIT
cat > "$work/scenario.yaml" <<YAML
scenario: {name: web-view-test, sim_rate_hz: 250, sync: lockstep, speed: 1, seed: 7, realtime: false}
environment: {wind: {mean_ned_m_s: [1.0, 0.5, 0.0], turbulence: {enabled: true}}}
vehicles:
  - name: x500_0
    model: x500
    pose: {north_m: 1.0, east_m: 2.0}
    companion: none
    link: {kind: px4-sitl, port: $hil_port, timeout_s: 2.0, route_mavlink: true}
    cameras:
      - {name: down, width: 320, height: 240, fov_deg: 70, rate_hz: 5, position_frd_m: [0, 0, 0.1],
         gimbal: {mode: stabilized, pitch_deg: -90}}
ground_stations: [udp:127.0.0.1:$gcs_port]
world:
  file: landing.xml
  objects:
    - {name: cart, shape: box, size_m: [1.2, 0.8, 0.6], position_ned_m: [-6, -4, -0.3], rgba: [0.1, 0.4, 0.9, 1], driven: true}
YAML
"$build/apps/hilsim" run "$work/scenario.yaml" --quiet --web 127.0.0.1:0 > "$work/core.txt" 2> "$work/core.log" &
pids+=("$!")
"$build/apps/hilsim-autopilot" -i 0 --hil "tcp:127.0.0.1:$hil_port" --gcs none --offboard none --params none --quiet \
  2> "$work/ap.log" &
pids+=("$!")
url=""
for _ in $(seq 1 100); do
  url=$(sed -n 's/.*live view at \(http[^ ]*\).*/\1/p' "$work/core.log" | head -1)
  [ -n "$url" ] && break
  sleep 0.1
done
if [ -z "$url" ]; then echo "web view test: hilsim printed no URL"; cat "$work/core.log"; exit 1; fi
echo "view at $url"
node "$root/test/node/web_view_test.js" --url "$url" --gcs-port "$gcs_port" --out "$out" --chromium "$chromium"
status=$?
[ "$status" -eq 0 ] || { echo "--- core log"; tail -20 "$work/core.log"; echo "--- autopilot log"; tail -10 "$work/ap.log"; }
exit "$status"
