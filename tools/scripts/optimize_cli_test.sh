#!/bin/bash
# End-to-end tests of `naowalk optimize` and `naowalk lqg` on the built binary.
# usage: optimize_cli_test.sh NAOWALK SOURCE_DIR WORK_DIR CASE
#   CASE threads  same config with 1 and 2 threads: byte-identical history.csv; best.yaml
#                 holds the reported best genome and `naowalk walk --params` accepts it
#        errors   bad input fails with the documented status and leaves results untouched
#        resume   SIGKILL mid-run, then --resume: history.csv equals an uninterrupted run
#        kill10   SIGKILL at 10 random moments (seeded delays), resuming each time: the files
#                 are whole after every kill and the final history.csv and best.yaml equal an
#                 uninterrupted run's
#        mpi      (builds with MPI) mpirun -np 2 and -np 3 give the history.csv and best.yaml
#                 of a 2-thread run byte for byte; MPIEXEC names the launcher
#        lqg      both experiments: CSV header for tools/scripts/plot.py, RMS matches the CSV, plots
set -u
NAOWALK=$1
SRC=$2
WORK=$3
CASE=$4
PY=/usr/bin/python3
SMOKE=$SRC/configs/ga_smoke.yaml
rm -rf "$WORK" && mkdir -p "$WORK" || exit 1
cd "$WORK" || exit 1

failures=0
fail() { echo "FAIL: $*"; failures=$((failures + 1)); }
pass() { echo "ok: $*"; }

# expect_status WANT NAME CMD...: runs CMD, stderr to $WORK/NAME.err, checks the exit status.
expect_status() {
  local want=$1 name=$2
  shift 2
  "$@" >"$WORK/$name.out" 2>"$WORK/$name.err"
  local got=$?
  if [ "$want" = nonzero ]; then
    [ $got -ne 0 ] && pass "$name exits $got" || fail "$name: expected a non-zero exit, got 0"
  else
    [ $got -eq "$want" ] && pass "$name exits $got" ||
      { fail "$name: expected exit $want, got $got"; cat "$WORK/$name.err"; }
  fi
}

# expect_stderr NAME TEXT: the saved stderr of NAME contains TEXT.
expect_stderr() {
  grep -qF -- "$2" "$WORK/$1.err" && pass "$1 message names \"$2\"" ||
    { fail "$1: stderr lacks \"$2\":"; cat "$WORK/$1.err"; }
}

case_threads() {
  expect_status 0 run_t1 "$NAOWALK" optimize --scenario forward --config "$SMOKE" --seconds 2 --threads 1 --out D1 --quiet
  expect_status 0 run_t2 "$NAOWALK" optimize --scenario forward --config "$SMOKE" --seconds 2 --threads 2 --out D2 --quiet
  cmp D1/history.csv D2/history.csv && pass "history.csv identical for 1 and 2 threads" ||
    fail "history.csv differs between 1 and 2 threads"
  cmp D1/best.yaml D2/best.yaml && pass "best.yaml identical" || fail "best.yaml differs"
  # 3 generations plus the header.
  [ "$(wc -l <D1/history.csv)" -eq 4 ] && pass "history.csv has 3 generations" ||
    fail "history.csv: expected 4 lines, got $(wc -l <D1/history.csv)"
  for f in summary.json best.yaml effective.yaml config.yaml checkpoint.bin; do
    [ -s D1/$f ] && pass "D1/$f written" || fail "D1/$f missing"
  done
  # best.yaml carries the best genome of summary.json and of the last history row, and
  # summary.json has the documented keys.
  $PY - D1 <<'EOF' && pass "best.yaml and summary.json agree" || fail "best.yaml / summary.json disagree"
import csv, json, sys
d = sys.argv[1]
s = json.load(open(f"{d}/summary.json"))
for key in ("best_fitness", "best_genome", "best_mean_speed_x_mps", "evaluations", "generations",
            "wall_time_s", "evaluations_per_second", "threads"):
    assert key in s, key
assert s["controller"] == "paper" and s["policy"] == "none" and "policy_digest" not in s, s  # no --policy
best = dict(l.split(":", 1) for l in open(f"{d}/best.yaml") if ":" in l)
for name, value in s["best_genome"].items():
    assert float(best[name]) == value, (name, best[name], value)
rows = list(csv.DictReader(open(f"{d}/history.csv")))
assert min(float(r["best"]) for r in rows) == s["best_fitness"], s["best_fitness"]
# Per generation the metrics of the best candidate and the median and mean over all of them
# (tools/scripts/plot.py ga draws best.speed_x_mps, median.speed_x_mps and mean.fell).
best_row = min(rows, key=lambda r: float(r["best"]))
assert float(best_row["best.speed_x_mps"]) == s["best_mean_speed_x_mps"], best_row
for r in rows:
    for metric in ("distance_x_m", "deviation_y_m", "fell", "speed_x_mps"):
        for stat in ("best", "median", "mean"):
            float(r[f"{stat}.{metric}"])
    assert 0.0 <= float(r["mean.fell"]) <= 1.0, r["mean.fell"]
assert s["generations"] == 3 and s["threads"] == 1
EOF
  expect_status 0 walk_best "$NAOWALK" walk --scenario forward --params D1/best.yaml --seconds 1 --quiet
}

