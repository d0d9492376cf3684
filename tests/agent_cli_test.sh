#!/usr/bin/env bash
# naowalk agent end to end against agent_replay_server (recorded rcssserver3d sessions played
# back on loopback): the forward scenario with summary, log, config, render and plot; then each
# server fault gives one line on stderr, exit 1, and the log of the ticks played so far, whole.
# Usage: agent_cli_test.sh NAOWALK AGENT_REPLAY_SERVER WORKDIR
set -u
naowalk=$1
server=$2
dir=$3
root=$(cd "$(dirname "$0")/.." && pwd)
rm -rf "$dir" && mkdir -p "$dir"
failures=0
fail() {
  echo "agent_cli_test: FAIL: $*" >&2
  failures=$((failures + 1))
}

# start_server NAME TRANSCRIPT [FAULT AT] [trainer]: the replay server (robot type 0) in the
# background; sets port, monitor (with trainer) and server_pid.
start_server() {
  local name=$1 transcript=$2; shift 2
  "$server" "$transcript" 0 "$@" >"$dir/$name.port" 2>"$dir/$name.server.txt" &
  server_pid=$!
  port=""
  for _ in $(seq 100); do
    port=$(sed -n 's/^port \([0-9]*\).*/\1/p' "$dir/$name.port")
    monitor=$(sed -n 's/^port [0-9]* monitor //p' "$dir/$name.port")
    [ -n "$port" ] && return
    sleep 0.05
  done
  fail "$name: the replay server did not start"
}
value() { sed -n "s/^$1: //p" "$2"; }
rows() { echo $(($(wc -l <"$1") - 1)); }
# Every row of a CSV has the header's number of fields (no half-written row).
whole_csv() {
  awk -F, 'NR == 1 { n = NF } NF != n { bad = 1 } END { exit bad }' "$1"
}

# 1. The forward scenario on the ground-truth transcript: 2 s settle + 10 s walk = 500 rows.
start_server forward transcript_type0_gt.txt
timeout 120 "$naowalk" agent --port "$port" --no-trainer --scenario forward --log "$dir/forward.csv" --json "$dir/forward.json" \
  --quiet >"$dir/forward.txt" 2>"$dir/forward.err"
status=$?
wait "$server_pid" || fail "forward: the replay server found bad replies: $(cat "$dir/forward.server.txt")"
[ $status -eq 0 ] || fail "forward: exit $status: $(cat "$dir/forward.err")"
[ "$(value status "$dir/forward.txt")" = ok ] || fail "forward: status $(value status "$dir/forward.txt")"
[ "$(value ground_truth "$dir/forward.txt")" = server ] || fail "forward: ground_truth not server"
[ "$(value walk_ticks "$dir/forward.txt")" = 500 ] || fail "forward: walk_ticks $(value walk_ticks "$dir/forward.txt")"
distance=$(value distance_x_m "$dir/forward.txt")
awk -v d="$distance" 'BEGIN { exit !(d > 6.48 && d < 6.50) }' || fail "forward: distance_x_m $distance, recorded 6.49"
for key in scenario seed timing sim_time_s fell fall_time_s distance_x_m deviation_y_m heading_change_rad \
  mean_speed_x_mps body_forward_m body_left_m steps status fitness wall_time_s realtime_factor trajectory_hash; do
  grep -q "^$key: " "$dir/forward.txt" || fail "forward: summary lacks naowalk walk's key $key"
  grep -q "\"$key\":" "$dir/forward.json" || fail "forward: JSON lacks $key"
done
/usr/bin/python3 -c "import json,sys; s=json.load(open(sys.argv[1])); assert s['status'] == 'ok' and s['policy'] == 'none', s" \
  "$dir/forward.json" || fail "forward: the JSON does not parse or lacks status ok and policy none"
[ "$(rows "$dir/forward.csv")" = 500 ] || fail "forward: $(rows "$dir/forward.csv") log rows, expected 500"
whole_csv "$dir/forward.csv" || fail "forward: ragged log"
[ -s "$dir/forward.csv.config.yaml" ] || fail "forward: no effective configuration beside the log"
# The same columns as naowalk walk's log.
timeout 60 "$naowalk" walk --scenario forward --seconds 0.1 --quiet --log "$dir/walk.csv" >/dev/null ||
  fail "naowalk walk failed"
