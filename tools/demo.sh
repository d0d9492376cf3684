#!/usr/bin/env bash
# The main job: install what is missing, build, and walk the Nao forward for 10 s (the paper's
# maximum-speed scenario) with the GA-tuned parameters, printing the summary and rendering
# out/forward.mp4 off-screen; then installs naowalk to /usr/local, where /usr/bin/python3 finds
# the Python module (import naowalk).
set -euo pipefail
cd "$(dirname "$0")/.."
tools/install_deps.sh
tools/build.sh
mkdir -p out
./build/tools/naowalk walk --scenario forward --params configs/walk_forward_ga.yaml \
  --json out/forward.json --log out/forward.csv --video out/forward.mp4 --camera follow --frame 5.0 out/forward_5s.png
# The CLI, the C++ package and the Python module to /usr/local (in Debian python3's sys.path).
SUDO=""; [ "$(id -u)" -ne 0 ] && SUDO="sudo"
$SUDO cmake --install build >/dev/null
(cd / && /usr/bin/python3 -c "import naowalk; print('naowalk Python module:', naowalk.__file__)")
