#!/usr/bin/env bash
# Memory soak of a long `naowalk optimize`: runs the paper-scale GA (configs/ga_forward.yaml)
# for SECONDS of wall time, samples the process's resident memory every INTERVAL seconds into
# <out>/rss.csv, then stops it and reports the baseline RSS (the minimum over the first and
# the last tenth of the run) and the peak. A leak raises the baseline; flat memory does not.
#
#   tools/scripts/soak.sh [SECONDS=3600] [THREADS=1] [OUT=/tmp/naowalk-soak] [INTERVAL=10]
#   NAOWALK=<binary> (default build/tools/naowalk)
# Exit status 1 if the process died on its own or the baseline grew by more than 1 MB.
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
seconds=${1:-3600}
threads=${2:-1}
out=${3:-/tmp/naowalk-soak}
interval=${4:-10}
naowalk=${NAOWALK:-$root/build/tools/naowalk}
[[ -x $naowalk ]] || { echo "soak.sh: $naowalk: expected a built naowalk (tools/scripts/build.sh), got none"; exit 2; }
rm -rf "$out" && mkdir -p "$out"

"$naowalk" optimize --scenario forward --config "$root/configs/ga_forward.yaml" --threads "$threads" \
  --out "$out/run" --quiet >"$out/optimize.out" 2>"$out/optimize.err" &
pid=$!
echo "elapsed_s,rss_kb,evaluations" >"$out/rss.csv"
start=$SECONDS
while (( SECONDS - start < seconds )); do
  rss=$(awk '/^VmRSS:/ { print $2 }' "/proc/$pid/status" 2>/dev/null || true)
  if [[ -z $rss ]]; then
    echo "soak.sh: naowalk optimize ended after $((SECONDS - start)) s:"; cat "$out/optimize.err"; exit 1
  fi
  evals=$( (tail -n 1 "$out/run/history.csv" 2>/dev/null || true) | cut -d, -f5)
  echo "$((SECONDS - start)),$rss,${evals:-0}" >>"$out/rss.csv"
  sleep "$interval"
done
kill -KILL "$pid"
wait "$pid" 2>/dev/null || true

/usr/bin/python3 - "$out/rss.csv" <<'PY'
import csv, sys
rows = [(float(r["elapsed_s"]), float(r["rss_kb"]) / 1024, int(float(r["evaluations"] or 0)))
        for r in csv.DictReader(open(sys.argv[1]))]
# The baseline is the minimum RSS in a window (transient buffers come and go above it): the
# first tenth of the run after the warm-up (60 s, or a quarter of a short run) against the
# last tenth.
end = rows[-1][0]
warm = min(60.0, end / 4)
window = (end - warm) / 10
early = [r[1] for r in rows if warm <= r[0] <= warm + window] or [r[1] for r in rows if r[0] >= warm][:1]
late = [r[1] for r in rows if r[0] >= end - window]
growth = min(late) - min(early)
print(f"soak: {end:.0f} s, {len(rows)} samples, {rows[-1][2]} evaluations checkpointed")
print(f"soak: RSS baseline {min(early):.2f} MB after warm-up, {min(late):.2f} MB at the end; "
      f"peak {max(r[1] for r in rows):.2f} MB")
print(f"soak: baseline growth {growth:+.2f} MB from {warm:.0f} s to {end:.0f} s")
sys.exit(0 if growth <= 1.0 else 1)
PY
