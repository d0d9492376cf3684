#!/usr/bin/env bash
# Configures and builds naowalk in ./build (Release).
#   tools/scripts/build.sh [cmake -D options]            everything: the CLI, libraries, tests, benchmarks, Python
#   tools/scripts/build.sh --demo [cmake -D options]     the CLI alone (what tools/demo.sh runs)
# The compiler's output goes to build/build.log; one progress line is shown (rewritten in place
# on a terminal), and the log's end if the build fails. NAOWALK_JOBS sets the parallelism (2).
set -euo pipefail
cd "$(dirname "$0")/../.."
target=()
options=(-DNAOWALK_BUILD_TESTS=ON -DNAOWALK_BUILD_BENCHMARKS=ON)
if [ "${1:-}" = "--demo" ]; then
  shift
  target=(--target naowalk)
  options=()  # a build configured for the tests keeps them; a fresh one leaves them out
  [ -f build/CMakeCache.txt ] || options=(-DNAOWALK_BUILD_TESTS=OFF -DNAOWALK_BUILD_BENCHMARKS=OFF)
fi
mkdir -p build
log=build/build.log
start=$SECONDS
if ! cmake -S . -B build -DCMAKE_BUILD_TYPE=Release "${options[@]}" "$@" >"$log" 2>&1; then
  tail -n 30 "$log" >&2
  echo "naowalk: cmake failed to configure (above; the whole output is in $log)" >&2
  exit 1
fi
# Progress: the last "[ NN%]" of the build's output.
set +e
cmake --build build -j"${NAOWALK_JOBS:-2}" "${target[@]}" 2>&1 | tee -a "$log" |
  if [ -t 2 ]; then
    while IFS= read -r line; do
      [[ $line =~ ^\[\ *([0-9]+)%\] ]] && printf '\rnaowalk: building %3s%%' "${BASH_REMATCH[1]}" >&2
    done
    printf '\r' >&2
  else
    cat >/dev/null
  fi
status=${PIPESTATUS[0]}
set -e
if [ "$status" -ne 0 ]; then
  grep -E "error|Error" "$log" | head -n 20 >&2
  echo "naowalk: the build failed (above; the whole output is in $log)" >&2
  exit 1
fi
echo "naowalk: built ${target[1]:-everything} in $((SECONDS - start)) s (log: $log)" >&2
