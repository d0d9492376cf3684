#!/usr/bin/env bash
# The main job: installs what the demo needs, builds the CLI alone and installs it to
# /usr/local, then walks the Nao forward for 10 s (the paper's maximum-speed scenario) with the
# GA-tuned parameters, rendering out/forward.mp4 off-screen, and prints the run's summary last.
# (tools/test.sh installs and builds the rest: tests, benchmarks, the Python module.)
set -euo pipefail
cd "$(dirname "$0")/.."
tools/scripts/install_deps.sh demo
tools/scripts/build.sh --demo
SUDO=""; [ "$(id -u)" -ne 0 ] && SUDO="sudo"
$SUDO cmake --install build >build/install.log 2>&1 || { cat build/install.log >&2; exit 1; }
echo "naowalk: installed to $(sed -n 's/^CMAKE_INSTALL_PREFIX:PATH=//p' build/CMakeCache.txt) (log: build/install.log)" >&2
mkdir -p out
./build/tools/naowalk walk --scenario forward --params configs/walk_forward_ga.yaml \
  --json out/forward.json --log out/forward.csv --video out/forward.mp4 --camera follow --frame 5.0 out/forward_5s.png
