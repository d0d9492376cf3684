#!/usr/bin/env bash
# Re-validates a walk parameter set over fresh noise seeds: mean and minimum forward speed,
# progress along the scenario's objective (m/s, or rad/s for a turn), and falls.
#   usage: tools/scripts/validate_walk.sh PARAMS.yaml [SCENARIO=forward] [SEEDS=20] [FIRST_SEED=1001]
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)  # the source tree, or <prefix>/share/naowalk installed
params=$1; scenario=${2:-forward}; seeds=${3:-20}; first=${4:-1001}
if [ -n "${NAOWALK:-}" ]; then naowalk=$NAOWALK
elif [ -x "$root/build/tools/naowalk" ]; then naowalk=$root/build/tools/naowalk
elif [ -x "$root/../../bin/naowalk" ]; then naowalk=$(cd "$root/../../bin" && pwd)/naowalk
else naowalk=naowalk; fi
for ((s = first; s < first + seeds; ++s)); do
  "$naowalk" walk --scenario "$scenario" --params "$params" --noise "$root/configs/noise_ga.yaml" \
    --seed "$s" --quiet | awk -v s="$s" '/^fell:/ {f = $2} /^mean_speed_x_mps:/ {v = $2}
      /^deviation_y_m:/ {d = $2} /^progress_rate:/ {p = $2} END {print s, v, f, d, p}'
done | awk '{n++; sum += $2; if (n == 1 || $2 < min) min = $2; if ($3 == "true") falls++;
             dev += ($4 < 0 ? -$4 : $4); psum += $5; if (n == 1 || $5 < pmin) pmin = $5
             printf "seed %s: speed %.4f m/s fell %s deviation_y %.3f m progress_rate %.4f\n", $1, $2, $3, $4, $5}
            END {printf "seeds: %d\nmean_speed_x_mps: %.4f\nmin_speed_x_mps: %.4f\nfalls: %d\nmean_abs_deviation_y_m: %.3f\nmean_progress_rate: %.4f\nmin_progress_rate: %.4f\n",
                 n, sum / n, min, falls + 0, dev / n, psum / n, pmin}'
