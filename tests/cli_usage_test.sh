#!/usr/bin/env bash
# naowalk used as a new user would: a scenario file outside configs/ with its params: beside
# it or absolute.
# Usage: cli_usage_test.sh NAOWALK
set -u
naowalk=$(cd "$(dirname "$1")" && pwd)/$(basename "$1")
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
failures=0
pass() { echo "ok: $*"; }
fail() { echo "FAIL: $*"; failures=$((failures + 1)); }

# ---- A scenario's params: path ----
# Beside the scenario file (t_ss_s 0.2 tells it from configs/walk_default.yaml), and absolute.
mkdir "$tmp/mine"
sed 's/^t_ss_s: .*/t_ss_s: 0.2/' "$(dirname "$0")/../configs/walk_forward.yaml" >"$tmp/mine/my_walk.yaml"
printf 'params: my_walk.yaml\ncommands:\n  - {at_s: 0, walk: true}\n' >"$tmp/mine/beside.yaml"
printf 'params: %s\ncommands:\n  - {at_s: 0, walk: true}\n' "$tmp/mine/my_walk.yaml" >"$tmp/absolute.yaml"
for scenario in "$tmp/mine/beside.yaml" "$tmp/absolute.yaml"; do
  if ! (cd / && "$naowalk" walk --scenario "$scenario" --seconds 0.1 --quiet --log "$tmp/l.csv" >/dev/null 2>"$tmp/err"); then
    fail "walk --scenario $scenario: $(cat "$tmp/err")"
  elif ! grep -qx "  t_ss_s: 0.2" "$tmp/l.csv.config.yaml"; then
    fail "walk --scenario $scenario did not use $tmp/mine/my_walk.yaml: $(grep t_ss_s "$tmp/l.csv.config.yaml")"
  else
    pass "walk --scenario $scenario reads $tmp/mine/my_walk.yaml"
  fi
done

exit $failures
