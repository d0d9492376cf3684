#!/usr/bin/env bash
# Fails, listing the files, if any C++ file in the repository differs from what clang-format
# (the root .clang-format) makes of it. Fix with: git ls-files '*.cc' '*.h' | xargs clang-format -i
set -euo pipefail
cd "$(dirname "$0")/../.."
command -v clang-format >/dev/null || { echo "check_format: expected clang-format (apt-get install -y clang-format), got none" >&2; exit 2; }
# Other versions lay code out differently: exit 77, which ctest reports as skipped.
version=$(clang-format --version | grep -o 'version [0-9]*' | grep -o '[0-9]*$')
if [ "$version" != 14 ]; then
  echo "check_format: skipped: expected clang-format 14 (Debian 12), got version $version" >&2
  exit 77
fi
list_files() {
  if git rev-parse --is-inside-work-tree >/dev/null 2>&1; then git ls-files '*.cc' '*.h'
  else find models sim walk tools tests -name '*.cc' -o -name '*.h' | sort; fi
}
bad=()
count=0
while IFS= read -r file; do
  count=$((count + 1))
  clang-format --dry-run --Werror "$file" >/dev/null 2>&1 || bad+=("$file")
done < <(list_files)
if ((${#bad[@]})); then
  echo "check_format: expected clang-format's layout (.clang-format), got ${#bad[@]} file(s) that differ:" >&2
  printf '  %s\n' "${bad[@]}" >&2
  exit 1
fi
echo "check_format: $count files match .clang-format"
