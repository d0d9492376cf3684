#!/usr/bin/env bash
# The main job: install what is missing, build, and run the demo with its summary.
set -euo pipefail
cd "$(dirname "$0")/.."
tools/install_deps.sh
tools/build.sh
mkdir -p out
./build/tools/naowalk stand --seconds 10 --json out/stand.json
