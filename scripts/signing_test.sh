#!/usr/bin/env bash
# MAVLink 2 signing on a ground-station link, end to end (run by ctest): the
# reference autopilot behind hilsim's router, a node-mavlink ground station
# that signs with a passphrase, the router's GCS link requiring signatures
# made with the same key (a 0600 key file) and signing what it sends. The
# signed request is answered, signed; the unsigned one never reaches the
# autopilot and is counted as rejected in the core's summary.
#   scripts/signing_test.sh BUILD_DIR GCS_PORT SIM_PORT
set -uo pipefail
build=$1 gcs_port=$2 sim_port=$3
root=$(cd "$(dirname "$0")/.." && pwd)
work=$(mktemp -d)
pids=()
cleanup() { for p in "${pids[@]}"; do kill -TERM "$p" 2>/dev/null; done; wait 2>/dev/null; rm -rf "$work"; }
trap cleanup EXIT
status=0
printf 'hilsim signing test passphrase\n' > "$work/gcs.key"
chmod 600 "$work/gcs.key"
cat > "$work/scenario.yaml" <<YAML
scenario: {name: signing-test, sim_rate_hz: 250, sync: lockstep, speed: 1, realtime: false}
vehicles:
  - {name: uav, model: x500, companion: none, link: {kind: px4-sitl, port: $sim_port, route_mavlink: true}}
ground_stations:
  - {endpoint: "udp:127.0.0.1:$gcs_port", signing: {key_file: gcs.key, require: true, sign_outgoing: true, link_id: 2}}
YAML
node "$root/tools/gcs/signed_gcs.js" --port "$gcs_port" --passphrase "hilsim signing test passphrase" --timeout 40 \
  > "$work/gcs.json" 2> "$work/gcs.log" &
gcs=$!
"$build/apps/hilsim" run "$work/scenario.yaml" > "$work/core.txt" 2> "$work/core.log" &
core=$!
pids+=("$core")
"$build/apps/hilsim-autopilot" -i 0 --hil "tcp:127.0.0.1:$sim_port" --gcs none --offboard none --params none \
  --quiet 2> "$work/ap.log" &
pids+=("$!")
wait "$gcs" || status=1
cat "$work/gcs.json"
kill -INT "$core"
wait "$core" 2>/dev/null
grep "signed (required)" "$work/core.txt" || { echo "no signing counters in the core's summary"; status=1; }
grep -qE "signed \(required\): in [1-9][0-9]* accepted, [1-9][0-9]* unsigned rejected" "$work/core.txt" ||
  { echo "the core did not accept signed and reject unsigned frames"; status=1; }
# a key others can read is refused before anything runs
chmod 644 "$work/gcs.key"
if "$build/apps/hilsim" validate "$work/scenario.yaml" > "$work/validate.txt" 2>&1; then
  echo "a 0644 key file was accepted"; status=1
else
  grep -o "can be read or changed by others.*" "$work/validate.txt"
fi
[ "$status" -eq 0 ] || { echo "--- gcs log"; cat "$work/gcs.log"; echo "--- core"; tail -20 "$work/core.log"; }
exit "$status"
