#!/bin/bash
# naowalk render end to end: a 2 s forward walk log becomes a 640x480 video of 50 frames (with
# progress lines in a log) and a PNG still; a missing log and a bad size fail; and rendering
# never changes the simulation.
# Usage: render_cli_test.sh NAOWALK FFPROBE
set -euo pipefail
naowalk=$1
ffprobe=$2
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT

fail() {
  echo "render_cli_test: FAIL: $*" >&2
  exit 1
}

"$naowalk" walk --scenario forward --seconds 2 --log "$dir/L.csv" --quiet >/dev/null
# Header plus one row per 0.02 s tick.
rows=$(($(wc -l <"$dir/L.csv") - 1))
[ "$rows" -eq 100 ] || fail "expected a log of 100 ticks, got $rows"

# Video: the log's 2 s at 25 fps is 50 frames (t = 0.02, 0.06, ..., 1.98 s); ffmpeg may add or
# drop one at the end, hence +-1.
"$naowalk" render --log "$dir/L.csv" --video "$dir/V.mp4" --fps 25 >"$dir/render.txt" 2>"$dir/progress.txt"
# Progress with standard error in a file: one line per second of video, no carriage return.
if grep -q $'\r' "$dir/progress.txt" || [ "$(wc -l <"$dir/progress.txt")" -ne 2 ] ||
  ! grep -q '^\[render\] frame 25/50  t=' "$dir/progress.txt" || ! grep -q '^\[render\] frame 50/50  t=' "$dir/progress.txt"; then
  fail "expected two progress lines (frames 25 and 50) without carriage returns, got: $(od -c "$dir/progress.txt" | head)"
fi
probe=$("$ffprobe" -v error -count_frames -select_streams v:0 \
  -show_entries stream=nb_read_frames,width,height -of csv=p=0 "$dir/V.mp4")
echo "ffprobe width,height,frames: $probe"
IFS=, read -r width height frames <<<"$probe"
[ "$width" = 640 ] && [ "$height" = 480 ] || fail "expected a 640x480 video, got ${width}x${height}"
[ "$frames" -ge 49 ] && [ "$frames" -le 51 ] || fail "expected 50 +- 1 frames, got $frames"
grep -qx "frames: 50" "$dir/render.txt" || fail "expected render to report 50 frames: $(cat "$dir/render.txt")"

# Still frame: a real PNG of the requested size.
"$naowalk" render --log "$dir/L.csv" --frame 1.0 "$dir/F.png" --size 320x240 --camera side --quiet >/dev/null
[ "$(head -c 8 "$dir/F.png" | od -An -tx1 | tr -d ' \n')" = 89504e470d0a1a0a ] || fail "F.png is not a PNG"
png_size=$(od -An -tu1 -j16 -N8 "$dir/F.png" | awk '{print $3 * 256 + $4 "x" $7 * 256 + $8}')
[ "$png_size" = 320x240 ] || fail "expected a 320x240 PNG, got $png_size"

# Bad input fails with a message naming the problem, and leaves no output behind.
expect_failure() {
  local what=$1 pattern=$2
  shift 2
  if "$@" >"$dir/out.txt" 2>"$dir/err.txt"; then fail "$what: expected a non-zero exit, got 0"; fi
  grep -q -- "$pattern" "$dir/err.txt" || fail "$what: expected \"$pattern\" in the error, got: $(cat "$dir/err.txt")"
  echo "$what: $(cat "$dir/err.txt")"
}
expect_failure "missing log" "no such file" \
  "$naowalk" render --log "$dir/missing.csv" --video "$dir/M.mp4" --quiet
expect_failure "bad size" "size" \
  "$naowalk" render --log "$dir/L.csv" --video "$dir/S.mp4" --size 10x480 --quiet
expect_failure "bad camera" "camera" \
  "$naowalk" render --log "$dir/L.csv" --video "$dir/C.mp4" --camera orbit --quiet
awk -F, -v OFS=, 'NR == 1 { for (i = 1; i <= NF; ++i) if ($i == "torso_z") c = i } NR == 30 { $c = "abc" } { print }' \
  "$dir/L.csv" >"$dir/bad.csv"
expect_failure "non-numeric value" 'bad.csv:30: column [0-9]* (torso_z): expected a finite number, got "abc"' \
  "$naowalk" render --log "$dir/bad.csv" --frame 0.1 "$dir/B.png" --quiet
head -n 1 "$dir/L.csv" >"$dir/empty.csv"
expect_failure "empty log" "empty.csv:2: expected at least one row" \
  "$naowalk" render --log "$dir/empty.csv" --frame 0.1 "$dir/E.png" --quiet
cut -d, -f1-20 "$dir/L.csv" >"$dir/narrow.csv"
expect_failure "missing column" "narrow.csv:1: expected a column" \
  "$naowalk" render --log "$dir/narrow.csv" --frame 0.1 "$dir/N.png" --quiet
for f in M.mp4 S.mp4 C.mp4 B.png E.png N.png; do [ ! -e "$dir/$f" ] || fail "$f was written by a failed run"; done

# Rendering is read-only: the same walk with and without --video has the same trajectory.
"$naowalk" walk --scenario forward --seconds 2 --json "$dir/A.json" --quiet >/dev/null
"$naowalk" walk --scenario forward --seconds 2 --json "$dir/B.json" --video "$dir/X.mp4" --quiet >/dev/null
hash_a=$(grep -o '"trajectory_hash": *"[0-9a-f]*"' "$dir/A.json")
hash_b=$(grep -o '"trajectory_hash": *"[0-9a-f]*"' "$dir/B.json")
[ -n "$hash_a" ] || fail "no trajectory_hash in A.json"
[ "$hash_a" = "$hash_b" ] || fail "expected the same trajectory with --video, got $hash_a and $hash_b"
echo "trajectory without and with --video: $hash_a"
echo "render_cli_test: OK"
