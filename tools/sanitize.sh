#!/usr/bin/env bash
# The sanitizer runs, once setup.sh has installed the packages: `tools/sanitize.sh [asan|tsan|all]`
# (default all). `tools/setup.sh test` (so CI) calls `tools/sanitize.sh tsan` after the normal suite;
# the ASan+UBSan suite is not part of it yet (not clean, see the README's Robustness section).
#   build-asan/  AddressSanitizer + UndefinedBehaviorSanitizer (KNURL_SANITIZE): the whole CTest
#                suite, the fuzz corpus replay included, any report fails the run
#   build-tsan/  ThreadSanitizer (KNURL_TSAN): knurl_raster_tests, the rasterizer's multi-threaded
#                tests, with 2 threads; tools/tsan.supp holds the (oneTBB-internal) suppressions
# Both build at -O1 with the scalar, AVX2 and AVX-512 Highway targets only (1, 8 and 16 lanes;
# the release build keeps all), which halves their compile time. Only the needed targets are built.
set -euo pipefail
cd "$(dirname "$0")/.."
which=${1:-all}
case "$which" in
  asan|tsan|all) ;;
  *) echo "usage: tools/sanitize.sh [asan|tsan|all]" >&2; exit 2 ;;
esac
jobs=$(nproc)
common=(-DCMAKE_BUILD_TYPE=RelWithDebInfo "-DCMAKE_CXX_FLAGS_RELWITHDEBINFO=-O1 -g1"
        -DKNURL_BUILD_PEER=OFF "-DKNURL_HWY_DISABLED_TARGETS=(HWY_SSSE3|HWY_SSE4|HWY_AVX3_DL)")

# Any sanitizer report aborts the process, so CTest sees a failed test.
export ASAN_OPTIONS="abort_on_error=1:detect_leaks=1:strict_string_checks=1:detect_stack_use_after_return=1"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
export LSAN_OPTIONS="suppressions=$(pwd)/tools/lsan.supp:print_suppressions=0"
export TSAN_OPTIONS="halt_on_error=1:second_deadlock_stack=1:suppressions=$(pwd)/tools/tsan.supp"

if [ "$which" != tsan ]; then
  echo "sanitize: AddressSanitizer + UndefinedBehaviorSanitizer (build-asan)"
  cmake -S . -B build-asan "${common[@]}" -DKNURL_SANITIZE=ON >/dev/null
  cmake --build build-asan -j"$jobs" --target knurl_tests knurl
  ctest --test-dir build-asan --output-on-failure -j"$jobs"
fi

if [ "$which" != asan ]; then
  echo "sanitize: ThreadSanitizer (build-tsan)"
  cmake -S . -B build-tsan "${common[@]}" -DKNURL_TSAN=ON >/dev/null
  cmake --build build-tsan -j"$jobs" --target knurl_raster_tests
  # The million-triangle case runs the grid case's code paths at 10x TSan's cost: left to the other runs.
  build-tsan/tests/knurl_raster_tests '~a million tiny*'
fi
