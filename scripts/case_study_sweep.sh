#!/usr/bin/env bash
# The paper's "board too slow" experiment (§6.2): the case study with the
# companion run as a slower computer (--cpu-cap F: each frame's result comes
# 1/F times later than this machine would give it, frames that arrive while
# busy are skipped), for both ways of pairing a frame with the vehicle's
# estimate: at its capture time (hilsim-companion's default) and at the time
# the result is ready (what a naive implementation does, and what the paper's
# first attempt on the Navio+ board amounted to). Guidance: offboard, the
# paper's method. One landing per point, about a minute each; writes
# out/case-study-sweep/sweep.csv and sweep.png (error against the frames
# processed per second). Not part of the tests:
#   scripts/case_study_sweep.sh [CAP...]      (default 1 0.02 0.005 0.002 0.001)
set -uo pipefail
cd "$(dirname "$0")/.."
out=out/case-study-sweep
rm -rf "$out"
mkdir -p "$out"
caps=("$@")
[ ${#caps[@]} -eq 0 ] && caps=(1 0.02 0.005 0.002 0.001)
runs=()
for pair in capture latest; do
  for c in "${caps[@]}"; do
    [ "$c" = 1 ] && [ "$pair" = latest ] && continue  # no delay: the same run
    name="${pair}_cap_$c"
    echo "sweep: a computer $c times as fast as this one, frames paired at $pair"
    scripts/demo.sh --no-setup --guidance offboard --cpu-cap "$c" --pair "$pair" \
      --max-error-cm 1000 --max-descent-s 1000 --out "$out/$name" > "$out/$name.txt" 2>&1
    grep -E "landing error|descent:|did not land|frames/s processed|FAILED" "$out/$name.txt" | sed 's/^/  /'
    runs+=("$out/$name")
  done
done
/usr/bin/python3 tools/report/case_study_sweep.py --out "$out" "${runs[@]}"
