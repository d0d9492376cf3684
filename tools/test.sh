#!/usr/bin/env bash
# Install what is missing, build, and run every test.
set -euo pipefail
cd "$(dirname "$0")/.."
tools/scripts/install_deps.sh
tools/scripts/build.sh
ctest --test-dir build --output-on-failure -j"${NAOWALK_JOBS:-2}"