case_errors() {
  expect_status 2 population_1 "$NAOWALK" optimize --scenario forward --config "$SMOKE" --population 1 --out E1
  expect_stderr population_1 "population"
  expect_status 2 threads_bad "$NAOWALK" optimize --scenario forward --config "$SMOKE" --threads -1 --out E1
  [ ! -e E1 ] && pass "no directory created on usage errors" || fail "E1 created on a usage error"

  sed 's/name: step_x_m,/name: step_x,/' "$SMOKE" >bad_name.yaml
  expect_status nonzero unknown_param "$NAOWALK" optimize --scenario forward --config bad_name.yaml --out E2
  expect_stderr unknown_param "bad_name.yaml"
  expect_stderr unknown_param "step_x"

  expect_status nonzero unwritable "$NAOWALK" optimize --scenario forward --config "$SMOKE" --seconds 0.5 --out /proc/naowalk_nope
  expect_stderr unwritable "/proc/naowalk_nope"

  mkdir -p empty
  expect_status nonzero resume_empty "$NAOWALK" optimize --scenario forward --config "$SMOKE" --seconds 0.5 --out empty --resume
  expect_stderr resume_empty "checkpoint"

  # Parameter sets that fail WalkParams::Validate() (torso too high to reach) are candidates
  # with fitness 1000, not a crash.
  printf '%s\n' "population: 4" "generations: 2" "ga: {elite_count: 1}" "evaluations_per_candidate: 2" \
    "bounds:" "  - {name: step_x_m, min: 0.0, max: 0.05}" "  - {name: z0_torso_m, min: 0.42, max: 0.42}" >invalid.yaml
  expect_status 0 invalid_params "$NAOWALK" optimize --scenario forward --config invalid.yaml --seconds 0.5 --out E4 --quiet
  [ "$(cut -d, -f2-4 E4/history.csv | tail -n +2 | sort -u)" = "1000,1000,1000" ] &&
    pass "invalid candidates score 1000" || fail "invalid candidates: $(cat E4/history.csv)"

  expect_status 0 first_run "$NAOWALK" optimize --scenario forward --config "$SMOKE" --generations 1 --seconds 0.5 --out E3 --quiet
  cp E3/history.csv history.before
  expect_status nonzero second_run "$NAOWALK" optimize --scenario forward --config "$SMOKE" --generations 1 --seconds 0.5 --out E3 --quiet
  expect_stderr second_run "already holds results"
  cmp -s E3/history.csv history.before && pass "refused run left history.csv untouched" ||
    fail "refused run changed history.csv"
}

case_resume() {
  local args=(optimize --scenario forward --config "$SMOKE" --generations 8 --seconds 1 --threads 2 --quiet)
  expect_status 0 uninterrupted "$NAOWALK" "${args[@]}" --out R_full
  "$NAOWALK" "${args[@]}" --out R_killed >killed.out 2>killed.err &
  local pid=$!
  # Kill once two generations are checkpointed (header + 2 rows).
  for _ in $(seq 1 1200); do
    [ -f R_killed/history.csv ] && [ "$(wc -l <R_killed/history.csv)" -ge 3 ] && break
    sleep 0.05
  done
  kill -KILL $pid 2>/dev/null
  wait $pid 2>/dev/null
  local rows=$(($(wc -l <R_killed/history.csv) - 1))
  [ $rows -lt 8 ] && pass "killed after $rows of 8 generations" || echo "note: run finished before the kill"
  expect_status 0 resumed "$NAOWALK" "${args[@]}" --out R_killed --resume
  cmp R_full/history.csv R_killed/history.csv && pass "resumed history.csv equals the uninterrupted one" ||
    fail "resumed history.csv differs"
  cmp R_full/best.yaml R_killed/best.yaml && pass "resumed best.yaml equals the uninterrupted one" ||
    fail "resumed best.yaml differs"
}

