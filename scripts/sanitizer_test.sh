#!/usr/bin/env bash
# The concurrency tests under ThreadSanitizer and the codec / io / router
# tests under AddressSanitizer + UBSan (issue 14: races and memory errors are
# failures, not warnings). Run by scripts/test.sh in CI after the main suite;
# by hand: scripts/sanitizer_test.sh [tsan|asan] (both when not given).
# Builds only the test binaries it runs, in build-tsan/ and build-asan/.
#   scripts/sanitizer_test.sh whole   (not CI: about 45 minutes on 2 cores)
# builds everything with each and runs the whole ctest suite under ASan +
# UBSan and every unit/integration test binary under TSan.
set -euo pipefail
cd "$(dirname "$0")/.."
which=${1:-all}
jobs=$(nproc)

if [ "$which" = whole ]; then
  cmake --preset asan >/dev/null
  cmake --build build-asan -j "$jobs"
  # leaks are left to the CI run above (Mesa, GStreamer and MuJoCo keep caches to exit)
  (cd build-asan && ASAN_OPTIONS="detect_leaks=0 abort_on_error=1" \
    UBSAN_OPTIONS="print_stacktrace=1 halt_on_error=1" ctest -j "$jobs" --timeout 600 --output-on-failure -E "format|install")
  cmake --preset tsan >/dev/null
  cmake --build build-tsan -j "$jobs"
  export TSAN_OPTIONS="halt_on_error=1 second_deadlock_stack=1 suppressions=$PWD/tools/tsan.supp"
  for t in common math geo mavlink io router sim camera_client world render autopilot companion runtime web; do
    # Mesa's LLVM JIT (software GL) holds more locks at once than TSan's deadlock detector can track
    opts=$TSAN_OPTIONS
    [ "$t" = render ] && opts="$TSAN_OPTIONS detect_deadlocks=0"
    echo "sanitizer_test: tsan $t"
    TSAN_OPTIONS=$opts GTEST_FILTER='-Cameras.AGroundStationDecodesTheRtpH264Video:Cameras.AGroundStationDiscoversTheCameraAndItsStreamThroughTheRouter' \
      "build-tsan/src/$t/${t}_test" --gtest_brief=1
  done
  echo "sanitizer_test: whole suite OK"
  exit 0
fi

run() {  # run BUILD_DIR BINARY...
  local dir=$1
  shift
  for t in "$@"; do
    echo "sanitizer_test: $dir/$t"
    local start=$SECONDS
    "$dir/$t" --gtest_brief=1
    echo "sanitizer_test: $t passed in $((SECONDS - start)) s"
  done
}

if [ "$which" = all ] || [ "$which" = tsan ]; then
  # the threads: SPSC queues, mailboxes and seqlocks (common), the reactor (io),
  # the router's thread crossings, the camera frames' shared-memory ring between a writer and
  # a reader thread (camera_client), and the core's shards, ground-station and SE threads (runtime)
  cmake --preset tsan >/dev/null
  cmake --build build-tsan -j "$jobs" --target common_test io_test router_test camera_client_test runtime_test
  export TSAN_OPTIONS="halt_on_error=1 second_deadlock_stack=1 suppressions=$PWD/tools/tsan.supp ${TSAN_OPTIONS:-}"
  run build-tsan src/common/common_test src/io/io_test src/router/router_test src/camera_client/camera_client_test
  # the RTP/H.264 video tests are left out: their threads are GStreamer's and x264's, built
  # without TSan, whose internal hand-offs it cannot see (tools/tsan.supp lists the rest)
  GTEST_FILTER='-Cameras.AGroundStationDecodesTheRtpH264Video:Cameras.AGroundStationDiscoversTheCameraAndItsStreamThroughTheRouter' \
    run build-tsan src/runtime/runtime_test
  unset TSAN_OPTIONS
fi
if [ "$which" = all ] || [ "$which" = asan ]; then
  cmake --preset asan >/dev/null
  cmake --build build-asan -j "$jobs" --target common_test mavlink_test io_test router_test camera_client_test
  ASAN_OPTIONS="detect_leaks=1 ${ASAN_OPTIONS:-}" UBSAN_OPTIONS="print_stacktrace=1 ${UBSAN_OPTIONS:-}" \
    run build-asan src/common/common_test src/mavlink/mavlink_test src/io/io_test src/router/router_test \
    src/camera_client/camera_client_test
fi
echo "sanitizer_test: OK"
