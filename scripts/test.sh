#!/usr/bin/env bash
# Sets up a fresh Debian 12 machine, builds hilsim and runs every test.
# Usage: scripts/test.sh [--sanitizers]   (the default run, under 15 minutes on 2 cores;
#        with --sanitizers, as in CI, about 15 more: scripts/sanitizer_test.sh)
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
preset=default
[ "${CI:-}" = "true" ] && preset=ci
cmake --preset "$preset" >/dev/null
cmake --build --preset "$preset" -j "$(nproc)"
ctest --preset "$preset"
# CI (or --sanitizers): the concurrency tests under TSan, codec/io/router under ASan+UBSan
if [ "${CI:-}" = "true" ] || [ "${1:-}" = "--sanitizers" ]; then
  scripts/sanitizer_test.sh
fi
