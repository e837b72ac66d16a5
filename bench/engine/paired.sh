#!/usr/bin/env bash
# Paired comparison of two shearlab commands on the same bench arguments: each round runs
# both (which goes first alternates), and the per-round ratio NEW / OLD of particle-steps
# per second is kept, so that a change of the machine's load hits both runs of a round
# alike. Prints the median and quartiles of the ratios, each command's median speed and
# the ratio of the best runs. OLD and NEW are a shearlab binary, optionally with bench
# options of its own (split at spaces: no spaces in the path).
#
# Usage: bench/engine/paired.sh ROUNDS OLD NEW BENCH_ARGS...
#   two builds:  bench/engine/paired.sh 16 old/shearlab build/cli/shearlab --packing packing.csv --steps 2000 --threads 2 --rolling on
#   two options: bench/engine/paired.sh 12 "build/cli/shearlab --threads 1" "build/cli/shearlab --threads 2" --packing packing.csv --steps 3000 --rolling on
set -euo pipefail
rounds=$1 old=$2 new=$3
shift 3
speed() {  # COMMAND BENCH_ARGS...: the binary, then `bench`, its own options and the shared ones
  local -a cmd
  read -r -a cmd <<< "$1"
  "${cmd[0]}" bench "${cmd[@]:1}" "${@:2}" --reps 1 | tail -1 | awk '{print $5}'
}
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
printf "NEW/OLD per round: median %.3f, quartiles %.3f %.3f (%d rounds); median speed OLD %.4g, NEW %.4g particle-steps/s; best NEW / best OLD = %.4g / %.4g = %.3f\n" \
  "$(q "$work/ratios" 0.5)" "$(q "$work/ratios" 0.25)" "$(q "$work/ratios" 0.75)" "$rounds" \
  "$(q "$work/old" 0.5)" "$(q "$work/new" 0.5)" "$(q "$work/new" 1)" "$(q "$work/old" 1)" \
  "$(awk -v a="$(q "$work/old" 1)" -v b="$(q "$work/new" 1)" 'BEGIN {print b / a}')"
