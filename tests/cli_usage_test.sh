#!/usr/bin/env bash
# naowalk used as a new user would: every command's --help and -h; progress on standard error
# in a log (one line per simulated second, no carriage returns), with --quiet and on a
# terminal; a scenario file outside configs/ with its params: beside it or absolute; the
# push-recovery table's JSON.
# Usage: cli_usage_test.sh NAOWALK
set -u
naowalk=$(cd "$(dirname "$1")" && pwd)/$(basename "$1")
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
failures=0
pass() { echo "ok: $*"; }
fail() { echo "FAIL: $*"; failures=$((failures + 1)); }

# ---- Help ----
# Each command: --help and -h, alone, after other options and after an unknown option, print
# the command's usage on standard output and exit 0; the help names every option the parser
# accepts (listed by its unknown-option error).
for cmd in model stand walk push lqg optimize tune render; do
  known=$("$naowalk" "$cmd" --no-such-option 2>&1 >/dev/null |
    sed -n 's/.*expected one of the options \(.*\), got unknown option.*/\1/p')
  [ -n "$known" ] || fail "$cmd: no option list in the unknown-option error"
  reference=$("$naowalk" "$cmd" --help 2>/dev/null)
  for form in "--help" "-h" "--seed 3 --help" "--no-such-option -h"; do
    # shellcheck disable=SC2086  # $form is several words on purpose
    out=$(timeout 20 "$naowalk" "$cmd" $form 2>"$tmp/err"); status=$?
    if [ $status -ne 0 ]; then
      fail "naowalk $cmd $form: expected exit 0, got $status: $(cat "$tmp/err")"
    elif [ -s "$tmp/err" ]; then
      fail "naowalk $cmd $form: expected nothing on standard error, got: $(cat "$tmp/err")"
    elif [ "$(head -n 1 <<<"$out" | cut -d' ' -f1-3)" != "usage: naowalk $cmd" ]; then
      fail "naowalk $cmd $form: expected \"usage: naowalk $cmd ...\", got: $(head -n 1 <<<"$out")"
    elif [ "$out" != "$reference" ]; then
      fail "naowalk $cmd $form: the help differs from naowalk $cmd --help"
    else
      pass "naowalk $cmd $form"
    fi
  done
  for option in $known; do
    grep -qE -- "^  $option( |,|$)" <<<"$reference" || fail "naowalk $cmd --help does not describe $option"
  done
  [ "$("$naowalk" help "$cmd")" = "$reference" ] || fail "naowalk help $cmd differs from naowalk $cmd --help"
  grep -qE "^  $cmd " <<<"$("$naowalk" --help)" || fail "naowalk --help does not list $cmd"
done
# A value spelled -h is a value: here a log file name, so walk runs and writes it.
(cd "$tmp" && "$naowalk" walk --scenario stand --seconds 0.1 --log -h --quiet >/dev/null 2>&1) &&
  [ -s "$tmp/-h" ] && pass "walk --log -h writes the file -h" || fail "walk --log -h did not write the file -h"
"$naowalk" -h >/dev/null 2>&1 && pass "naowalk -h exits 0" || fail "naowalk -h: expected exit 0"
"$naowalk" >/dev/null 2>"$tmp/err"; status=$?
[ $status -eq 2 ] && grep -q "^usage: naowalk <command>" "$tmp/err" && pass "naowalk alone: usage, exit 2" ||
  fail "naowalk alone: expected the usage on standard error and exit 2, got $status"

# ---- Progress ----
# Standard error is a file here: one line per simulated second, no carriage return.
"$naowalk" walk --scenario forward --seconds 3 >/dev/null 2>"$tmp/progress"
lines=$(grep -c '^\[walk forward\] t= [123]\.00 s  x=' "$tmp/progress")
if grep -q $'\r' "$tmp/progress"; then
  fail "walk progress in a file holds carriage returns"
elif [ "$lines" -ne 3 ] || [ "$(wc -l <"$tmp/progress")" -ne 3 ]; then
  fail "walk progress in a file: expected 3 lines at t = 1, 2, 3 s, got: $(cat "$tmp/progress")"
else
  pass "walk progress in a file: 3 lines"
