# Sourced by the PX4 SITL test scripts: finds the PX4 build (HILSIM_PX4_BUILD;
# without it the test is skipped, exit 77), makes a scratch directory and a
# cleanup that kills what the test started and the PX4 of $instance.
#   instance=N; . scripts/px4_test_common.sh   -> px4, src, work, pids
src=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
px4=${HILSIM_PX4_BUILD:-}
if [ -z "$px4" ]; then
  echo "SKIP: HILSIM_PX4_BUILD is not set (a PX4 build: <PX4-Autopilot>/build/px4_sitl_default; see docs/autopilots/px4.md)"
  exit 77
fi
if [ ! -x "$px4/bin/px4" ] || [ ! -d "$px4/etc" ]; then
  echo "FAIL: HILSIM_PX4_BUILD=$px4 has no bin/px4 and etc/ (build it with make px4_sitl_default)"
  exit 1
fi
work=$(mktemp -d)
pids=()
cleanup() {
  for p in "${pids[@]}"; do kill -KILL "$p" 2>/dev/null; done
  pkill -KILL -f "$px4/bin/px4 -d -i $instance" 2>/dev/null
  wait 2>/dev/null
  [ "${KEEP:-}" = 1 ] || rm -rf "$work"
}
trap cleanup EXIT
