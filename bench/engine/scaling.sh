#!/usr/bin/env bash
# Cost per particle-step of `shearlab bench` (one thread, rolling on) from 2,000 to 320,000
# particles, sizes interleaved round by round so that a change in the machine's load hits
# every size alike; prints the best and median particle-steps/s of each size and its cost
# relative to the 5,000-particle packing.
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
sizes=("2000:--particles 2000" "5000:--packing $packing" "40000:--packing $packing --tile 2"
       "135000:--packing $packing --tile 3" "200000:--particles 25000 --tile 2"
       "320000:--packing $packing --tile 4")
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
for r in $(seq 1 "$rounds"); do
  for s in "${sizes[@]}"; do
    n=${s%%:*}
    # shellcheck disable=SC2086
    "$shearlab" bench ${s#*:} --steps "$steps" --threads 1 --rolling on --reps 1 | tail -1 |
      awk -v n="$n" '{print n, $5, $NF}' >> "$work/runs.txt"
  done
done
awk '
  { v[$1] = v[$1] " " $2; builds[$1] = $3 }
  END {
    for (n in v) {
      k = split(substr(v[n], 2), a, " ")
      for (i = 1; i <= k; ++i) for (j = i + 1; j <= k; ++j) if (a[j] < a[i]) { t = a[i]; a[i] = a[j]; a[j] = t }
      best[n] = a[k]; med[n] = (k % 2) ? a[(k + 1) / 2] : 0.5 * (a[k / 2] + a[k / 2 + 1])
    }
    printf "%10s %14s %14s %8s %16s\n", "particles", "best p-s/s", "median p-s/s", "builds", "cost vs 5,000"
    split("2000 5000 40000 135000 200000 320000", order, " ")
    for (i = 1; i <= 6; ++i) { n = order[i]
      printf "%10d %14.3e %14.3e %8d %16.3f\n", n, best[n], med[n], builds[n], med["5000"] / med[n] }
  }' "$work/runs.txt"
