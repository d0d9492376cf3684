#!/usr/bin/env bash
# Installs the Debian 12 packages naowalk needs, skipping those already present.
#   tools/scripts/install_deps.sh         everything: the build, the tests, benchmarks, MPI, Python, learning
#   tools/scripts/install_deps.sh demo    only what tools/demo.sh builds and runs (the CLI, its renderer, ffmpeg)
# apt's output goes to build/apt.log; one line says what is installed.
set -euo pipefail
cd "$(dirname "$0")/../.."
demo=(build-essential cmake pkg-config libode-dev libeigen3-dev liburdfdom-dev libyaml-cpp-dev libcli11-dev
      nlohmann-json3-dev libosmesa6-dev libpng-dev ffmpeg)
rest=(python3 python3-matplotlib python3-yaml liburdfdom-tools libgtest-dev libgmock-dev libbenchmark-dev
      openmpi-bin libopenmpi-dev pybind11-dev python3-numpy python3-pytest python3-torch strace clang-format)
case "${1:-all}" in
  demo) packages=("${demo[@]}") ;;
  all) packages=("${demo[@]}" "${rest[@]}") ;;
  *) echo "install_deps.sh: expected demo or nothing, got \"$1\"" >&2; exit 2 ;;
esac
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
[ ${#missing[@]} -eq 0 ] && exit 0
mkdir -p build
log=build/apt.log
echo "naowalk: installing ${#missing[@]} Debian packages (${missing[*]}; log: $log)"
SUDO=""; [ "$(id -u)" -ne 0 ] && SUDO="sudo"
if ! { $SUDO apt-get update -q && DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -q --no-install-recommends \
         "${missing[@]}"; } >"$log" 2>&1; then
  tail -n 20 "$log" >&2
  echo "naowalk: apt-get failed (above; the whole output is in $log)" >&2
  exit 1
fi
