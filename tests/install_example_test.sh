#!/usr/bin/env bash
# cmake --install the build into a temporary prefix, then move the prefix elsewhere (so nothing
# can depend on the install path), build the example controller against the moved package and
# run it, run the installed `naowalk walk` and, when built, the installed Python module. Each
# runs from an empty directory with the source and build trees out of its search paths; under
# strace (when available) no file of the source or build tree may be opened.
set -euo pipefail
build_dir=$(cd "$1" && pwd); source_dir=$(cd "$2" && pwd)
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
cmake --install "$build_dir" --prefix "$tmp/staging" >/dev/null
mv "$tmp/staging" "$tmp/prefix"
prefix=$tmp/prefix
test -f "$prefix/share/naowalk/models/nao_type0.urdf" && test -f "$prefix/share/naowalk/configs/walk_forward.yaml"
cmake -S "$source_dir/tools/example_controller" -B "$tmp/build" -DCMAKE_PREFIX_PATH="$prefix" \
      -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build "$tmp/build" -j2 >/dev/null
mkdir "$tmp/run"; cd "$tmp/run"

# Runs a command with a clean environment; with strace, fails if it opened a source or build file.
run_isolated() {
  local trace=$tmp/trace.$RANDOM
  if command -v strace >/dev/null; then
    env -i PATH=/usr/bin:/bin HOME="$tmp/run" strace -f -qq -e trace=open,openat,stat,newfstatat,access,execve \
        -o "$trace" "$@"
    if grep -E "\"($source_dir|$build_dir)[/\"]" "$trace"; then
      echo "install test: $1 opened files of the source or build tree (above)" >&2
      return 1
    fi
    rm -f "$trace"
  else
    echo "install test: strace not found, the source/build isolation is not traced" >&2
    env -i PATH=/usr/bin:/bin HOME="$tmp/run" "$@"
  fi
}

run_isolated "$tmp/build/sway_controller"
run_isolated "$tmp/build/tune_step_length"
run_isolated "$prefix/bin/naowalk" walk --scenario forward --seconds 2 --quiet --json walk.json
grep -q '"fell": false' walk.json
# The documents the help names and the scripts, installed beside the data; the scripts find the
# installed naowalk and its configs (a bare name resolves in configs/).
share=$prefix/share/naowalk
test -f "$share/docs/agent.md" && test -f "$share/docs/architecture.md"
run_isolated "$share/tools/scripts/validate_walk.sh" walk_forward_ga.yaml forward 1 >validate.txt
grep -q "^falls: 0" validate.txt && grep -q "^seeds: 1" validate.txt
"$prefix/bin/naowalk" walk --scenario forward --seconds 1 --quiet --log walk.csv >/dev/null
run_isolated /usr/bin/python3 "$share/tools/scripts/plot.py" walk --csv walk.csv --out-prefix walk
test -s walk_topview.png
grep -q "$share" <<<"$("$prefix/bin/naowalk" --help)"
python_dir=$(find "$prefix/lib" -path '*/dist-packages/naowalk' -type d | head -1)
if [ -n "$python_dir" ]; then
  run_isolated /usr/bin/python3 -c "
import sys; sys.path.insert(0, '$(dirname "$python_dir")')
import naowalk
assert naowalk.__file__.startswith('$prefix/'), naowalk.__file__
assert naowalk.data_dir() == '$prefix/share/naowalk', naowalk.data_dir()
s = naowalk.run_scenario('forward', seconds=1.0)
env = naowalk.Env('walk-residual', episode_seconds=0.2)
env.reset(seed=1)
print('python:', naowalk.__file__, s['distance_x_m'], env.step(env.action_space.sample())[1])"
fi
echo "install test: ok (prefix moved to $prefix)"
