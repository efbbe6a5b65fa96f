#!/usr/bin/env bash
# The sanitizer runs, once setup.sh has installed the packages: `tools/sanitize.sh [asan|tsan|all]`
# (default all). `tools/setup.sh test` (so CI) calls `tools/sanitize.sh all` after the normal suite.
#   build-asan/  AddressSanitizer + UndefinedBehaviorSanitizer (KNURL_SANITIZE), built with clang++:
#                the whole CTest suite, the fuzz corpus replay included. Any report fails the run,
#                also one from a knurl process a CLI test started (reports go to
#                build-asan/sanitizer-reports/, which must stay empty). Only the AVX-512 Highway
#                target (AVX2 on a CPU without AVX-512) is compiled: the static target of
#                -march=skylake-avx512 with HWY_COMPILE_ONLY_STATIC, the path this CPU and CI
#                dispatch to in the release build. The scalar (EMU128) and AVX2 paths are covered
#                by the release suite only. Why: gcc 12 needed 26 CPU-minutes for this build with
#                three targets (one shader file alone 5 min); clang 14 with one target needs
#                10.5 (633 CPU-seconds, about 5.5 minutes on 2 cores), its run about 5 more
#                CPU-minutes.
#                tools/lsan.supp holds the (third-party) leak suppressions.
#   build-tsan/  ThreadSanitizer (KNURL_TSAN, gcc): knurl_raster_tests, the rasterizer's
#                multi-threaded tests, with 2 threads; tools/tsan.supp holds the (oneTBB-internal)
#                suppressions. Built at -O1 with the scalar, AVX2 and AVX-512 Highway targets only.
# Both build at -O1 and only the needed targets.
set -euo pipefail
cd "$(dirname "$0")/.."
which=${1:-all}
case "$which" in
  asan|tsan|all) ;;
  *) echo "usage: tools/sanitize.sh [asan|tsan|all]" >&2; exit 2 ;;
esac
jobs=$(nproc)
common=(-DCMAKE_BUILD_TYPE=RelWithDebInfo "-DCMAKE_CXX_FLAGS_RELWITHDEBINFO=-O1 -g1"
        -DKNURL_BUILD_PEER=OFF)
# The AVX-512 target needs AVX512F/BW/DQ/VL (Highway's HWY_AVX3); without them the AVX2 one.
asan_march=skylake-avx512
for flag in avx512f avx512bw avx512dq avx512vl; do
  grep -qw "$flag" /proc/cpuinfo || asan_march=haswell
done

# Any sanitizer report aborts the process, so CTest sees a failed test.
reports=$(pwd)/build-asan/sanitizer-reports
export ASAN_OPTIONS="abort_on_error=1:detect_leaks=1:strict_string_checks=1:detect_stack_use_after_return=1:log_path=$reports/asan"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1:log_path=$reports/ubsan"
export LSAN_OPTIONS="suppressions=$(pwd)/tools/lsan.supp:print_suppressions=0"
export TSAN_OPTIONS="halt_on_error=1:second_deadlock_stack=1:suppressions=$(pwd)/tools/tsan.supp"

if [ "$which" != tsan ]; then
  echo "sanitize: AddressSanitizer + UndefinedBehaviorSanitizer (build-asan)"
  # CMake keeps the compiler a build folder was first configured with: one left by gcc is redone.
  if [ -f build-asan/CMakeCache.txt ] &&
     ! grep -q '^CMAKE_CXX_COMPILER:.*clang++$' build-asan/CMakeCache.txt; then
    rm -rf build-asan
  fi
  CXX=clang++ cmake -S . -B build-asan "${common[@]}" -DKNURL_SANITIZE=ON \
    "-DCMAKE_CXX_FLAGS=-march=$asan_march -DHWY_COMPILE_ONLY_STATIC" >/dev/null
  # The build runs knurl_tests once to list its tests: that process reports there too.
  rm -rf "$reports" && mkdir -p "$reports"
  cmake --build build-asan -j"$jobs" --target knurl_tests knurl
  status=0
  ctest --test-dir build-asan --output-on-failure -j"$jobs" || status=$?
  # A CLI test that expects knurl to fail would also pass if knurl aborted on a report.
  if [ -n "$(ls -A "$reports")" ]; then
    echo "sanitize: sanitizer reports in $reports:" >&2
    cat "$reports"/* >&2
    status=1
  fi
  [ "$status" -eq 0 ] || exit "$status"
fi

if [ "$which" != asan ]; then
  echo "sanitize: ThreadSanitizer (build-tsan)"
  cmake -S . -B build-tsan "${common[@]}" -DKNURL_TSAN=ON \
    "-DKNURL_HWY_DISABLED_TARGETS=(HWY_SSSE3|HWY_SSE4|HWY_AVX3_DL)" >/dev/null
  cmake --build build-tsan -j"$jobs" --target knurl_raster_tests
  # The million-triangle case runs the grid case's code paths at 10x TSan's cost: left to the other runs.
  build-tsan/tests/knurl_raster_tests '~a million tiny*'
fi
