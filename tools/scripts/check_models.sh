#!/bin/bash
# Validate the committed Nao models: check_urdf on every URDF, and make sure the files in
# models/ are exactly what tools/scripts/gen_nao_urdf.py generates. Exits non-zero on any failure.
set -u
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
py=/usr/bin/python3
[ -x "$py" ] || py=python3
status=0
shopt -s nullglob
urdfs=("$root"/models/nao_type*.urdf)
if [ ${#urdfs[@]} -ne 5 ]; then
  echo "FAIL: expected 5 models/nao_type*.urdf, found ${#urdfs[@]}"
  status=1
fi
if ! command -v check_urdf >/dev/null 2>&1; then
  echo "FAIL: check_urdf not found (package liburdfdom-tools)"
  status=1
else
  for f in "${urdfs[@]}"; do
    if out="$(check_urdf "$f" 2>&1)"; then
      echo "ok: check_urdf $(basename "$f")"
    else
      echo "FAIL: check_urdf $f"
      echo "$out"
      status=1
    fi
  done
fi
if "$py" "$root/tools/scripts/gen_nao_urdf.py" --check "$root/models"; then
  echo "ok: models/ up to date with tools/scripts/gen_nao_urdf.py"
else
  echo "FAIL: models/ differ from tools/scripts/gen_nao_urdf.py output"
  status=1
fi
exit $status
