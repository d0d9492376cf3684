#!/bin/bash
# End-to-end test of `naowalk tune` on the built binary, with a tiny run: population 4, 6 walks
# a candidate, 1 s walks, 2 selection and 2 validation seeds, 2 pick candidates, 60 walks in all
# (2 search generations of 24, 6 pick walks: 2 candidates and the start, 2 or 4 validation walks).
#   usage: tune_cli_test.sh NAOWALK SOURCE_DIR WORK_DIR
# Checks: walk.yaml and report.json are written with the required keys and the figures agree
# (walks = search + pick + validation <= budget; report's validation = walk.yaml's header);
# walk.yaml (bar its command line), curve.csv (bar wall_s) and report.json (bar wall times,
# throughput and threads) are byte-identical for --threads 1 and 2; --resume of the finished
# run gives the same files again; a second run into the directory without --resume, an unknown
# scenario, no budget, both budgets, a budget below one generation and a scenario without a
# default config each fail with one line on stderr; SIGKILL during the search and --resume
# give an uninterrupted run's files; map-right searches map/ga_left.yaml's bounds mirrored;
# --budget-s runs; `naowalk walk --params walk.yaml` accepts the result; with MPIEXEC set, mpirun
# with 2 and 3 ranks (--mpi) gives the threaded run's files; with REPLAY_SERVER set, --server walks
# the tuned set through the agent on the loopback replay server.
set -u
NAOWALK=$1
SRC=$2
WORK=$3
PY=/usr/bin/python3
rm -rf "$WORK" && mkdir -p "$WORK" || exit 1
cd "$WORK" || exit 1

failures=0
fail() { echo "FAIL: $*"; failures=$((failures + 1)); }
pass() { echo "ok: $*"; }

SMALL=(--population 4 --walks-per-candidate 6 --seconds 1 --selection-seeds 2 --validation-seeds 2 --pick-candidates 2
       --quiet)
TINY=(--scenario forward --budget-walks 60 "${SMALL[@]}")

# expect_usage NAME WANT_STATUS PATTERN ARGS...: exit status, one stderr line matching PATTERN.
expect_error() {
  local name=$1 want=$2 pattern=$3
  shift 3
  "$NAOWALK" tune "$@" >"$name.out" 2>"$name.err"
  local got=$?
  local lines
  lines=$(wc -l <"$name.err")
  if [ "$got" -eq "$want" ] && [ "$lines" -eq 1 ] && grep -q -- "$pattern" "$name.err"; then
    pass "$name: exit $got, $(cat "$name.err")"
  else
    fail "$name: expected exit $want and one line matching '$pattern', got exit $got:"; cat "$name.err"
  fi
}

"$NAOWALK" tune "${TINY[@]}" --threads 1 --out t1 >t1.out 2>t1.err || { fail "threads 1 run"; cat t1.err; }
"$NAOWALK" tune "${TINY[@]}" --threads 2 --out t2 >t2.out 2>t2.err || { fail "threads 2 run"; cat t2.err; }

# report.json: required keys, the budget kept, its figures in walk.yaml's header.
$PY - t1 <<'EOF' && pass "report.json keys and budget" || fail "report.json keys and budget"
import json, sys
d = sys.argv[1]
r = json.load(open(f"{d}/report.json"))
for k in ["validated_mean_progress_rate", "validated_min_progress_rate", "validation_falls", "validation_seeds", "walks",
          "wall_time_s", "search_walks", "pick_walks", "validation_walks", "picked_generation", "generations"]:
    assert k in r, k
assert r["validation_seeds"] == 2 and r["selection_seeds"] == 2, r
assert r["walks"] == r["search_walks"] + r["pick_walks"] + r["validation_walks"] <= 60, r
assert r["search_walks"] == 48 and r["generations"] == 2 and r["pick_walks"] == 6, r  # 2 candidates and the start
# Never less than its start: the start walked the same validation seeds, and what tune returns
# falls no more and is no slower (issue 32).
assert r["returned"] in ("start", "search"), r
assert r["validation_walks"] in (2, 4), r  # the chosen set, and the start unless it was chosen
assert r["validation_falls"] <= r["start_validation_falls"], r
if r["validation_falls"] == r["start_validation_falls"]:
    assert r["validated_mean_progress_rate"] >= r["start_validated_mean_progress_rate"], r
