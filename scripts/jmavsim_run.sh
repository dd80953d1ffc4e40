#!/usr/bin/env bash
# jMAVSim as the PX4 comparisons run it (bench_px4_cpu.sh, px4_takeoff_hold.sh):
# headless, lockstep, 250 Hz, PX4 instance 0 on TCP 4560, at PX4's speed factor.
# Replaces itself with the java process, so the caller's $! is jMAVSim's pid.
#   HILSIM_JMAVSIM=<jMAVSim>/out/production scripts/jmavsim_run.sh SPEED [JAVA_OPTION...]
set -u
speed=${1:?speed factor}; shift
cd "${HILSIM_JMAVSIM:?set HILSIM_JMAVSIM to the out/production directory of a jMAVSim build}" || exit 2
PX4_SIM_SPEED_FACTOR=$speed exec java --add-exports java.base/java.lang=ALL-UNNAMED \
  --add-exports java.desktop/sun.awt=ALL-UNNAMED --add-exports java.desktop/sun.java2d=ALL-UNNAMED \
  "$@" -jar jmavsim_run.jar -tcp 127.0.0.1:4560 -r 250 -lockstep -no-gui
