#!/usr/bin/env bash
# A full disk, for real: small tmpfs mounts in a private mount namespace (unshare; no effect
# outside this script). Each output gets a clear error naming its path and a non-zero exit,
# no half-written or temporary file is left, and an interrupted GA run loses at most the
# generation in progress: once space is freed, --resume ends exactly where an uninterrupted
# run ends. Read-only directories are refused before any run.
#   disk_full_test.sh NAOWALK SOURCE_DIR WORK_DIR
# Exits 77 (CTest: skipped) if this machine allows no private mount namespace.
set -u
NAOWALK=$1
SRC=$2
WORK=$3
if [ -z "${NAOWALK_DISK_FULL_NS:-}" ]; then
  for how in "-r -m" "-m"; do  # as an unprivileged user (user namespace), or as root
    # shellcheck disable=SC2086
    if unshare $how true 2>/dev/null; then
      # shellcheck disable=SC2086
      exec unshare $how env NAOWALK_DISK_FULL_NS=1 bash "$0" "$@"
    fi
  done
  echo "SKIP: no private mount namespace (unshare -r -m and unshare -m both fail)"
  exit 77
fi

SMOKE=$SRC/configs/ga_smoke.yaml
rm -rf "$WORK" && mkdir -p "$WORK" || exit 1
cd "$WORK" || exit 1
failures=0
fail() { echo "FAIL: $*"; failures=$((failures + 1)); }
pass() { echo "ok: $*"; }
# mount_tmpfs DIR SIZE
mount_tmpfs() { mkdir -p "$1" && mount -t tmpfs -o "size=$2" tmpfs "$1" || { echo "cannot mount tmpfs on $1"; exit 1; }; }
# fill DIR: write zeros until the filesystem is full.
fill() { dd if=/dev/zero of="$1/filler" bs=4k 2>/dev/null; true; }
no_temporaries() {
  local left
  left=$(find "$1" -name '*.tmp.*')
  [ -z "$left" ] && pass "$2: no temporary file left" || fail "$2: temporary files left: $left"
}

# 1. walk --log: a 10 s log (~0.5 MB) on a 128 kB filesystem.
mount_tmpfs small 128k
"$NAOWALK" walk --scenario forward --quiet --log small/forward.csv >walk.out 2>walk.err
rc=$?
[ $rc -ne 0 ] && pass "walk --log on a full disk exits $rc" || fail "walk --log on a full disk exits 0"
[ "$(wc -l <walk.err)" -eq 1 ] && grep -q "small/forward.csv: .*No space left on device" walk.err &&
  pass "walk error is one line naming the path: $(cat walk.err)" || { fail "walk error:"; cat walk.err; }
[ ! -e small/forward.csv ] && pass "no half-written log" || fail "small/forward.csv exists ($(wc -c <small/forward.csv) bytes)"
no_temporaries small "walk --log"

# Video and still frame (builds with the renderer and ffmpeg only): the same rules.
if command -v ffmpeg >/dev/null && "$NAOWALK" walk --scenario forward --seconds 0.1 --quiet --frame 0.04 probe.png >/dev/null 2>&1; then
  "$NAOWALK" walk --scenario forward --seconds 4 --quiet --video small/forward.mp4 >video.out 2>video.err
  rc=$?
  [ $rc -ne 0 ] && pass "walk --video on a full disk exits $rc" || fail "walk --video on a full disk exits 0"
  [ "$(wc -l <video.err)" -eq 1 ] && grep -q "small/forward.mp4" video.err &&
    grep -q "No space left on device" video.err && pass "video error is one line naming the path and the cause: $(cat video.err)" || { fail "video error:"; cat video.err; }
  fill small
  "$NAOWALK" walk --scenario forward --seconds 1 --quiet --frame 0.5 small/still.png >frame.out 2>frame.err
  rc=$?
  [ $rc -ne 0 ] && grep -q "small/still.png" frame.err && pass "--frame on a full disk: exit $rc, $(cat frame.err)" ||
    { fail "--frame on a full disk: exit $rc"; cat frame.err; }
  rm -f small/filler
  left=$(find small -name '*.part*' -o -name '*.tmp*' -o -name forward.mp4 -o -name still.png)
  [ -z "$left" ] && pass "video and frame: no partial output left" || fail "left on the full disk: $left"
else
  echo "note: no renderer or no ffmpeg in this build; video and frame cases not run"
