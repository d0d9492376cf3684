#!/usr/bin/env bash
# The main job: install what is missing, build, and walk the Nao forward for 10 s (the paper's
# maximum-speed scenario) with the GA-tuned parameters, printing the summary and rendering
# out/forward.mp4 off-screen.
set -euo pipefail
cd "$(dirname "$0")/.."
tools/install_deps.sh
tools/build.sh
mkdir -p out
./build/tools/naowalk walk --scenario forward --params configs/walk_forward_ga.yaml \
  --json out/forward.json --log out/forward.csv --video out/forward.mp4 --camera follow --frame 5.0 out/forward_5s.png
