#!/usr/bin/env bash
# Cost per particle-step of `shearlab bench` (one thread, rolling on) from 2,000 to 320,000
# particles, each size paired with the 5,000-particle packing in every round: the two runs
# of a pair follow each other (which goes first alternates), so that a change of the
# machine's load hits both alike, and the cost relative to 5,000 is taken per pair. Prints
# each size's best and median particle-steps/s and the median and quartiles of its
# relative cost over the rounds, then the same for 200,000 against 2,000 (the issue's
# span), from the two pairs of each round.
#
# Usage: bench/engine/scaling.sh PACKING.csv [STEPS] [ROUNDS] [SHEARLAB]
#   PACKING.csv  the shared 5,000-sphere packing (its 2^3 to 4^3 periodic tilings keep its
#                local state exactly: 40,000, 135,000, 320,000)
#   2,000 and 200,000 come from packings the bench generates (2,000 spheres; 25,000 tiled
#   2^3), the same recipe at another size.
set -euo pipefail
packing=$(realpath "$1")
steps=${2:-600}
rounds=${3:-2}
shearlab=$(realpath "${4:-build/cli/shearlab}")
reference="--packing $packing"
sizes=("2000:--particles 2000" "40000:--packing $packing --tile 2" "135000:--packing $packing --tile 3"
       "200000:--particles 25000 --tile 2" "320000:--packing $packing --tile 4")
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
speed() {  # BENCH_ARGS...: particle-steps/s and neighbour builds of one run
  # shellcheck disable=SC2086
  "$shearlab" bench $1 --steps "$steps" --threads 1 --rolling on --reps 1 | tail -1 | awk '{print $5, $NF}'
}
for r in $(seq 1 "$rounds"); do
  for s in "${sizes[@]}"; do
    n=${s%%:*}
    if (( r % 2 )); then ref=$(speed "$reference"); run=$(speed "${s#*:}"); else run=$(speed "${s#*:}"); ref=$(speed "$reference"); fi
    echo "$r $n $run $ref" >> "$work/runs.txt"  # round, size, speed, builds, 5,000's speed, builds
  done
done
awk '
  function sorted(list, a,   k, i, j, t) {
    k = split(substr(list, 2), a, " ")
    for (i = 1; i <= k; ++i) for (j = i + 1; j <= k; ++j) if (a[j] < a[i]) { t = a[i]; a[i] = a[j]; a[j] = t }
    return k
  }
  function at(a, k, f) { return a[int(f * (k - 1) + 0.5) + 1] }
  { speed[$2] = speed[$2] " " $3; builds[$2] = $4; speed[5000] = speed[5000] " " $5; builds[5000] = $6
    cost[$2] = cost[$2] " " $5 / $3; c[$1, $2] = $5 / $3 }
  END {
    for (r = 1; (r, 2000) in c; ++r) span = span " " c[r, 200000] / c[r, 2000]
    printf "%10s %14s %14s %8s %26s\n", "particles", "best p-s/s", "median p-s/s", "builds", "cost vs 5,000 (quartiles)"
    split("2000 5000 40000 135000 200000 320000", order, " ")
    for (i = 1; i <= 6; ++i) { n = order[i]
      k = sorted(speed[n], v)
      if (n == 5000) { q = sprintf("%8.3f", 1) } else { m = sorted(cost[n], w); q = sprintf("%8.3f (%.3f-%.3f)", at(w, m, 0.5), at(w, m, 0.25), at(w, m, 0.75)) }
      printf "%10d %14.3e %14.3e %8d %26s\n", n, v[k], at(v, k, 0.5), builds[n], q }
    m = sorted(span, w)
    printf "200,000 against 2,000, per round: median %.3f, quartiles %.3f-%.3f (%d rounds)\n", at(w, m, 0.5), at(w, m, 0.25), at(w, m, 0.75), m
  }' "$work/runs.txt"
