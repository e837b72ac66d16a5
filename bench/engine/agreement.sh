#!/usr/bin/env bash
# Agreement with LAMMPS gran/hooke/history on the shared workload (rolling resistance off):
# the mean stress p and the shear stress s_xz every 1,000 steps, for LAMMPS in four
# realisations (its default, no spatial sort, newton on, coarser bins; all from the state of
# packing.csv, and once more from the data file's spins, outside the means) and for shearlab in
# several particle orders (the bench's sort, the file's order and SHUFFLES random orders).
# Each code's realisations differ in the order of their sums only, so they are one chaotic
# run with other round-off; their spread says how far apart two correct runs can be after
# STEPS steps. Prints both codes' ranges every 1,000 steps, then each run's difference
# from LAMMPS' default run at the last step and in the mean over the series, and the
# shearlab mean against the LAMMPS mean.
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

# LAMMPS: the shared input, printing p and p_xz (c_p[5]) every 1,000 steps, from the state
# of packing.csv: packing.data also holds the spins its preparation left (up to 0.01 rad/s),
# which the CSV does not, so they are zeroed after read_data (the input as shared, spins and
# all, runs too: lammps-spins, outside the means). Then as many realisations of its own:
# without its spatial sort, with newton on (each pair once), and with coarser neighbour bins
# (both change the order of its sums).
cp "$peers"/packing.data "$work"/
sed -e 's/^thermo_style .*/thermo_style    custom step c_p c_p[5]/' -e 's/^thermo .*/thermo          1000/' \
  "$peers"/shear.lmp > "$work"/shear.spins.lmp
sed -e '/read_data packing.data/a set             group all omega 0.0 0.0 0.0' "$work"/shear.spins.lmp \
  > "$work"/shear.default.lmp
grep -q '^set *group all omega' "$work"/shear.default.lmp || { echo "agreement.sh: no read_data line in shear.lmp" >&2; exit 2; }
sed -e 's/^atom_modify .*/atom_modify     map array sort 0 0.0/' "$work"/shear.default.lmp > "$work"/shear.nosort.lmp
sed -e 's/^newton .*/newton          on/' "$work"/shear.default.lmp > "$work"/shear.newton.lmp
sed -e 's/^neigh_modify .*/neigh_modify    delay 0 every 1 check yes binsize 4.0e-3/' "$work"/shear.default.lmp \
  > "$work"/shear.bins.lmp
lammps=(default nosort newton bins spins)
for v in "${lammps[@]}"; do
  (cd "$work" && OMP_NUM_THREADS=1 lmp -in "shear.$v.lmp" -var model hh -var steps "$steps" -log "lmp.$v.log" -screen none)
  awk -v name="lammps-$v" '/^ *Step /{on=1; next} /^Loop time/{on=0}
    on && $1 ~ /^[0-9]+$/ && $1 > 0 {print name, $1, $2, $3}' "$work/lmp.$v.log" >> "$work"/series
done

# shearlab: one run per order (threads do not change a bit, so two are used for speed).
orders=("sorted:" "file:--no-sort")
for s in $(seq 1 "$shuffles"); do orders+=("shuffle$s:--shuffle $s"); done
for o in "${orders[@]}"; do
  name=${o%%:*}
  # shellcheck disable=SC2086
  "$shearlab" bench --packing "$peers"/packing.csv --steps "$steps" --threads 2 --rolling off \
    --series 1000 ${o#*:} | awk -v name="$name" '$1 ~ /^[0-9]+$/ && $1 > 0 {print name, $1, $2, $6}' >> "$work"/series
done

awk '
  function lmp(name) { return name ~ /^lammps-/ }
  function other_start(name) { return name == "lammps-spins" }  # printed, outside the ranges and means
  {
    if (!($1 in seen)) { seen[$1] = 1; names[++k] = $1 }
    if (!($2 in at)) { at[$2] = 1; step[++n] = $2 }
    p[$1, $2] = $3; x[$1, $2] = $4
  }
  END {
    printf "%6s %19s %19s %19s %19s   (kPa, min..max)\n", "step", "LAMMPS p", "shearlab p", "LAMMPS s_xz", "shearlab s_xz"
    for (i = 1; i <= n; ++i) {
      s = step[i]
      for (c = 0; c < 2; ++c) { pl[c] = xl[c] = 1e300; ph[c] = xh[c] = -1e300 }
      for (r = 1; r <= k; ++r) {
        if (other_start(names[r])) continue
        c = lmp(names[r]) ? 0 : 1
        if (p[names[r], s] < pl[c]) pl[c] = p[names[r], s]; if (p[names[r], s] > ph[c]) ph[c] = p[names[r], s]
        if (x[names[r], s] < xl[c]) xl[c] = x[names[r], s]; if (x[names[r], s] > xh[c]) xh[c] = x[names[r], s]
      }
      printf "%6d %9.1f..%-8.1f %9.1f..%-8.1f %9.1f..%-8.1f %9.1f..%-8.1f\n", s, pl[0] / 1000, ph[0] / 1000,
             pl[1] / 1000, ph[1] / 1000, xl[0] / 1000, xh[0] / 1000, xl[1] / 1000, xh[1] / 1000
    }
    # Each realisation against the LAMMPS default run and against the mean of the LAMMPS runs.
    last = step[n]
    for (r = 1; r <= k; ++r) {
      pm[r] = xm[r] = 0
      for (i = 1; i <= n; ++i) { pm[r] += p[names[r], step[i]] / n; xm[r] += x[names[r], step[i]] / n }
      if (other_start(names[r])) continue
      c = lmp(names[r]) ? 0 : 1; cnt[c]++
      ep[c] += p[names[r], last]; ex[c] += x[names[r], last]; epm[c] += pm[r]; exm[c] += xm[r]
    }
    ref = "lammps-default"
    printf "\n%-16s %13s %13s %13s %13s   (against %s; last: the mean of the LAMMPS runs)\n", "run",
           "p at " last, "s_xz at " last, "mean p", "mean s_xz", ref
    for (r = 1; r <= k; ++r)
      printf "%-16s %+12.2f%% %+12.2f%% %+12.2f%% %+12.2f%%\n", names[r], 100 * (p[names[r], last] / p[ref, last] - 1),
             100 * (x[names[r], last] / x[ref, last] - 1), 100 * (pm[r] / pm[1] - 1), 100 * (xm[r] / xm[1] - 1)
    printf "%-16s %+12.2f%% %+12.2f%% %+12.2f%% %+12.2f%%\n", "shearlab mean", 100 * (ep[1] / cnt[1] / (ep[0] / cnt[0]) - 1),
           100 * (ex[1] / cnt[1] / (ex[0] / cnt[0]) - 1), 100 * (epm[1] / cnt[1] / (epm[0] / cnt[0]) - 1),
           100 * (exm[1] / cnt[1] / (exm[0] / cnt[0]) - 1)
  }' "$work"/series
