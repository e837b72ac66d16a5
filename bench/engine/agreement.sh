#!/usr/bin/env bash
# Agreement with LAMMPS gran/hooke/history on the shared workload (rolling resistance off):
# the mean stress p and the shear stress s_xz every 1,000 steps, for LAMMPS and for shearlab
# in several particle orders: the bench's sort, the file's order and SHUFFLES random orders.
# The order of the list sets the order of each particle's sums, so these are realisations
# of one chaotic run that differ in round-off only; their spread says how far apart two
# correct codes can be after STEPS steps. Prints every series, then each realisation's
# difference from LAMMPS at the last step and in the mean over the series.
#
# Usage: bench/engine/agreement.sh PEERS_DIR [STEPS] [SHUFFLES] [SHEARLAB]
#   PEERS_DIR  the shared peers folder (packing.csv, packing.data, shear.lmp)
set -euo pipefail
peers=$(realpath "$1")
steps=${2:-10000}
shuffles=${3:-3}
shearlab=$(realpath "${4:-build/cli/shearlab}")
command -v lmp >/dev/null || apt-get install -y -q lammps >/dev/null
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

# LAMMPS: the shared input, printing p and p_xz (c_p[5]) every 1,000 steps.
cp "$peers"/packing.data "$work"/
sed -e 's/^thermo_style .*/thermo_style    custom step c_p c_p[5]/' -e 's/^thermo .*/thermo          1000/' \
  "$peers"/shear.lmp > "$work"/shear.lmp
(cd "$work" && OMP_NUM_THREADS=1 lmp -in shear.lmp -var model hh -var steps "$steps" -log lmp.log -screen none)
awk '/^ *Step /{on=1; next} /^Loop time/{on=0} on && $1 ~ /^[0-9]+$/ && $1 > 0 {print $1, $2, $3}' \
  "$work"/lmp.log > "$work"/series.lammps

# shearlab: one run per order (threads do not change a bit, so two are used for speed).
orders=("sorted:" "file:--no-sort")
for s in $(seq 1 "$shuffles"); do orders+=("shuffle$s:--shuffle $s"); done
for o in "${orders[@]}"; do
  name=${o%%:*}
  # shellcheck disable=SC2086
  "$shearlab" bench --packing "$peers"/packing.csv --steps "$steps" --threads 2 --rolling off \
    --series 1000 ${o#*:} | awk '$1 ~ /^[0-9]+$/ && $1 > 0 {print $1, $2, $6}' > "$work/series.$name"
done

names=("${orders[@]%%:*}")
awk -v names="${names[*]}" '
  FNR == 1 { f++ }
  f == 1 { step[++n] = $1; lp[$1] = $2; lx[$1] = $3; next }
  { p[f, $1] = $2; x[f, $1] = $3 }
  END {
    k = split(names, nm, " ")
    printf "%6s %10s %17s %12s %17s   (kPa; shearlab: min..max of %d orders)\n", "step", "LAMMPS p", "shearlab p", "LAMMPS s_xz", "shearlab s_xz", k
    for (i = 1; i <= n; ++i) {
      s = step[i]; pmin = xmin = 1e300; pmax = xmax = -1e300
      for (r = 2; r <= k + 1; ++r) {
        if (p[r, s] < pmin) pmin = p[r, s]; if (p[r, s] > pmax) pmax = p[r, s]
        if (x[r, s] < xmin) xmin = x[r, s]; if (x[r, s] > xmax) xmax = x[r, s]
      }
      printf "%6d %10.1f %8.1f..%-7.1f %12.1f %8.1f..%-7.1f\n", s, lp[s] / 1000, pmin / 1000, pmax / 1000, lx[s] / 1000, xmin / 1000, xmax / 1000
    }
    printf "\n"
    last = step[n]
    printf "%-10s %14s %14s %16s %16s\n", "order", "p at " last, "s_xz at " last, "mean p", "mean s_xz"
    lpm = lxm = 0; for (i = 1; i <= n; ++i) { lpm += lp[step[i]] / n; lxm += lx[step[i]] / n }
    for (r = 2; r <= k + 1; ++r) {
      pm = xm = 0; for (i = 1; i <= n; ++i) { pm += p[r, step[i]] / n; xm += x[r, step[i]] / n }
      printf "%-10s %+13.2f%% %+13.2f%% %+15.2f%% %+15.2f%%\n", nm[r - 1], 100 * (p[r, last] / lp[last] - 1),
             100 * (x[r, last] / lx[last] - 1), 100 * (pm / lpm - 1), 100 * (xm / lxm - 1)
      sp += p[r, last] / k; sx += x[r, last] / k; spm += pm / k; sxm += xm / k
    }
    printf "%-10s %+13.2f%% %+13.2f%% %+15.2f%% %+15.2f%%\n", "all orders", 100 * (sp / lp[last] - 1),
           100 * (sx / lx[last] - 1), 100 * (spm / lpm - 1), 100 * (sxm / lxm - 1)
  }' "$work"/series.lammps "${names[@]/#/$work/series.}"
