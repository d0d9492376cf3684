#!/usr/bin/env bash
# Every subcommand fed bad input: one-line error, non-zero exit, no hang.
set -u
naowalk=$1
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
failures=0
expect_error() {  # expect_error <fragment> <args...>
  local fragment=$1; shift
  local out status
  out=$(timeout 60 "$naowalk" "$@" 2>&1 >/dev/null); status=$?
  if [ $status -eq 0 ] || [ $status -eq 124 ]; then
    echo "FAIL (status $status): naowalk $*"; failures=$((failures + 1)); return
  fi
  if ! grep -qF -- "$fragment" <<<"$out"; then
    echo "FAIL (message): naowalk $*"; echo "  got: $out"; failures=$((failures + 1)); return
  fi
  if [ "$(printf '%s\n' "$out" | wc -l)" -ne 1 ]; then
    echo "FAIL (not one line): naowalk $*"; echo "$out"; failures=$((failures + 1)); return
  fi
  # Input is quoted as an excerpt (one line, 80 bytes), so no message grows with the input
  # (the longest, the nearest key and then the 43 other walk parameters, is about 810).
  if [ ${#out} -gt 900 ]; then
    echo "FAIL (${#out} characters, over 900): naowalk $*"; echo "$out"; failures=$((failures + 1)); return
  fi
  echo "ok: naowalk $* -> $out"
}
printf 'seconds: 10\ncommands:\n  - {at_s: 0, walk: tru}\n' > "$tmp/bad_scenario.yaml"
printf 't_ss_s: 5\n' > "$tmp/bad_params.yaml"
printf 'physics: {stepsize: 0.01}\n' > "$tmp/bad_world.yaml"
expect_error "expected a command" fly
expect_error "unknown option \"--speed\"" stand --speed 3
expect_error "--seconds: expected a value" stand --seconds
expect_error "--seconds: expected a number" stand --seconds abc
expect_error "--seconds: expected a number" stand --seconds -1
expect_error "--seconds: expected a number" stand --seconds 1e12
expect_error "--seed: expected an integer" stand --seed 1.5
expect_error "no such file" model --urdf "$tmp/none.urdf"
expect_error "--robot-type: expected an integer in [0, 4]" model --robot-type 7
expect_error "physics.stepsize: expected one of the keys" stand --config "$tmp/bad_world.yaml"
printf 'physics: {step_s: 0.01, substeps: 2}\n' > "$tmp/fast_world.yaml"
expect_error "fast_world.yaml: physics.step_s: expected 0.02 s, the control period (" stand --config "$tmp/fast_world.yaml"
printf 'sensors: {torso_link: chest}\n' > "$tmp/no_torso_world.yaml"
expect_error "nao_type0.urdf: expected a link \"chest\" (the world configuration's sensors.torso_link)" \
  stand --config "$tmp/no_torso_world.yaml"
expect_error "--scenario: expected a scenario name" walk
expect_error "--scenario: expected one of {" walk --scenario moonwalk
expect_error "commands[0].walk: expected true or false" walk --scenario "$tmp/bad_scenario.yaml"
expect_error "t_ss_s: expected a number in" walk --scenario forward --params "$tmp/bad_params.yaml"
expect_error "no such file" walk --scenario forward --params "$tmp/none.yaml"
for i in $(seq 100); do echo "user$i:x:$i:$i:User $i:/home/user$i:/bin/sh"; done > "$tmp/passwd"
expect_error "passwd: top level: expected a mapping of keys, got \"$(tr '\n' ' ' <"$tmp/passwd" | head -c 80)...\"" \
  walk --scenario forward --params "$tmp/passwd"
expect_error "...\"" optimize --scenario forward --out "$tmp/opt" --config "$tmp/passwd"
expect_error "--seconds: expected a number in [0, 36000], got \"$(printf '9%.0s' $(seq 80))...\"" \
  stand --seconds "$(printf '9%.0s' $(seq 2000))"
expect_error "expected a command (model, stand, walk, push, lqg, optimize, tune, render, agent, serve), got \"$(printf 'x%.0s' $(seq 80))...\"" \
  "$(printf 'x%.0s' $(seq 1000))"
mkdir "$tmp/mine"
printf 'params: my_walk.yaml\ncommands:\n  - {at_s: 0, walk: true}\n' > "$tmp/mine/relative.yaml"
expect_error "relative.yaml: params: expected a readable walk parameter file, got \"my_walk.yaml\" (tried $tmp/mine/my_walk.yaml, " \
  walk --scenario "$tmp/mine/relative.yaml" --seconds 0.1
printf 'params: %s\ncommands:\n  - {at_s: 0, walk: true}\n' "$tmp/none.yaml" > "$tmp/mine/absolute.yaml"
expect_error "absolute.yaml: params: expected a readable walk parameter file, got \"$tmp/none.yaml\" (tried $tmp/none.yaml)" \
  optimize --scenario "$tmp/mine/absolute.yaml" --out "$tmp/opt"
expect_error "expected a writable directory" walk --scenario forward --seconds 0.1 --log /nonexistent/dir/log.csv
printf "t,x\n1,2\n" > "$tmp/bad_golden.csv"
expect_error "bad_golden.csv:1: expected \"# naowalk golden run\"" walk --scenario forward --seconds 0.1 --check "$tmp/bad_golden.csv"
expect_error "--seconds: expected a number" walk --scenario forward --seconds 1e12
expect_error "expected a readable golden file" walk --scenario forward --check "$tmp/none.csv"
# Every subcommand: an unknown flag, a missing value, a wrong type, absurd numbers.
o=(--scenario forward --out "$tmp/opt")
expect_error "unknown option \"--speed\"" model --speed 3
expect_error "--robot-type: expected a value" model --robot-type
expect_error "--robot-type: expected an integer" model --robot-type two
expect_error "unknown option \"--speed\"" walk --scenario forward --speed 3
expect_error "--seed: expected a value" walk --scenario forward --seed
expect_error "--seed: expected an integer" walk --scenario forward --seed -5
expect_error "--tolerance: expected a number" walk --scenario forward --seconds 0.1 --tolerance -1
expect_error "--fps: expected a number" walk --scenario forward --seconds 0.1 --video "$tmp/v.mp4" --fps 1e9
expect_error "size: expected WIDTHxHEIGHT" walk --scenario forward --seconds 0.1 --video "$tmp/v.mp4" --size 100000x100000
expect_error "camera: expected one of follow, side, fixed" walk --scenario forward --seconds 0.1 --video "$tmp/v.mp4" --camera top
expect_error "--frame: expected a number" walk --scenario forward --seconds 1 --frame 5 "$tmp/f.png"
expect_error "unknown option \"--gain\"" lqg --experiment kalman --gain 2
expect_error "--experiment: expected a value" lqg --experiment
expect_error "--seconds: expected a number" lqg --experiment kalman --seconds 1e12
expect_error "--seed: expected an integer" lqg --experiment kalman --seed x
expect_error "unknown option \"--pop\"" optimize "${o[@]}" --pop 4
expect_error "--population: expected an integer" optimize "${o[@]}" --population 0
expect_error "--population: expected an integer" optimize "${o[@]}" --population four
expect_error "--threads: expected an integer" optimize "${o[@]}" --threads 10000
expect_error "--generations: expected an integer" optimize "${o[@]}" --generations -1
expect_error "--seconds: expected a number" optimize "${o[@]}" --seconds 1e12
expect_error "--out: expected a value" optimize --scenario forward --out
expect_error "--out: expected an output directory" optimize --scenario forward
expect_error "unknown option \"--speed\"" render --log "$tmp/none.csv" --video "$tmp/v.mp4" --speed 2
expect_error "--log: expected a value" render --log
expect_error "no such file" render --log "$tmp/none.csv" --video "$tmp/v.mp4"
expect_error "unknown option \"--seed\"" push --seed 3
expect_error "--seeds: expected an integer in [1, 1000], got \"0\"" push --seeds 0
expect_error "--seeds: expected a value" push --seeds
expect_error "--first-seed: expected an integer" push --first-seed -1
expect_error "--threads: expected an integer in [0, 1024]" push --threads many
expect_error "--robot-type: expected an integer in [0, 4]" push --robot-type 5
expect_error "--controller: expected one of paper, stand, got \"moonwalk\"" push --controller moonwalk
expect_error "t_ss_s: expected a number in" push --params "$tmp/bad_params.yaml"
expect_error "no such file" push --params "$tmp/none.yaml"
[ -e "$tmp/opt" ] && { echo "FAIL: a refused optimize created its --out directory"; failures=$((failures + 1)); }
# A directory where a file is expected: every reader says so (never an empty file).
mkdir "$tmp/adir"
expect_error "adir: expected a YAML file, got a directory" walk --scenario forward --params "$tmp/adir"
expect_error "adir: expected a YAML file, got a directory" push --params "$tmp/adir"
expect_error "adir: expected a YAML file, got a directory" walk --scenario forward --noise "$tmp/adir"
expect_error "adir: expected a YAML file, got a directory" walk --scenario forward --config "$tmp/adir"
expect_error "adir: expected a YAML file, got a directory" walk --scenario "$tmp/adir"
expect_error "adir: expected a YAML file, got a directory" stand --config "$tmp/adir"
expect_error "adir: expected a YAML file, got a directory" optimize "${o[@]}" --config "$tmp/adir"
expect_error "adir: expected a readable URDF file, got a directory" model --urdf "$tmp/adir"
expect_error "adir: expected a readable CSV log from \"naowalk walk --log\", got a directory" \
  render --log "$tmp/adir" --video "$tmp/v.mp4"
expect_error "--check: expected a readable golden file, got a directory" walk --scenario forward --check "$tmp/adir"
# Output paths are checked before any work: a directory as an output file fails at once, with
# no summary on standard output and nothing written beside it.
for option in --log --json --golden --video; do
  expect_error "$option: expected a file to write, got a directory \"$tmp/adir\"" \
    walk --scenario forward --quiet "$option" "$tmp/adir"
done
expect_error "--frame: expected a file to write, got a directory" walk --scenario forward --frame 1 "$tmp/adir"
expect_error "--json: expected a file to write, got a directory" stand --json "$tmp/adir"
expect_error "--json: expected a file to write, got a directory" model --json "$tmp/adir"
expect_error "--json: expected a file to write, got a directory" push --json "$tmp/adir"
expect_error "--csv: expected a file to write, got a directory" lqg --experiment kalman --csv "$tmp/adir"
expect_error "--video: expected a file to write, got a directory" render --log "$tmp/none.csv" --video "$tmp/adir"
expect_error "--log: expected a file to write, got a directory" agent --scenario forward --log "$tmp/adir"
expect_error "--json: expected a file in a writable directory, got" walk --scenario forward --json /nonexistent/s.json
out=$("$naowalk" walk --scenario forward --quiet --log "$tmp/adir" 2>/dev/null)
[ -z "$out" ] || { echo "FAIL: a refused --log still printed a summary: $out"; failures=$((failures + 1)); }
ls "$tmp" | grep -q "adir\." && { echo "FAIL: a refused output left $(ls "$tmp" | grep "adir\.")"; failures=$((failures + 1)); }
# Messages: ranges by the one number formatter, each option named once with its dashes.
expect_error "naowalk walk: --seconds: expected a number in [0.02, 3600], got \"0\"" walk --scenario forward --seconds 0
expect_error "naowalk render: --size: expected WIDTHxHEIGHT with each in [16, 4096], got 0x0" \
  render --log "$tmp/none.csv" --video "$tmp/v.mp4" --size 0x0
expect_error "naowalk walk: --camera: expected one of follow, side, fixed" \
  walk --scenario forward --video "$tmp/v.mp4" --camera top
mkdir -p "$tmp/used" && : >"$tmp/used/history.csv"
expect_error "pass --resume to continue that run" optimize --scenario forward --out "$tmp/used" --generations 1
expect_error "--controller: expected one of paper, stand, got \"moonwalk\"" walk --scenario forward --controller moonwalk
# An unknown key names the nearest key first.
printf 'stp_x_m: 0.05\n' > "$tmp/typo.yaml"
expect_error "stp_x_m: expected a known key, got unknown key \"stp_x_m\"; did you mean step_x_m? (the other keys:" \
  walk --scenario forward --params "$tmp/typo.yaml"
exit $failures