[ "$(head -1 "$dir/walk.csv")" = "$(head -1 "$dir/forward.csv")" ] || fail "forward: log header differs from naowalk walk's"
# naowalk render draws it (when built with the renderer) and tools/scripts/plot.py plots it (with matplotlib).
render_out=$(timeout 120 "$naowalk" render --log "$dir/forward.csv" --frame 5 "$dir/frame.png" --quiet 2>&1)
if [ $? -eq 0 ]; then
  [ -s "$dir/frame.png" ] || fail "render: no frame"
elif ! grep -q "without the renderer" <<<"$render_out"; then
  fail "render --log of an agent run: $render_out"
fi
if /usr/bin/python3 -c "import matplotlib" 2>/dev/null; then
  /usr/bin/python3 "$root/tools/scripts/plot.py" walk --csv "$dir/forward.csv" --out-prefix "$dir/plot" >/dev/null 2>"$dir/plot.err" ||
    fail "plot.py walk on an agent log: $(cat "$dir/plot.err")"
fi

# 2. Nobody listening (port 1 on loopback).
out=$(timeout 30 "$naowalk" agent --port 1 --scenario forward --quiet 2>&1 >/dev/null); status=$?
[ $status -eq 1 ] || fail "not listening: exit $status"
grep -q "127.0.0.1:1: expected an rcssserver3d accepting agents, got Connection refused" <<<"$out" ||
  fail "not listening: $out"
[ "$(printf '%s\n' "$out" | wc -l)" -eq 1 ] || fail "not listening: not one line: $out"

# 3. Faults mid-run (walk perceptions start at 103): NAME FAULT AT ROWS STATUS MESSAGE-FRAGMENT
while read -r name fault at expected summary_status fragment; do
  start_server "$name" transcript_type0_gt.txt "$fault" "$at"
  out=$(timeout 60 "$naowalk" agent --port "$port" --no-trainer --scenario forward --timeout-s 0.5 --log "$dir/$name.csv" --quiet \
    2>&1 >"$dir/$name.txt"); status=$?
  wait "$server_pid" || fail "$name: the replay server found bad replies: $(cat "$dir/$name.server.txt")"
  [ $status -eq 1 ] || fail "$name: exit $status"
  grep -qF -- "$fragment" <<<"$out" || fail "$name: message: $out"
  [ "$(printf '%s\n' "$out" | wc -l)" -eq 1 ] || fail "$name: not one line: $out"
  [ "$(rows "$dir/$name.csv")" = "$expected" ] || fail "$name: $(rows "$dir/$name.csv") log rows, expected $expected"
  whole_csv "$dir/$name.csv" || fail "$name: ragged log"
  [ "$(value status "$dir/$name.txt")" = "$summary_status" ] || fail "$name: summary status $(value status "$dir/$name.txt")"
  echo "ok: $name -> $out"
done <<'EOF'
silent silent 200 97 timeout the server sent nothing for 0.5 s
disconnect disconnect 300 197 disconnected the server closed the connection
truncated truncated 250 147 disconnected the server closed the connection inside a message
malformed malformed 150 47 malformed_message message 150: expected a perception, got a malformed one
oversized oversized 160 57 oversized_message expected a length prefix of 1..1048576 bytes, got 2147483648
EOF

# 4. The trainer: a relocation at perception 300 ends the walk (exit 1, one line, status
#    relocated, the log whole); three walks on one connection.
start_server relocated transcript_type0_gt.txt relocate 300 trainer
out=$(timeout 60 "$naowalk" agent --port "$port" --monitor-port "$monitor" --scenario forward --log "$dir/relocated.csv" \
  --quiet 2>&1 >"$dir/relocated.txt"); status=$?
