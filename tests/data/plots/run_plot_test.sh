#!/bin/sh
# Runs every tools/scripts/plot.py subcommand on the sample CSVs beside this script (and ga on the
# committed docs/ga_forward_history.csv) and checks that each PNG exists, is non-empty and
# starts with the PNG signature; plot_ga_test.py and plot_walk_test.py check what the ga figures
# and the walk top view plot; then checks that a missing file, a missing column, a bad value
# and a walk log from before the world-frame columns exit with status 2 and name the file and
# the column.
# Usage: sh tests/data/plots/run_plot_test.sh   (from anywhere; PYTHON overrides the
# interpreter, default /usr/bin/python3)
set -u
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../../.." && pwd)
python=${PYTHON:-/usr/bin/python3}
plot="$root/tools/scripts/plot.py"
out=$(mktemp -d "${TMPDIR:-/tmp}/naowalk_plot_test.XXXXXX")
trap 'rm -rf "$out"' EXIT INT TERM
failures=0

fail() {
  echo "FAIL: $*" >&2
  failures=$((failures + 1))
}

run() {
  if ! "$python" "$plot" "$@" >"$out/stdout" 2>"$out/stderr"; then
    fail "plot.py $* exited $?: $(cat "$out/stderr")"
  fi
}

check_png() {
  if [ ! -s "$1" ]; then
    fail "$1 missing or empty"
  elif [ "$(head -c 8 "$1" | od -An -tx1 | tr -d ' \n')" != "89504e470d0a1a0a" ]; then
    fail "$1 is not a PNG"
  fi
}

# expect_error STATUS TEXT... -- ARGS: plot.py ARGS must exit STATUS and stderr must hold
# each TEXT.
expect_error() {
  status=$1
  shift
  texts=""
  while [ "$1" != "--" ]; do
    texts="$texts
$1"
    shift
  done
  shift
  "$python" "$plot" "$@" >"$out/stdout" 2>"$out/stderr"
  got=$?
  [ "$got" -eq "$status" ] || fail "plot.py $*: expected exit $status, got $got"
  echo "$texts" | while IFS= read -r text; do
    [ -z "$text" ] && continue
    grep -qF -- "$text" "$out/stderr" || echo "missing: $text"
  done >"$out/missing"
  [ -s "$out/missing" ] && fail "plot.py $*: stderr lacks $(cat "$out/missing"): $(cat "$out/stderr")"
}

run lqg --csv "$here/lqg_estimator.csv" --out "$out/estimator.png"
check_png "$out/estimator.png"
run lqg --csv "$here/lqg_controller.csv" --out "$out/controller.png"
check_png "$out/controller.png"
run walk --csv "$here/walk.csv" --out-prefix "$out/walk" --joint LKneePitch
for suffix in topview timeseries joint; do check_png "$out/walk_$suffix.png"; done
run walk --csv "$here/walk.csv" --out-prefix "$out/nojoint"
check_png "$out/nojoint_topview.png"
[ -e "$out/nojoint_joint.png" ] && fail "walk without --joint wrote a joint figure"
run ga --csv "$here/ga_history.csv" --out "$out/ga.png"
check_png "$out/ga.png"
# The speed view of a history with the metric columns, its --fitness view, and the committed
# history (no speed columns: drawn as fitness, with a note).
run ga --csv "$here/ga_history_speed.csv" --out "$out/ga_speed.png"
check_png "$out/ga_speed.png"
run ga --csv "$here/ga_history_speed.csv" --out "$out/ga_speed_fitness.png" --fitness
check_png "$out/ga_speed_fitness.png"
run ga --csv "$root/docs/ga_forward_history.csv" --out "$out/ga_docs.png"
check_png "$out/ga_docs.png"
grep -qF "has no columns best.speed_x_mps" "$out/stderr" || fail "ga on an old history: no note on stderr"
# What the ga figures show, checked on the figure objects.
"$python" "$here/plot_ga_test.py" >"$out/ga_test.txt" 2>&1 || fail "plot_ga_test.py: $(cat "$out/ga_test.txt")"
"$python" "$here/plot_walk_test.py" >"$out/walk_test.txt" 2>&1 || fail "plot_walk_test.py: $(cat "$out/walk_test.txt")"

expect_error 2 "$out/nope.csv" -- ga --csv "$out/nope.csv" --out "$out/x.png"
expect_error 2 "$here/ga_history.csv" "generation" -- lqg --csv "$here/ga_history.csv" --out "$out/x.png"
expect_error 2 "$here/walk.csv" "q_target_NoSuchJoint" -- \
  walk --csv "$here/walk.csv" --out-prefix "$out/bad" --joint NoSuchJoint
cut -d, -f1,2,4 "$here/ga_history.csv" >"$out/no_mean.csv"
expect_error 2 "$out/no_mean.csv" "mean" -- ga --csv "$out/no_mean.csv" --out "$out/x.png"
expect_error 2 "--csv" -- ga --out "$out/x.png"
sed '3s/^\(\([^,]*,\)\{16\}\)[^,]*/\1fast/' "$here/ga_history_speed.csv" >"$out/bad_speed.csv"
expect_error 2 "$out/bad_speed.csv" "line 3" "best.speed_x_mps" "\"fast\"" -- ga --csv "$out/bad_speed.csv" --out "$out/x.png"
# A walk log as naowalk wrote it before the world-frame columns: the same without odom_to_world_*.
awk -F, -v OFS=, '{ NF -= 3; print }' "$here/walk.csv" >"$out/old_walk.csv"
expect_error 2 "$out/old_walk.csv" "odom_to_world_x" "older naowalk" "re-run the walk" -- \
  walk --csv "$out/old_walk.csv" --out-prefix "$out/x"
[ -e "$out/x.png" ] && fail "a failed run wrote $out/x.png"
[ -e "$out/x_topview.png" ] && fail "a failed walk run wrote $out/x_topview.png"

# Without Debian's modules (python -S leaves dist-packages out, as another python3 on PATH
# would): one line naming the module and the interpreter to use, exit 2.
"$python" -S "$plot" walk --csv "$here/walk.csv" --out-prefix "$out/nomodule" >"$out/stdout" 2>"$out/stderr"
got=$?
[ "$got" -eq 2 ] || fail "plot.py without matplotlib: expected exit 2, got $got"
[ "$(wc -l <"$out/stderr")" -eq 1 ] && grep -qF "run /usr/bin/python3" "$out/stderr" ||
  fail "plot.py without matplotlib: expected a one-line hint, got: $(cat "$out/stderr")"

if [ "$failures" -ne 0 ]; then
  echo "run_plot_test: $failures failure(s)" >&2
  exit 1
fi
echo "run_plot_test: all checks passed"