if r["returned"] == "start":
    assert r["picked_generation"] == -1 and r["gain_over_start_progress_rate"] == 0, r
rows = open(f"{d}/curve.csv").read().splitlines()
assert rows[1].startswith("-1,0,"), rows  # the start is the first pick candidate
assert r["validated_min_progress_rate"] <= r["validated_mean_progress_rate"], r
# A progress rate is m/s or rad/s (the turns): no key says m/s for what may be rad/s.
assert r["progress_rate_unit"] == "m/s" and not [k for k in r if k.endswith("speed_mps")], r
# The run's controller and policy (none here: no digest).
assert r["controller"] == "paper" and r["policy"] == "none" and "policy_digest" not in r, r
assert "policy: none" in open(f"{d}/effective.yaml").read().splitlines()
header = [l for l in open(f"{d}/walk.yaml") if l.startswith("#")]
assert header[0].startswith("# naowalk tune: ") and "--budget-walks 60" in header[0], header[0]
figures = "mean %.4f m/s, min %.4f, %d falls" % (r["validated_mean_progress_rate"], r["validated_min_progress_rate"],
                                                 r["validation_falls"])
assert any(figures in l for l in header), (figures, header)
genome = r["genome"]
body = dict(l.split(": ", 1) for l in open(f"{d}/walk.yaml") if not l.startswith("#") and ": " in l)
for name, value in genome.items():
    assert float(body[name]) == value, (name, body[name], value)
rows = open(f"{d}/curve.csv").read().splitlines()
assert rows[0].startswith("generation,walks,wall_s,"), rows[0]
assert 2 <= len(rows) - 1 <= 3, rows  # up to 2 candidates and the start
EOF

# The plot of speed against walks and wall time (drawn when Debian's python3 has matplotlib).
if $PY -c "import matplotlib" 2>/dev/null; then
  if [ -s t1/curve.png ] && grep -q "^plot: t1/curve.png" t1.out; then pass "curve.png drawn"
  else fail "no t1/curve.png: $(grep '^plot:' t1.out)"; fi
fi

# The same outputs for 1 and 2 threads (wall times, throughput and thread count aside).
strip() {
  [ -f "$1/$2" ] || { echo "missing: $1/$2"; return; }
  case $2 in
    walk.yaml) grep -v '^# naowalk tune: ' "$1/$2" ;;
    curve.csv) cut -d, -f1,2,4- "$1/$2" ;;
    report.json) $PY -c 'import json,sys; r=json.load(open(sys.argv[1]))
for k in ("wall_time_s", "search_wall_time_s", "search_walks_per_second", "threads"): r.pop(k)
print(json.dumps(r, sort_keys=True))' "$1/$2" ;;
    *) cat "$1/$2" ;;
  esac
}
for f in walk.yaml report.json curve.csv search/history.csv; do
  if [ -f "t1/$f" ] && cmp -s <(strip t1 "$f") <(strip t2 "$f"); then pass "$f: threads 1 = threads 2"
  else fail "$f differs between --threads 1 and 2"; diff <(strip t1 "$f") <(strip t2 "$f") | head -5; fi
done

# MPI (when the test is given MPIEXEC): mpirun with 2 and 3 ranks gives the threads' files.
if [ -n "${MPIEXEC:-}" ]; then
  for ranks in 2 3; do
    "$MPIEXEC" --oversubscribe --allow-run-as-root -np $ranks "$NAOWALK" tune "${TINY[@]}" --threads 1 --mpi \
      --out mpi$ranks >mpi$ranks.out 2>mpi$ranks.err || { fail "mpirun -np $ranks"; cat mpi$ranks.err; }
    for f in walk.yaml report.json curve.csv search/history.csv; do
      if [ -f "mpi$ranks/$f" ] && cmp -s <(strip t1 "$f") <(strip mpi$ranks "$f"); then pass "$f: $ranks MPI ranks = threads"
      else fail "$f differs between $ranks MPI ranks and threads"; diff <(strip t1 "$f") <(strip mpi$ranks "$f") | head -5; fi
    done
  done
fi

