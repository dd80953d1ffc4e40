#!/bin/bash
# docs/autopilot-parameters.md must be what the parameter table generates.
# usage: check_parameters_doc.sh HILSIM_AUTOPILOT_BINARY DOC_PAGE
set -euo pipefail
bin=$1 page=$2
if ! diff -u "$page" <("$bin" --parameters-md); then
  echo "check_parameters_doc: $page differs from the parameter table (src/autopilot/parameter_table.cpp)." >&2
  echo "regenerate it: $bin --parameters-md > $page" >&2
  exit 1
fi
echo "check_parameters_doc: $page matches the parameter table"
