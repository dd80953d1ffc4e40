# Sourced by the ArduPilot SITL test scripts that run `hilsim run --ardupilot`:
# finds the checkout (HILSIM_ARDUPILOT_DIR; without it the test is skipped,
# exit 77), makes a scratch directory and a cleanup that stops what the test
# started (SIGINT: hilsim then kills its ArduPilots) and removes it.
#   . scripts/ardupilot_test_common.sh   -> ap, src, work, pids
src=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
ap=${HILSIM_ARDUPILOT_DIR:-}
if [ -z "$ap" ]; then
  echo "SKIP: HILSIM_ARDUPILOT_DIR is not set (an ArduPilot checkout with build/sitl/bin/arducopter; docs/autopilots/ardupilot.md)"
  exit 77
fi
work=$(mktemp -d)
pids=()
cleanup() {
  for p in "${pids[@]}"; do kill -INT "$p" 2>/dev/null; done
  wait 2>/dev/null
  [ "${KEEP:-}" = 1 ] || rm -rf "$work"
}
trap cleanup EXIT
