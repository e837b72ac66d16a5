#!/usr/bin/env bash
# Two threads against one on the same bench arguments: each round runs one 1-thread and
# one 2-thread bench (which goes first alternates); prints the median and quartiles of the
# per-round ratios and the ratio of the best runs (the issue's 1.8 x target).
#
# Usage: bench/engine/thread_ratio.sh ROUNDS SHEARLAB BENCH_ARGS...
#   e.g. bench/engine/thread_ratio.sh 12 build/cli/shearlab --packing packing.csv --steps 3000 --rolling on
set -euo pipefail
rounds=$1 shearlab=$2
shift 2
speed() { "$shearlab" bench "$@" --reps 1 | tail -1 | awk '{print $5}'; }
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
for r in $(seq 1 "$rounds"); do
  if (( r % 2 )); then b=$(speed "$@" --threads 2); a=$(speed "$@" --threads 1); else a=$(speed "$@" --threads 1); b=$(speed "$@" --threads 2); fi
  echo "$a $b" >> "$work/runs"
done
awk '{print $2 / $1}' "$work/runs" | sort -g > "$work/ratios"
q() { awk -v f="$2" '{v[NR] = $1} END {i = int(f * (NR - 1) + 0.5) + 1; print v[i]}' "$1"; }
best1=$(awk '{print $1}' "$work/runs" | sort -g | tail -1)
best2=$(awk '{print $2}' "$work/runs" | sort -g | tail -1)
printf "2 threads / 1 per round: median %.3f, quartiles %.3f %.3f (%d rounds); best 2 threads / best 1 = %.4g / %.4g = %.3f\n" \
  "$(q "$work/ratios" 0.5)" "$(q "$work/ratios" 0.25)" "$(q "$work/ratios" 0.75)" "$rounds" "$best2" "$best1" \
  "$(awk -v a="$best1" -v b="$best2" 'BEGIN {print b / a}')"
