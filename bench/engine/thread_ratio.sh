#!/usr/bin/env bash
# Two threads against one on the same bench arguments (the issue's 1.8 x target): a paired
# comparison (paired.sh) of one thread (OLD) and two (NEW).
#
# Usage: bench/engine/thread_ratio.sh ROUNDS SHEARLAB BENCH_ARGS...
#   e.g. bench/engine/thread_ratio.sh 12 build/cli/shearlab --packing packing.csv --steps 3000 --rolling on
set -euo pipefail
rounds=$1 shearlab=$2
shift 2
# The cores' probe, built beside the binary (build/bench/engine/core_probe for
# build/cli/shearlab), frames each round where it exists (paired.sh, PROBE).
probe="$(dirname "$shearlab")/../bench/engine/core_probe"
[[ -z "${PROBE+x}" && -x "$probe" ]] && export PROBE="$probe"
exec "$(dirname "$0")/paired.sh" "$rounds" "$shearlab --threads 1" "$shearlab --threads 2" "$@"
