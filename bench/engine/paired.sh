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
#
# With PROBE set to the core_probe program (bench/engine/core_probe.cpp), each round is
# framed by a probe of every core's streaming rate and of a cache line's round trip
# between cores, and two more lines give the same figures over the rounds whose cores
# were near (round trip at most PROBE_MAX_NS, default 200, before and after the round)
# and over those far (above it, before and after): the host moves the virtual cores, and
# two threads run 1.8 times one on near cores, 1.3 on far ones. PROBE_MIN (default 0)
# also asks the streams' slowest/fastest to be at least that (40 ms streams: noisy). The
# per-round probes go to stderr.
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
# The probe's line; its last field is the streams' slowest/fastest (1 without a probe).
probe() { if [[ -n "${PROBE:-}" ]]; then "$PROBE"; else echo 1; fi; }
# The longest cache-line round trip between cores in a probe's line, ns (0 without one).
trip() { awk '{t = 0; for (i = 1; i < NF; ++i) if ($i ~ /^roundtrip/ && $(i + 1) > t) t = $(i + 1); print t}' <<< "$1"; }
for r in $(seq 1 "$rounds"); do
  l0=$(probe)
  if (( r % 2 )); then b=$(speed "$new" "$@"); a=$(speed "$old" "$@"); else a=$(speed "$old" "$@"); b=$(speed "$new" "$@"); fi
  l1=$(probe)
  echo "$a $b ${l0##* } ${l1##* } $(trip "$l0") $(trip "$l1")" >> "$work/runs"
  if [[ -n "${PROBE:-}" ]]; then echo "round $r: OLD $a NEW $b; before: $l0; after: $l1" >&2; fi
done
q() { awk -v f="$2" '{v[NR] = $1} END {i = int(f * (NR - 1) + 0.5) + 1; print v[i]}' "$1"; }
summary() {  # LABEL RUNS
  local n
  n=$(wc -l < "$2")
  if (( n == 0 )); then echo "$1: no rounds"; return; fi
  awk '{print $2 / $1}' "$2" | sort -g > "$work/ratios"
  awk '{print $1}' "$2" | sort -g > "$work/old"
  awk '{print $2}' "$2" | sort -g > "$work/new"
  printf "%s: median %.3f, quartiles %.3f %.3f (%d rounds); median speed OLD %.4g, NEW %.4g particle-steps/s; best NEW / best OLD = %.4g / %.4g = %.3f\n" \
    "$1" "$(q "$work/ratios" 0.5)" "$(q "$work/ratios" 0.25)" "$(q "$work/ratios" 0.75)" "$n" \
    "$(q "$work/old" 0.5)" "$(q "$work/new" 0.5)" "$(q "$work/new" 1)" "$(q "$work/old" 1)" \
    "$(awk -v a="$(q "$work/old" 1)" -v b="$(q "$work/new" 1)" 'BEGIN {print b / a}')"
}
summary "NEW/OLD per round" "$work/runs"
if [[ -n "${PROBE:-}" ]]; then
  # Rounds whose round trips before and after were both near (at most PROBE_MAX_NS) or
  # both far, and whose streams met PROBE_MIN.
  for class in near far; do
    awk -v c="$class" -v m="${PROBE_MIN:-0}" -v t="${PROBE_MAX_NS:-200}" \
      '$3 >= m && $4 >= m && (c == "near" ? $5 <= t && $6 <= t : $5 > t && $6 > t)' "$work/runs" > "$work/$class"
    summary "NEW/OLD, rounds on $class cores (round trip $([[ $class == near ]] && echo "<=" || echo ">") ${PROBE_MAX_NS:-200} ns, streams >= ${PROBE_MIN:-0})" \
      "$work/$class"
  done
fi
