#!/usr/bin/env bash
# The case study with an unmodified PX4 SITL (started by hilsim): PX4's own
# precland on hilsim-companion's LANDING_TARGET, with the case study's PX4
# parameters (scenarios/px4/vision_landing.env). PX4 lands within 1.2-4.9 cm
# here (docs/case-study.md, five seeds); this test's error target is 6 cm,
# the demo's 5 cm plus room for the turbulence's scatter.
# usage: px4_case_study_test.sh HILSIM_BUILD_DIR [--guidance offboard]
# needs HILSIM_PX4_BUILD=<PX4-Autopilot>/build/px4_sitl_default; without it:
# exit 77, which ctest reports as skipped, never as passed.
set -u
build=$1
shift
px4=${HILSIM_PX4_BUILD:-}
if [ -z "$px4" ]; then
  echo "SKIP: HILSIM_PX4_BUILD is not set (a PX4 build: <PX4-Autopilot>/build/px4_sitl_default; see docs/autopilots/px4.md)"
  exit 77
fi
if [ ! -x "$px4/bin/px4" ]; then
  echo "HILSIM_PX4_BUILD=$px4 has no bin/px4" >&2
  exit 1
fi
pkill -x px4 2>/dev/null
exec "$(dirname "$0")/demo.sh" --no-setup --build "$build" --autopilot px4 --px4 "$px4" --max-error-cm 6 \
  --out "$build/test-out/cs-px4$([ $# -gt 0 ] && echo -offboard)" "$@"