fi
"$naowalk" walk --scenario forward --seconds 3 --quiet >/dev/null 2>"$tmp/progress"
[ -s "$tmp/progress" ] && fail "walk --quiet printed: $(cat "$tmp/progress")" || pass "walk --quiet prints nothing"
# On a terminal (script(1) gives one): ten updates rewriting one line, then one newline.
if command -v script >/dev/null; then
  script -qec "$naowalk walk --scenario forward --seconds 2 >/dev/null" /dev/null >"$tmp/tty" </dev/null
  updates=$(grep -o $'\r\[walk forward\]' "$tmp/tty" | wc -l)
  [ "$updates" -eq 10 ] && [ "$(wc -l <"$tmp/tty")" -eq 1 ] && pass "walk progress on a terminal: 10 updates, 1 line" ||
    fail "walk progress on a terminal: expected 10 rewrites of one line, got $updates in: $(od -c "$tmp/tty" | head)"
else
  echo "note: script(1) not found, the terminal case is not checked"
fi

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

# ---- Configuration names, as a scenario's params: resolves them ----
# A bare name is the file as given, else in configs/ (from any directory).
mkdir "$tmp/elsewhere"
if (cd "$tmp/elsewhere" && "$naowalk" walk --scenario forward --params walk_forward_ga.yaml --noise noise_ga \
      --config world.yaml --seconds 0.1 --quiet --log l.csv >/dev/null 2>"$tmp/err"); then
  grep -q "noise_ga" "$tmp/err" && fail "bare names: $(cat "$tmp/err")"
  pass "walk --params walk_forward_ga.yaml --noise noise_ga --config world.yaml from another directory"
  # The effective configuration records the run as it ran: --seconds, not the scenario's 10 s.
  grep -qx "seconds: 0.1" "$tmp/elsewhere/l.csv.config.yaml" && grep -qx "controller: paper" "$tmp/elsewhere/l.csv.config.yaml" ||
    fail "the effective configuration does not record seconds: 0.1 and the controller"
else
  fail "bare config names from another directory: $(cat "$tmp/err")"
fi
# A file of that name in the working directory wins over configs/.
sed 's/^t_ss_s: .*/t_ss_s: 0.2/' "$(dirname "$0")/../configs/walk_forward.yaml" >"$tmp/elsewhere/walk_forward.yaml"
(cd "$tmp/elsewhere" && "$naowalk" walk --scenario forward --params walk_forward.yaml --seconds 0.1 --quiet \
  --log l.csv >/dev/null 2>&1) && grep -qx "  t_ss_s: 0.2" "$tmp/elsewhere/l.csv.config.yaml" &&
  pass "a config in the working directory wins" || fail "walk --params walk_forward.yaml did not read ./walk_forward.yaml"

# ---- The policy in every record of a run: its path and the FNV-1a digest of its bytes ----
# (issue 33, item 4). Without --policy: policy: none and no digest.
policy_file="$(cd "$(dirname "$0")/.." && pwd)/configs/policies/push_residual.yaml"
if "$naowalk" walk --scenario forward --seconds 0.1 --quiet --policy "$policy_file" --log "$tmp/p.csv" \
     --json "$tmp/p.json" >/dev/null 2>"$tmp/err" &&
   "$naowalk" walk --scenario forward --seconds 0.1 --quiet --log "$tmp/n.csv" --json "$tmp/n.json" >/dev/null 2>&1; then
  if /usr/bin/python3 - "$tmp" "$policy_file" <<'PY'; then
import json, sys
d, path = sys.argv[1], sys.argv[2]
h = 0xcbf29ce484222325
for b in open(path, "rb").read():
    h = ((h ^ b) * 0x100000001b3) & 0xFFFFFFFFFFFFFFFF
digest = "%016x" % h
p, n = json.load(open(f"{d}/p.json")), json.load(open(f"{d}/n.json"))
assert p["policy"] == path and p["policy_digest"] == digest, p
assert n["policy"] == "none" and "policy_digest" not in n, n
config = open(f"{d}/p.csv.config.yaml").read().splitlines()
assert f"policy: {path}" in config and f"policy_digest: {digest}" in config, config
none = open(f"{d}/n.csv.config.yaml").read().splitlines()
assert "policy: none" in none and not [l for l in none if l.startswith("policy_digest")], none
PY
    pass "walk --policy: the policy's path and digest in the summary and the effective configuration"
  else
    fail "walk --policy: the policy is not recorded"
  fi
