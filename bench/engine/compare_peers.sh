#!/usr/bin/env bash
# shearlab's engine benchmark and the peer DEM codes (Debian's LAMMPS and LIGGGHTS) on the
# same workload, interleaved round by round so that a change in the machine's load hits
# every code alike; prints the median loop time of each and shearlab's ratios.
#
# Usage: bench/engine/compare_peers.sh PEERS_DIR [STEPS] [ROUNDS] [SHEARLAB]
#   PEERS_DIR  folder with the shared workload: packing.csv, packing.data, shear.lmp,
#              shear.liggghts (the peers' own benchmark scripts)
#   SHEARLAB   the binary (default: build/cli/shearlab)
# Extra options for `shearlab bench` can be given in SHEARLAB_BENCH_ARGS.
set -euo pipefail
peers=$(cd "$1" && pwd)
steps=${2:-10000}
rounds=${3:-3}
shearlab=$(realpath "${4:-build/cli/shearlab}")
for tool in lmp liggghts; do
  command -v "$tool" >/dev/null || { echo "compare_peers: $tool not found (apt-get install lammps liggghts)" >&2; exit 2; }
done
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cp "$peers"/packing.data "$peers"/shear.lmp "$peers"/shear.liggghts "$work"/
grep -v "xy xz yz" "$work"/packing.data > "$work"/packing_ortho.data
cd "$work"
export OMP_NUM_THREADS=1
loop_time() { awk '/^Loop time of/{print $4}' "$1"; }
results="$work/results.txt"
: > "$results"
for r in $(seq 1 "$rounds"); do
  for m in hh grr; do
    lmp -in shear.lmp -var model "$m" -var mode simple -var steps "$steps" -log "lmp.$m.$r.log" -screen none
    echo "lammps_$m $(loop_time "lmp.$m.$r.log")" >> "$results"
  done
  liggghts -in shear.liggghts -var roll epsd2 -var steps "$steps" -log "lig.$r.log" -screen none
  echo "liggghts_epsd2 $(loop_time "lig.$r.log")" >> "$results"
  for roll in on off; do
    # shellcheck disable=SC2086
    t=$("$shearlab" bench --packing "$peers"/packing.csv --steps "$steps" --threads 1 --rolling "$roll" \
        ${SHEARLAB_BENCH_ARGS:-} | awk -v roll="$roll" '$1 == roll {print $3}')
    echo "shearlab_rolling_$roll $t" >> "$results"
  done
done
median() {  # NAME: the median of that code's loop times
  awk -v name="$1" '$1 == name {print $2}' "$results" | sort -g |
    awk '{v[NR] = $1} END {print (NR % 2) ? v[(NR + 1) / 2] : 0.5 * (v[NR / 2] + v[NR / 2 + 1])}'
}
for name in lammps_hh lammps_grr liggghts_epsd2 shearlab_rolling_off shearlab_rolling_on; do
  runs=$(awk -v name="$name" '$1 == name {printf " %s", $2}' "$results")
  awk -v name="$name" -v t="$(median "$name")" -v steps="$steps" -v runs="$runs" \
    'BEGIN {printf "%-22s median loop %8.3f s  %.3e particle-steps/s  (runs:%s)\n", name, t, 5000 * steps / t, runs}'
done
ratio() { awk -v a="$(median "$2")" -v b="$(median "$3")" -v what="$1" 'BEGIN {printf "%-40s %.2f x\n", what, a / b}'; }
ratio "shearlab rolling off / lammps hh" lammps_hh shearlab_rolling_off
ratio "shearlab rolling on / liggghts epsd2" liggghts_epsd2 shearlab_rolling_on
ratio "shearlab rolling on / lammps granular" lammps_grr shearlab_rolling_on
