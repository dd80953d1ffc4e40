#!/usr/bin/env bash
# Installs the build into a temporary prefix, moves the prefix, and runs the
# programs from there with no hilsim variable set: they must find their
# presets, airframes, scenarios and scripts relative to bin/, and no
# program may carry a path of the source or build tree.
# usage: check_install.sh BUILD_DIR SOURCE_DIR
set -euo pipefail
build=$1 source=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cmake --install "$build" --prefix "$work/first" >/dev/null
mv "$work/first" "$work/moved"
prefix=$work/moved
unset HILSIM_DATA_DIR HILSIM_MODEL_PATH HILSIM_AIRFRAME_PATH HILSIM_PLUGIN_PATH
cd "$work"
fail() { echo "FAIL: $*"; exit 1; }

for f in bin/hilsim bin/hilsim-model bin/hilsim-autopilot bin/hilsim-companion include/hilsim/sim/model_plugin.h \
         share/hilsim/presets/x500.yaml share/hilsim/airframes/4001_x500.yaml \
         share/hilsim/scenarios/x500_px4_sitl.yaml share/hilsim/tools/report/hilsim_report.py; do
  [ -e "$prefix/$f" ] || fail "$f not installed"
done
for b in "$prefix"/bin/*; do
  if strings "$b" | grep -q -e "$source" -e "$build"; then fail "$b names the source or build tree"; fi
done
# a scenario by the installed path: builds every vehicle from the installed presets
"$prefix/bin/hilsim" validate "$prefix/share/hilsim/scenarios/x500_px4_sitl.yaml" >/dev/null ||
  fail "hilsim validate from the prefix"
# a preset by name
"$prefix/bin/hilsim-model" x500 --seconds 0.5 --out "$work/x500.csv" >/dev/null || fail "hilsim-model x500"
[ "$(wc -l < "$work/x500.csv")" -gt 10 ] || fail "hilsim-model wrote no rows"
# the example C model plug-in: loads from <prefix>/lib/hilsim, and a copy elsewhere is refused
plugin=$prefix/lib/hilsim/libhilsim_c_quadrotor.so
[ -f "$plugin" ] || fail "lib/hilsim/libhilsim_c_quadrotor.so not installed"
printf 'type: c_model\nlibrary: %s\n' "$plugin" > "$work/cquad.yaml"
"$prefix/bin/hilsim-model" "$work/cquad.yaml" --seconds 0.2 --out "$work/cquad.csv" >/dev/null ||
  fail "hilsim-model with the installed plug-in"
cp "$plugin" "$work/copy.so"
printf 'type: c_model\nlibrary: copy.so\n' > "$work/copy.yaml"
if "$prefix/bin/hilsim-model" "$work/copy.yaml" --seconds 0.2 --out "$work/copy.csv" 2> "$work/copy.err" >/dev/null; then
  fail "a plug-in outside the plug-in directories was loaded"
fi
grep -q "is not in a plug-in directory" "$work/copy.err" || fail "no clear refusal: $(cat "$work/copy.err")"
# the autopilot's airframes by SYS_AUTOSTART id
list=$("$prefix/bin/hilsim-autopilot" --list-airframes) || fail "hilsim-autopilot --list-airframes"
for id in 4001 10016 6001; do
  echo "$list" | grep -q "^$id	.*$prefix/share/hilsim/airframes/" || fail "airframe $id not found in the prefix: $list"
done
echo "ok: installed, moved, and run from $prefix"
echo "$list"