case_kill10() {
  local args=(optimize --scenario forward --config "$SMOKE" --generations 20 --seconds 1 --threads 2 --quiet)
  expect_status 0 uninterrupted "$NAOWALK" "${args[@]}" --out K_full
  RANDOM=20261213  # seeded delays; where each kill lands still depends on the machine's speed
  local kills=0 attempt
  for attempt in $(seq 1 40); do
    [ $kills -ge 10 ] && break
    local mode=()
    [ -f K/checkpoint.bin ] && mode=(--resume)
    "$NAOWALK" "${args[@]}" --out K "${mode[@]}" >"kill$attempt.out" 2>"kill$attempt.err" &
    local pid=$!
    # 0.05 to 0.65 s: from start-up (before any checkpoint) to several generations in.
    sleep "$(printf '0.%03d' $((50 + RANDOM % 600)))"
    kill -KILL $pid 2>/dev/null
    wait $pid 2>/dev/null
    local rc=$?
    if [ $rc -eq 137 ]; then  # 128 + SIGKILL
      kills=$((kills + 1))
    elif [ $rc -eq 0 ]; then
      # Finished before the kill: start over so that every kill lands inside a run.
      echo "note: attempt $attempt finished before its kill; starting over"
      rm -rf K
      continue
    else
      fail "attempt $attempt exited $rc before its kill"
      cat "kill$attempt.err"
      return
    fi
    # After every kill: history.csv, if any, is whole (a header and complete rows).
    if [ -f K/history.csv ]; then
      awk -F, 'NR == 1 { n = NF } NF != n { bad = 1 } END { exit bad }' K/history.csv ||
        fail "kill $kills left a torn history.csv"
    fi
    echo "kill $kills after attempt $attempt: $(($( [ -f K/history.csv ] && wc -l <K/history.csv || echo 1) - 1)) generations on disk"
  done
  [ $kills -eq 10 ] && pass "10 kills landed inside runs" || fail "only $kills kills landed in 40 attempts"
  local mode=()
  [ -f K/checkpoint.bin ] && mode=(--resume)
  expect_status 0 final "$NAOWALK" "${args[@]}" --out K "${mode[@]}"
  cmp K_full/history.csv K/history.csv && pass "history.csv after 10 kills equals the uninterrupted run" ||
    fail "history.csv after 10 kills differs"
  cmp K_full/best.yaml K/best.yaml && pass "best.yaml after 10 kills equals the uninterrupted run" ||
    fail "best.yaml after 10 kills differs"
  local stale
  stale=$(find K -name '*.tmp.*')
  [ -z "$stale" ] && pass "no temporary files left" || fail "temporary files left: $stale"
}

case_mpi() {
  local mpiexec=${MPIEXEC:-mpirun}
  local args=(optimize --scenario forward --config "$SMOKE" --seconds 1 --quiet)
  expect_status 0 threads2 "$NAOWALK" "${args[@]}" --threads 2 --out T2
  for np in 2 3; do
    expect_status 0 mpi_np$np "$mpiexec" --oversubscribe --allow-run-as-root -np $np \
      "$NAOWALK" "${args[@]}" --threads 1 --mpi --out M$np
    cmp T2/history.csv M$np/history.csv && pass "history.csv identical for 2 threads and $np MPI ranks" ||
      fail "history.csv differs between 2 threads and $np MPI ranks"
    cmp T2/best.yaml M$np/best.yaml && pass "best.yaml identical for $np ranks" || fail "best.yaml differs for $np ranks"
    grep -q '"mpi": true' M$np/summary.json && pass "summary.json records mpi" || fail "summary.json lacks \"mpi\": true"
  done
}

case_lqg() {
  for exp in kalman tracking; do
    expect_status 0 lqg_$exp "$NAOWALK" lqg --experiment $exp --seed 3 --seconds 5 --csv $exp.csv --json $exp.json
    local want=t,truth,measured,estimate
    [ $exp = tracking ] && want=t,reference,output,control
    case "$(head -1 $exp.csv)" in
      "$want" | "$want",*) pass "$exp.csv header starts with $want" ;;
      *) fail "$exp.csv header: expected $want first, got $(head -1 $exp.csv)" ;;
    esac
    # The summary's RMS values are those of the CSV's columns (5 s of 0.02 s ticks).
    $PY - $exp <<'EOF' && pass "$exp RMS matches the CSV" || fail "$exp RMS does not match the CSV"
import csv, json, math, sys
exp = sys.argv[1]
s = json.load(open(f"{exp}.json"))
rows = list(csv.DictReader(open(f"{exp}.csv")))
assert len(rows) == s["ticks"] and abs(len(rows) - 250) <= 1, len(rows)
rms = lambda a, b: math.sqrt(sum((float(r[a]) - float(r[b])) ** 2 for r in rows) / len(rows))
kTol = 1e-9  # relative: the CSV holds 17 significant digits, sums differ in the last bits
def close(x, y): return abs(x - y) <= kTol * max(1.0, abs(y)) or abs(x - y) < 1e-12
if exp == "kalman":
    assert close(rms("estimate", "truth"), s["rms_estimate_error_x_m"])
    assert close(rms("measured", "truth"), s["rms_measurement_error_x_m"])
    assert s["estimate_to_measurement_ratio_x"] < 1.0  # the filter beats the raw measurement
else:
    assert close(rms("output", "reference"), s["rms_tracking_error_x_m"])
EOF
    expect_status 0 plot_$exp $PY "$SRC/tools/scripts/plot.py" lqg --csv $exp.csv --out $exp.png
    [ -s $exp.png ] && pass "$exp.png written" || fail "$exp.png missing"
  done
  expect_status 2 lqg_unknown "$NAOWALK" lqg --experiment nope
  expect_stderr lqg_unknown "kalman, tracking"
}

case "$CASE" in
  threads | errors | resume | kill10 | mpi | lqg) "case_$CASE" ;;
  *) echo "unknown case $CASE"; exit 2 ;;
esac
echo "$failures failure(s)"
[ $failures -eq 0 ]