else
  fail "walk --policy: $(cat "$tmp/err")"
fi

# ---- naowalk push: the table as JSON, progress one line per impulse ----
# The stand controller on one seed (a few seconds): a bare --params name from another directory,
# --robot-type over the parameters' robot_type, and every side with both ends of its bracket.
if (cd "$tmp/elsewhere" && "$naowalk" push --params walk_forward --controller stand --robot-type 1 --seeds 1 \
      --first-seed 3001 --json - >"$tmp/push.json" 2>"$tmp/push.err"); then
  if /usr/bin/python3 - "$tmp/push.json" <<'PY'; then
import json, sys
t = json.load(open(sys.argv[1]))
sides = ["front", "back", "left", "right"]
settings = {"params": None, "controller": "stand", "policy": "none", "robot_type": 1, "seeds": 1, "first_seed": 3001}
assert list(t)[:10] == sides + list(settings), list(t)
assert t["params"].endswith("/configs/walk_forward.yaml"), t["params"]
for key, value in settings.items():
    assert value is None or t[key] == value, (key, t[key])
for side in sides:
    assert sorted(t[side]) == ["fell_ns", "survived_ns"], t[side]
    fell = t[side]["fell_ns"]
    assert fell is None or 0 <= fell - t[side]["survived_ns"] <= t["resolution_ns"], (side, t[side])
assert t["trials"] == 1 + sum(1 if t[s]["fell_ns"] is None else 11 for s in sides), t["trials"]
PY
    pass "push --json -: the four sides and the run's settings"
  else
    fail "push --json -: unexpected JSON: $(cat "$tmp/push.json")"
  fi
  trials=$(/usr/bin/python3 -c "import json, sys; print(json.load(open(sys.argv[1]))['trials'])" "$tmp/push.json")
  if grep -q $'\r' "$tmp/push.err" || [ "$(grep -c '^\[push ' "$tmp/push.err")" -ne "$trials" ] ||
     [ "$(wc -l <"$tmp/push.err")" -ne "$trials" ]; then
    fail "push progress in a file: expected $trials lines, one per impulse, got: $(head -n 3 "$tmp/push.err")"
  else
    pass "push progress in a file: one line per impulse"
  fi
else
  fail "push --controller stand --seeds 1: $(cat "$tmp/push.err")"
fi

# ---- --json - : standard output is the JSON alone ----
for cmd in "walk --scenario forward --seconds 0.2 --quiet" "stand --seconds 0.2" "model" \
           "lqg --experiment kalman --seconds 0.2" "walk --scenario forward --seconds 0.2 --quiet --golden $tmp/g.csv"; do
  # shellcheck disable=SC2086  # $cmd is several words on purpose
  if "$naowalk" $cmd --json - 2>/dev/null | /usr/bin/python3 -c "import json, sys; json.load(sys.stdin)"; then
    pass "naowalk $cmd --json - is JSON"
  else
    fail "naowalk $cmd --json -: standard output is not JSON alone"
  fi
done
# Without --json -, the summary is the last thing on standard output.
last=$("$naowalk" walk --scenario forward --seconds 0.2 --quiet --golden "$tmp/g2.csv" | tail -n 1)
[[ "$last" == trajectory_hash:* ]] && pass "the summary comes last" || fail "the last line is not the summary's: $last"

# ---- Version and help ----
version=$("$naowalk" --version)
[[ "$version" =~ ^naowalk\ [0-9]+\.[0-9]+\.[0-9]+$ ]] && pass "naowalk --version: $version" ||
  fail "naowalk --version: expected \"naowalk X.Y.Z\", got \"$version\""
help=$("$naowalk" walk --help)
for scenario in $(ls "$(dirname "$0")/../configs/scenarios" | sed 's/\.yaml$//'); do
  grep -qE "(^| )$scenario(,|$)" <<<"$help" || fail "walk --help does not list the scenario $scenario"
done
for cmd in model stand walk push lqg optimize tune render agent; do
  long=$("$naowalk" "$cmd" --help | awk 'length($0) > 80')
  [ -z "$long" ] || fail "naowalk $cmd --help has lines over 80 characters: $long"
done
grep -q "share/naowalk" <<<"$("$naowalk" --help)" && pass "naowalk --help names the data directory" ||
  fail "naowalk --help does not say where configs and docs are"

exit $failures