fi

# 2. optimize into a full directory: refused before the first evaluation.
mkdir -p full && mount_tmpfs full 64k && fill full
start=$SECONDS
"$NAOWALK" optimize --scenario forward --config "$SMOKE" --out full/run --quiet >opt_full.out 2>opt_full.err
rc=$?
[ $rc -ne 0 ] && pass "optimize into a full disk exits $rc" || fail "optimize into a full disk exits 0"
grep -q "full/run/config.yaml: .*No space left on device" opt_full.err &&
  pass "optimize error names the path: $(cat opt_full.err)" || { fail "optimize error:"; cat opt_full.err; }
[ $((SECONDS - start)) -lt 5 ] && pass "refused before evaluating" || fail "took $((SECONDS - start)) s to fail"
no_temporaries full "optimize into a full disk"

# Unwritable directories (a read-only mount: root's permission override does not apply) are
# refused before the run, naming the path.
mkdir -p readonly && mount -t tmpfs -o size=64k,ro tmpfs readonly || { echo "cannot mount read-only tmpfs"; exit 1; }
start=$SECONDS
"$NAOWALK" walk --scenario forward --quiet --log readonly/forward.csv >ro_walk.out 2>ro_walk.err
rc=$?
[ $rc -ne 0 ] && grep -q "readonly: expected a writable directory" ro_walk.err && [ $((SECONDS - start)) -lt 5 ] &&
  pass "walk --log into a read-only directory: exit $rc before the run: $(cat ro_walk.err)" ||
  { fail "walk --log into a read-only directory: exit $rc"; cat ro_walk.err; }
"$NAOWALK" optimize --scenario forward --config "$SMOKE" --out readonly/run --quiet >ro_opt.out 2>ro_opt.err
rc=$?
[ $rc -ne 0 ] && grep -q "readonly/run" ro_opt.err && pass "optimize into a read-only directory: exit $rc: $(cat ro_opt.err)" ||
  { fail "optimize into a read-only directory: exit $rc"; cat ro_opt.err; }

# 3. The disk fills during a GA run: the run stops at the next checkpoint with an error, the
# previous checkpoint stays whole, and after freeing space --resume completes the run.
args=(optimize --scenario forward --config "$SMOKE" --generations 8 --seconds 1 --threads 2 --quiet)
"$NAOWALK" "${args[@]}" --out reference >ref.out 2>ref.err || { fail "reference run failed"; cat ref.err; }
mount_tmpfs midrun 4m
"$NAOWALK" "${args[@]}" --out midrun/run >mid.out 2>mid.err &
pid=$!
for _ in $(seq 1 1200); do
  [ -f midrun/run/history.csv ] && [ "$(wc -l <midrun/run/history.csv)" -ge 3 ] && break
  sleep 0.05
done
fill midrun
wait $pid
rc=$?
saved=$(($(wc -l <midrun/run/history.csv) - 1))
if [ "$saved" -ge 8 ]; then
  # The disk is filled after generation 2 of 8; finishing anyway means the fill did not work.
  fail "the GA run finished all 8 generations although the disk filled after generation 2"
else
  [ $rc -ne 0 ] && pass "disk full mid-run: exit $rc after $saved of 8 generations" || fail "disk full mid-run exits 0"
  grep -q "midrun/run/.*No space left on device" mid.err && grep -q "rerun with --resume" mid.err &&
    pass "mid-run error names the path and the way on: $(cat mid.err)" || { fail "mid-run error:"; cat mid.err; }
  awk -F, 'NR == 1 { n = NF } NF != n { bad = 1 } END { exit bad }' midrun/run/history.csv &&
    pass "history.csv whole" || fail "history.csv torn"
  no_temporaries midrun "disk full mid-run"
  rm -f midrun/filler
  "$NAOWALK" "${args[@]}" --out midrun/run --resume >res.out 2>res.err || { fail "resume failed"; cat res.err; }
  cmp reference/history.csv midrun/run/history.csv && pass "resumed history.csv equals the uninterrupted run" ||
    fail "resumed history.csv differs"
  cmp reference/best.yaml midrun/run/best.yaml && pass "resumed best.yaml equals the uninterrupted run" ||
    fail "resumed best.yaml differs"
fi
umount small full midrun readonly
echo "$failures failure(s)"
[ $failures -eq 0 ]
