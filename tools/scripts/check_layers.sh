#!/usr/bin/env bash
# Fails, listing the lines, if yaml-cpp leaks out of the configuration layer: naowalk_config
# (sim/strict_yaml.h/.cc) is its one user and links it PRIVATE, so no other C++ file includes or
# names it (`yaml-cpp`, `YAML::`) and no other CMake target links it. Every other reader goes
# through strict_yaml.h's YamlReader and YamlWriter (docs/architecture.md).
set -euo pipefail
cd "$(dirname "$0")/../.."
list_files() {  # list_files <pattern>...: tracked and new files, or every file outside a checkout
  if git rev-parse --is-inside-work-tree >/dev/null 2>&1; then git ls-files --cached --others --exclude-standard "$@"
  else for p in "$@"; do find models sim walk tools tests cmake -name "${p#\*\*/}"; done | sort -u; fi
}
hits=$(list_files '*.cc' '*.h' | grep -v '^sim/strict_yaml\.\(cc\|h\)$' | xargs -r grep -n 'yaml-cpp\|YAML::' || true)
links=$(list_files 'CMakeLists.txt' '**/CMakeLists.txt' '*.cmake' | grep -v '^sim/CMakeLists\.txt$' |
  xargs -r grep -n 'target_link_libraries.*yaml-cpp' || true)
if [ -n "$hits$links" ]; then
  echo "check_layers: expected yaml-cpp only in naowalk_config (sim/strict_yaml.*, sim/CMakeLists.txt), got:" >&2
  printf '%s\n' "$hits" "$links" | sed '/^$/d; s/^/  /' >&2
  exit 1
fi
echo "check_layers: yaml-cpp is used by naowalk_config alone"