wait "$server_pid" || fail "relocated: the replay server found bad replies: $(cat "$dir/relocated.server.txt")"
[ $status -eq 1 ] || fail "relocated: exit $status"
grep -q "relocated at t = .* s: the server's pose jumped 2.4. m in 0.02 s" <<<"$out" || fail "relocated: message: $out"
[ "$(printf '%s\n' "$out" | wc -l)" -eq 1 ] || fail "relocated: not one line: $out"
[ "$(value status "$dir/relocated.txt")" = relocated ] || fail "relocated: status $(value status "$dir/relocated.txt")"
whole_csv "$dir/relocated.csv" || fail "relocated: ragged log"
start_server walks transcript_type0_gt.txt none 0 trainer
timeout 60 "$naowalk" agent --port "$port" --monitor-port "$monitor" --scenario forward --walks 3 --seconds 1 \
  --settle-s 0.4 --json "$dir/walks.json" --quiet >"$dir/walks.txt" 2>"$dir/walks.err" || fail "walks: $(cat "$dir/walks.err")"
wait "$server_pid" || fail "walks: the replay server found bad replies: $(cat "$dir/walks.server.txt")"
[ "$(grep -c '^status: ok' "$dir/walks.txt")" = 3 ] || fail "walks: not 3 walks ok: $(cat "$dir/walks.txt")"
/usr/bin/python3 -c "import json,sys; w=json.load(open(sys.argv[1])); assert [x['walk_index'] for x in w]==[0,1,2]" \
  "$dir/walks.json" || fail "walks: the JSON is not a list of 3 walks"

# 5. Without the trainer: a scenario that leaves the own half is refused before connecting;
#    the stock scene's odometry is said on stderr, and --require-ground-truth refuses it.
out=$(timeout 60 "$naowalk" agent --port 1 --no-trainer --scenario map-forward-left --quiet 2>&1 >/dev/null); status=$?
[ $status -eq 1 ] || fail "no-trainer map-forward-left: exit $status"
grep -q "scenario map-forward-left leaves the own half" <<<"$out" || fail "no-trainer map-forward-left: $out"
start_server stock transcript_type0_stock.txt
timeout 60 "$naowalk" agent --port "$port" --no-trainer --scenario forward --seconds 3 --quiet >/dev/null \
  2>"$dir/stock.err" || fail "stock: exit $?"
wait "$server_pid"
grep -q "the server sent no pose (mypos and myorien): distances, heading and falls are the controller's odometry" \
  "$dir/stock.err" || fail "stock: no odometry warning: $(cat "$dir/stock.err")"
start_server stock_gt transcript_type0_stock.txt
out=$(timeout 60 "$naowalk" agent --port "$port" --no-trainer --scenario forward --require-ground-truth --quiet 2>&1 \
  >"$dir/stock_gt.txt"); status=$?
wait "$server_pid"
[ $status -eq 1 ] || fail "require-ground-truth: exit $status"
grep -q -- "--require-ground-truth: expected the robot's pose" <<<"$out" || fail "require-ground-truth: $out"
[ "$(value status "$dir/stock_gt.txt")" = no_ground_truth ] || fail "require-ground-truth: status"
out=$(timeout 30 "$naowalk" agent --scenario forward --no-trainer --walks 2 2>&1 >/dev/null); [ $? -eq 2 ] ||
  fail "--walks 2 --no-trainer accepted"
grep -q -- "--walks: expected 1 with --no-trainer" <<<"$out" || fail "--walks 2 --no-trainer: $out"

# 6. Bad options.
out=$(timeout 30 "$naowalk" agent --scenario forward --port 0 2>&1 >/dev/null); [ $? -eq 2 ] || fail "--port 0 accepted"
grep -q -- "--port: expected an integer" <<<"$out" || fail "--port 0: $out"
out=$(timeout 30 "$naowalk" agent --scenario forward --team "two words" 2>&1 >/dev/null); [ $? -eq 2 ] || fail "bad team accepted"
grep -q -- "--team: expected 1..64 letters" <<<"$out" || fail "--team: $out"

[ $failures -eq 0 ] && echo "agent_cli_test: all passed"
exit $((failures > 0))
