#!/usr/bin/env bash
# The whole project under AddressSanitizer, LeakSanitizer and UndefinedBehaviorSanitizer:
# configures <root>/build-asan with NAOWALK_SANITIZE, builds it, runs every CTest test, and
# fails if a test fails or if any sanitizer wrote a report (also from a child process whose
# exit status a test script swallows: reports go to files under build-asan/sanitizer-logs/).
#
#   tools/scripts/sanitize.sh [extra cmake -D options]
#   JOBS=2 (build and ctest parallelism), BUILD_DIR=<dir> (default <root>/build-asan),
#   CTEST_ARGS="-R sim_" (extra ctest arguments, e.g. a subset).
#
# Leak suppressions: tests/fuzz/lsan.supp, one commented line per known third-party leak.
# Prints the build and test wall times; exit status 0 only for a clean run.
set -euo pipefail

root=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
build=${BUILD_DIR:-$root/build-asan}
jobs=${JOBS:-2}
supp=$root/tests/fuzz/lsan.supp
logs=$build/sanitizer-logs

# MPI stays out: OpenMPI's own allocations at MPI_Finalize are not ours to report.
cmake -S "$root" -B "$build" -DNAOWALK_SANITIZE=ON -DNAOWALK_WITH_MPI=OFF -DCMAKE_BUILD_TYPE=RelWithDebInfo "$@"

start=$SECONDS
cmake --build "$build" -j "$jobs"
build_s=$((SECONDS - start))
echo "sanitize.sh: build took ${build_s} s"

rm -rf "$logs"
mkdir -p "$logs"
export ASAN_OPTIONS="detect_leaks=1:abort_on_error=1:log_path=$logs/asan"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1:log_path=$logs/ubsan"
lsan="report_objects=1:print_suppressions=0"  # suppressed leaks write no log file
if [[ -f $supp ]]; then lsan="$lsan:suppressions=$supp"; fi
export LSAN_OPTIONS="$lsan"

start=$SECONDS
ctest_rc=0
# shellcheck disable=SC2086  # CTEST_ARGS is a list of arguments
ctest --test-dir "$build" -j "$jobs" --output-on-failure ${CTEST_ARGS:-} || ctest_rc=$?
test_s=$((SECONDS - start))
echo "sanitize.sh: tests took ${test_s} s (ctest exit status $ctest_rc)"

reports=$(find "$logs" -type f | sort)
if [[ -n $reports ]]; then
  echo "sanitize.sh: sanitizer reports:"
  for f in $reports; do
    echo "==== $f"
    cat "$f"
  done
fi
if [[ $ctest_rc -ne 0 || -n $reports ]]; then
  echo "sanitize.sh: FAILED (build ${build_s} s, tests ${test_s} s)"
  exit 1
fi
echo "sanitize.sh: clean (build ${build_s} s, tests ${test_s} s)"