# --server against the loopback replay server (given REPLAY_SERVER): the tuned set walked from
# 2 starts through the agent, report.json's server and server.csv; a bad or absent server fails
# before any tuning.
if [ -n "${REPLAY_SERVER:-}" ]; then
  "$REPLAY_SERVER" transcript_type0_gt.txt 0 none 0 trainer >replay.port 2>replay.err &
  replay=$!
  for _ in $(seq 100); do grep -q monitor replay.port 2>/dev/null && break; sleep 0.05; done
  port=$(awk '{print $2}' replay.port); monitor=$(awk '{print $4}' replay.port)
  "$NAOWALK" tune "${TINY[@]}" --threads 2 --out srv --server 127.0.0.1:$port --monitor-port $monitor \
    --server-starts 2 >srv.out 2>srv.err || { fail "--server run"; cat srv.err; }
  wait $replay && pass "--server: every reply and trainer command valid" || { fail "--server: replay"; cat replay.err; }
  $PY - srv <<'EOF3' && pass "--server: report.json server and server.csv" || fail "--server report"
import json, sys
d = sys.argv[1]
s = json.load(open(f"{d}/report.json"))["server"]
assert s["starts"] == 2 and len(s["walks"]) == 2 and "server_mean_progress_rate" in s and s["server_falls"] == 0, s
assert all(w["server_ground_truth"] == "server" for w in s["walks"]), s
rows = open(f"{d}/server.csv").read().splitlines()
assert len(rows) == 3 and rows[0].startswith("start,dx_m,dy_m,dyaw_rad,naowalk_progress_rate"), rows
assert "server_mean_progress_rate: " in open(f"{d}.out").read()
EOF3
  for f in walk.yaml curve.csv search/history.csv; do
    cmp -s <(strip t2 "$f") <(strip srv "$f") && pass "--server: $f as without it" || fail "--server changed $f"
  done
  # A server that fails in the second walk: both means are over the one start played on both.
  "$REPLAY_SERVER" transcript_type0_gt.txt 0 disconnect 250 trainer >replay2.port 2>replay2.err &
  replay=$!
  for _ in $(seq 100); do grep -q monitor replay2.port 2>/dev/null && break; sleep 0.05; done
  port=$(awk '{print $2}' replay2.port); monitor=$(awk '{print $4}' replay2.port)
  "$NAOWALK" tune "${TINY[@]}" --threads 2 --out srv_fault --server 127.0.0.1:$port --monitor-port $monitor \
    --server-starts 2 >srv_fault.out 2>srv_fault.err && fail "--server fault: exit status 0"
  wait $replay
  $PY - srv_fault <<'EOF4' && pass "--server fault: means over the starts played" || fail "--server fault means"
import csv, json, sys
d = sys.argv[1]
s = json.load(open(f"{d}/report.json"))["server"]
rows = list(csv.DictReader(open(f"{d}/server.csv")))
assert s["starts"] == 1 and len(rows) == 1 and len(s["walks"]) == 1 and "error" in s, s
assert s["naowalk_mean_progress_rate"] == float(rows[0]["naowalk_progress_rate"]), (s, rows)
assert s["server_mean_progress_rate"] == float(rows[0]["server_progress_rate"]), (s, rows)
EOF4
  expect_error bad_server 2 "--server: expected HOST:PORT" "${TINY[@]}" --out bad_server --server nocolon
  expect_error absent_server 1 "--server: 127.0.0.1:1: expected an rcssserver3d accepting agents" "${TINY[@]}" \
    --out absent_server --server 127.0.0.1:1
  [ ! -e absent_server/report.json ] && [ ! -e absent_server/search ] && pass "absent server: nothing tuned" ||
    fail "absent server: tuned anyway"
fi

# --resume of the finished run: no more search, the same pick and validation.
mkdir -p before && cp t1/walk.yaml t1/report.json t1/curve.csv t1/search/history.csv before/
"$NAOWALK" tune "${TINY[@]}" --threads 1 --out t1 --resume >resume.out 2>resume.err || { fail "resume"; cat resume.err; }
for f in walk.yaml report.json curve.csv history.csv; do
  src=t1/$f; [ "$f" = history.csv ] && src=t1/search/$f
  if cmp -s <(strip "$(dirname "$src")" "$f") <(strip before "$f"); then pass "$f unchanged by --resume of a finished run"
  else fail "$f changed by --resume"; diff <(strip "$(dirname "$src")" "$f") <(strip before "$f") | head -5; fi
