#!/usr/bin/env bash
# Proves that the include roots enforce the layers: with exactly the roots
# the autopilot library sees (its own and those of what it links), an
# autopilot header compiles and a simulator header does not.
# usage: check_include_roots.sh CXX BUILD_DIR
set -u
cxx=$1 build=$2
roots=(-I"$build/include/autopilot" -I"$build/include/geo" -I"$build/include/math" -I"$build/include/common"
       -I"$build/include/mavlink" -I"$build/src/mavlink/include" -isystem /usr/include/eigen3)
probe() { printf '#include "%s"\n' "$1" | "$cxx" -std=c++20 -fsyntax-only "${roots[@]}" -x c++ - 2>&1; }
if ! out=$(probe autopilot/airframe.h); then
  echo "FAIL: autopilot/airframe.h does not compile with the autopilot's own roots:"; echo "$out"; exit 1
fi
if out=$(probe sim/vehicle.h); then
  echo "FAIL: sim/vehicle.h compiled with the autopilot's roots: the layers are not enforced"; exit 1
fi
echo "ok: autopilot sees its own layers; including sim/vehicle.h from it fails:"
echo "$out" | grep -m1 "sim/vehicle.h"
