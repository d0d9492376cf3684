#!/usr/bin/env bash
# The omnidirectional speed map (README): the fastest stable walk in 8 directions and the
# fastest turn in place, in SimSpark's timing.
#
#   tools/scripts/speed_map.sh tune [DIR...]  a GA per direction (all five, or those named:
#                     forward_left left back_left backward turn_left), configs/map/ga_<dir>.yaml
#                     from configs/walk_map_<dir>.yaml, into runs/map/<dir>; the best set
#                     replaces configs/walk_map_<dir>.yaml. The right-hand directions are the
#                     mirrored left sets. Where the pick falls in validation, README says what
#                     was done (a second selection set).
#   tools/scripts/speed_map.sh validate   every set over 20 fresh noise seeds: out/speed_map.csv, a
#                     markdown table, and docs/speed_map.png (tools/scripts/plot.py speed-map).
#   tools/scripts/speed_map.sh            both.
# Forward is configs/walk_forward_ga.yaml on the paper's forward scenario (tuned on its own).
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
cd "$root"
naowalk=${NAOWALK:-$root/build/tools/naowalk}
what=${1:-all}
tuned=(forward_left left back_left backward turn_left)
if [ "$what" = tune ] && [ $# -gt 1 ]; then
  shift
  for d in "$@"; do
    [ -f "configs/map/ga_$d.yaml" ] || { echo "speed_map: expected one of ${tuned[*]}, got '$d'" >&2; exit 2; }
  done
  tuned=("$@")
fi
declare -A mirror_of=([forward_right]=forward_left [right]=left [back_right]=back_left)

# Copies a walk parameter file with step_y_m and step_theta_rad negated (the robot's mirror).
mirror() {
  awk -v src="$1" 'NR == 1 {print "# Mirror image of " src " (step_y_m and step_theta_rad negated), validated on its own."}
       /^#/ {next}
       /^(step_y_m|step_theta_rad):/ {v = -($2 + 0); if (v == 0) v = 0; printf "%s %.15g\n", $1, v; next} {print}' "$1" > "$2"
}

tune() {
  mkdir -p runs/map
  for d in "${tuned[@]}"; do
    echo "speed_map: tuning ${d//_/ }"
    "$naowalk" optimize --scenario "map-${d//_/-}" --config "configs/map/ga_$d.yaml" \
      --params "configs/walk_map_$d.yaml" --out "runs/map/$d" > "runs/map/$d.log"
    # The GA's best of 3 walks may be lucky: keep the per-generation best that falls least, then
    # walks fastest, over 20 seeds it never saw (3001-3020; the validation uses 1001-1020).
    /usr/bin/python3 tools/scripts/pick_robust_genome.py "runs/map/$d/history.csv" "configs/walk_map_$d.yaml" \
      "runs/map/$d/robust.yaml" --scenario "map-${d//_/-}" --seeds 20 --first-seed 3001 > "runs/map/$d.pick.log"
    { echo "# Omnidirectional speed map, ${d//_/ }: tools/scripts/speed_map.sh tune (configs/map/ga_$d.yaml, then the"
      echo "# most robust per-generation best, tools/scripts/pick_robust_genome.py), in SimSpark's timing;"
      echo "# validated by tools/scripts/speed_map.sh validate."
      grep -v '^#' "runs/map/$d/robust.yaml"; } > "configs/walk_map_$d.yaml.new"
    mv "configs/walk_map_$d.yaml.new" "configs/walk_map_$d.yaml"
  done
  for d in "${!mirror_of[@]}"; do mirror "configs/walk_map_${mirror_of[$d]}.yaml" "configs/walk_map_$d.yaml"; done
}

validate() {
  mkdir -p out
  local csv=out/speed_map.csv
  echo "direction,direction_deg,scenario,params,mean_progress_rate,min_progress_rate,falls,seeds" > "$csv"
  local rows=("forward 0 forward configs/walk_forward_ga.yaml"
              "forward_left 45" "left 90" "back_left 135" "backward 180"
              "back_right -135" "right -90" "forward_right -45" "turn_left turn")
  for row in "${rows[@]}"; do
    set -- $row
    local d=$1 deg=$2 scenario=${3:-map-${1//_/-}} params=${4:-configs/walk_map_$1.yaml}
    local out
    out=$(tools/scripts/validate_walk.sh "$params" "$scenario" 20 1001)
    local mean low falls
    mean=$(awk '/^mean_progress_rate:/ {print $2}' <<< "$out")
    low=$(awk '/^min_progress_rate:/ {print $2}' <<< "$out")
    falls=$(awk '/^falls:/ {print $2}' <<< "$out")
    echo "$d,$deg,$scenario,$params,$mean,$low,$falls,20" >> "$csv"
  done
  echo "| Direction | Parameters | Mean speed over 20 fresh seeds | Slowest seed | Falls |"
  echo "|---|---|---|---|---|"
  awk -F, 'NR > 1 {unit = ($2 == "turn") ? "rad/s" : "m/s"; name = $1; gsub("_", " ", name);
                   printf "| %s | `%s` | %.3f %s | %.3f | %d/20 |\n", name, $4, $5, unit, $6, $7}' "$csv"
  /usr/bin/python3 tools/scripts/plot.py speed-map "$csv" docs/speed_map.png
}

case $what in
  tune) tune ;;
  validate) validate ;;
  all) tune; validate ;;
  *) echo "speed_map: expected tune, validate or nothing, got '$what'" >&2; exit 2 ;;
esac
