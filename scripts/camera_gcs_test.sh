#!/usr/bin/env bash
# End-to-end test (run by ctest): an independent ground station
# (tools/gcs/camera_gcs.js, node-mavlink) finds the vehicle's camera through
# hilsim's router as QGroundControl does — camera heartbeat, then
# CAMERA_INFORMATION, VIDEO_STREAM_INFORMATION, CAMERA_SETTINGS,
# STORAGE_INFORMATION, CAMERA_CAPTURE_STATUS — and takes two pictures. The
# stream URI must name the camera's video port, and both pictures must be
# announced with a geotag where the vehicle stands and a file:// URL of a
# JPEG that exists.
#   scripts/camera_gcs_test.sh BUILD_DIR GCS_PORT VIDEO_PORT
set -uo pipefail
build=$1 gcs_port=$2 video_port=$3
root=$(cd "$(dirname "$0")/.." && pwd)
work=$(mktemp -d)
pids=()
cleanup() { for p in "${pids[@]}"; do kill -TERM "$p" 2>/dev/null; done; wait 2>/dev/null; rm -rf "$work"; }
trap cleanup EXIT
cat > "$work/scenario.yaml" <<YAML
scenario: {name: camera-gcs, duration_s: 60, origin: {lat_deg: 47.397742, lon_deg: 8.545594, alt_m: 488.0}}
vehicles:
  - name: cam
    model: x500
    companion: none
    pose: {north_m: 3, east_m: 4}
    link: {kind: none, route_mavlink: true}
    cameras:
      - {name: down, width: 320, height: 240, fov_deg: 60, rate_hz: 15, shm: false,
         video: 127.0.0.1:$video_port, capture_dir: $work/captures}
ground_stations: [udp:127.0.0.1:$gcs_port]
world: {file: landing.xml}
YAML
node "$root/tools/gcs/camera_gcs.js" --port "$gcs_port" --images 2 --every 0.5 --timeout 45 \
  > "$work/gcs.json" 2> "$work/gcs.log" &
gcs=$!
pids+=("$gcs")
"$build/apps/hilsim" run "$work/scenario.yaml" > "$work/core.txt" 2> "$work/core.log" &
pids+=("$!")
wait "$gcs"
rc=$?
cat "$work/gcs.json"
if [ "$rc" -ne 0 ]; then
  echo "camera_gcs.js failed ($rc)"; tail -5 "$work/gcs.log"; tail -10 "$work/core.log"; exit 1
fi
# the checks, on the ground station's own record
node -e '
const r = JSON.parse(require("fs").readFileSync(process.argv[1], "utf8"));
const fs = require("fs");
const fail = (m) => { console.log("FAIL: " + m); process.exit(1); };
if (!r.camera || r.camera.model !== "down" || r.camera.width !== 320) fail("CAMERA_INFORMATION: " + JSON.stringify(r.camera));
if (!(r.camera.flags & 2)) fail("CAMERA_CAP_FLAGS_CAPTURE_IMAGE missing");
if (!(r.camera.flags & 256)) fail("CAMERA_CAP_FLAGS_HAS_VIDEO_STREAM missing");
if (!r.video || r.video.uri !== "udp://0.0.0.0:" + process.argv[2] || !r.video.running) fail("VIDEO_STREAM_INFORMATION: " + JSON.stringify(r.video));
if (!r.storage || r.storage.status !== 2 || !(r.storage.free_mib > 0)) fail("STORAGE_INFORMATION: " + JSON.stringify(r.storage));
if (!r.settings || r.settings.mode !== 0) fail("CAMERA_SETTINGS");
if (r.captured.length !== 2) fail("expected 2 images");
// 3 m north, 4 m east of the origin: 2.7e-5 deg of latitude, 5.3e-5 deg of longitude
r.captured.forEach((c, i) => {
  if (c.image_index !== i || c.result !== 1) fail("image " + i + ": " + JSON.stringify(c));
  if (Math.abs(c.lat - (47.397742 + 3 / 111200)) > 3e-7 || Math.abs(c.lon - (8.545594 + 4 / 75300)) > 5e-7)
    fail("geotag " + c.lat + ", " + c.lon);
  const path = c.file_url.replace(/^file:\/\//, "");
  const b = fs.readFileSync(path);
  if (b[0] !== 0xff || b[1] !== 0xd8) fail(path + " is not a JPEG");
});
if (r.captured[1].time_boot_ms - r.captured[0].time_boot_ms < 500) fail("pictures less than 0.5 s apart");
console.log("camera found, stream " + r.video.uri + ", " + r.captured.length + " geotagged pictures");
' "$work/gcs.json" "$video_port"
