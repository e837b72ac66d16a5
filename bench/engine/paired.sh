#!/usr/bin/env bash
# Paired comparison of two shearlab builds on the same bench arguments: each round runs
# both (which goes first alternates), and the per-round ratio NEW / OLD of particle-steps
# per second is kept, so that a change of the machine's load hits both runs of a round
# alike. Prints the median and quartiles of the ratios and each build's median speed.
#
# Usage: bench/engine/paired.sh ROUNDS OLD NEW BENCH_ARGS...
#   e.g. bench/engine/paired.sh 16 old/shearlab build/cli/shearlab --packing packing.csv --steps 2000 --threads 2 --rolling on
set -euo pipefail
rounds=$1 old=$2 new=$3
shift 3
speed() { "$1" bench "${@:2}" --reps 1 | tail -1 | awk '{print $5}'; }
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
for r in $(seq 1 "$rounds"); do
  if (( r % 2 )); then b=$(speed "$new" "$@"); a=$(speed "$old" "$@"); else a=$(speed "$old" "$@"); b=$(speed "$new" "$@"); fi
  echo "$a $b" >> "$work/runs"
done
awk '{print $2 / $1}' "$work/runs" | sort -g > "$work/ratios"
awk '{print $1}' "$work/runs" | sort -g > "$work/old"
awk '{print $2}' "$work/runs" | sort -g > "$work/new"
q() { awk -v f="$2" '{v[NR] = $1} END {i = int(f * (NR - 1) + 0.5) + 1; print v[i]}' "$1"; }
printf "NEW/OLD per round: median %.3f, quartiles %.3f %.3f (%d rounds); median speed OLD %.4g, NEW %.4g particle-steps/s\n" \
  "$(q "$work/ratios" 0.5)" "$(q "$work/ratios" 0.25)" "$(q "$work/ratios" 0.75)" "$rounds" \
  "$(q "$work/old" 0.5)" "$(q "$work/new" 0.5)"
