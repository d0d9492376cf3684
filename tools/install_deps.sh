#!/usr/bin/env bash
# Installs the Debian 12 packages naowalk needs, skipping those already present.
set -euo pipefail
packages=(build-essential cmake pkg-config python3 python3-matplotlib
          libode-dev libeigen3-dev liburdfdom-dev liburdfdom-tools libyaml-cpp-dev
          libcli11-dev libgtest-dev libgmock-dev libbenchmark-dev libosmesa6-dev libpng-dev ffmpeg
          openmpi-bin libopenmpi-dev
          pybind11-dev python3-numpy python3-pytest python3-torch strace clang-format)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "naowalk: installing ${missing[*]}"
  SUDO=""; [ "$(id -u)" -ne 0 ] && SUDO="sudo"
  $SUDO apt-get update -q
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -q --no-install-recommends "${missing[@]}"
fi