done

# SIGKILL during the search, then --resume: the same files as an uninterrupted run.
LONGER=(--scenario forward --budget-walks 108 "${SMALL[@]}" --threads 2)
"$NAOWALK" tune "${LONGER[@]}" --out ref >ref.out 2>ref.err || { fail "reference run"; cat ref.err; }
"$NAOWALK" tune "${LONGER[@]}" --out killed >killed.out 2>killed.err &
pid=$!
for _ in $(seq 1 500); do [ -f killed/search/checkpoint.bin ] && break; sleep 0.01; done
kill -9 $pid 2>/dev/null; wait $pid 2>/dev/null
if [ -f killed/report.json ]; then echo "note: the run finished before the kill"; fi
"$NAOWALK" tune "${LONGER[@]}" --out killed --resume >killed2.out 2>killed2.err || { fail "resume after SIGKILL"; cat killed2.err; }
for f in walk.yaml report.json curve.csv search/history.csv; do
  if cmp -s <(strip ref "$f") <(strip killed "$f"); then pass "$f after SIGKILL and --resume = uninterrupted"
  else fail "$f after SIGKILL and --resume differs"; diff <(strip ref "$f") <(strip killed "$f") | head -5; fi
done

# map-right: the default search has configs/map/ga_left.yaml's bounds mirrored.
"$NAOWALK" tune --scenario map-right --budget-walks 60 "${SMALL[@]}" --out right >right.out 2>right.err || { fail "map-right"; cat right.err; }
$PY - "$SRC/configs/map/ga_left.yaml" right/search/config.yaml <<'EOF2' && pass "map-right: mirrored map/ga_left.yaml bounds" || fail "map-right bounds"
import re, sys
def bounds(path):
    return {m[0]: (float(m[1]), float(m[2])) for m in
            re.findall(r"name: (\w+),?\s+min: ([-\d.e]+),?\s+max: ([-\d.e]+)", open(path).read())}
left, right = bounds(sys.argv[1]), bounds(sys.argv[2])
assert left.keys() == right.keys() and left, (left, right)
for n, (lo, hi) in left.items():
    want = (-hi, -lo) if n in ("step_y_m", "step_theta_rad") else (lo, hi)
    assert right[n] == want, (n, right[n], want)
EOF2

# --budget-s: a run under a wall-time budget completes and says so.
# (No bound on its wall time is asserted: speed is for benchmarks; the README gives a measured run.)
"$NAOWALK" tune --scenario forward --budget-s 4 "${SMALL[@]}" --out timed >timed.out 2>timed.err || { fail "--budget-s"; cat timed.err; }
$PY -c 'import json,sys; r=json.load(open(sys.argv[1])); assert r["budget_s"] == 4 and r["generations"] >= 1 and r["walks"] == r["search_walks"] + r["pick_walks"] + r["validation_walks"] and r["validation_walks"] in (2, 4), r' timed/report.json &&
  pass "--budget-s 4: report.json" || fail "--budget-s report.json"

# The result walks.
"$NAOWALK" walk --scenario forward --params t1/walk.yaml --seconds 1 --quiet >walk.out 2>walk.err &&
  pass "naowalk walk accepts walk.yaml" || { fail "naowalk walk --params walk.yaml"; cat walk.err; }

# Bad input: one line each, nothing run.
expect_error again 1 "already holds a tune run" "${TINY[@]}" --out t1
expect_error unknown_scenario 1 "nosuch" --scenario nosuch --budget-walks 60 --out e1
expect_error no_budget 2 "budget" --scenario forward --out e2
expect_error both_budgets 2 "budget" --scenario forward --budget-walks 60 --budget-s 10 --out e3
expect_error small_budget 2 "expected at least 104 walks" --scenario forward --budget-walks 48 --selection-seeds 2 \
  --validation-seeds 2 --pick-candidates 1 --walks-per-candidate 6 --population 16 --out e4
expect_error no_default_config 2 "give --config" --scenario push --budget-walks 60 --out e5
for d in e1 e2 e3 e4 e5; do [ -e "$d" ] && fail "$d was created by a refused run"; done
[ -f t1/report.json ] || fail "the refused rerun removed t1/report.json"

echo "$failures failure(s)"
[ "$failures" -eq 0 ]
