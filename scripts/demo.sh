#!/usr/bin/env bash
# The demo: what exists of the pipeline, end to end, into demo/shearlab.db.
set -euo pipefail
build=${1:-build}
bin="$build/cli/shearlab"
out=demo
mkdir -p "$out"
"$bin" version
echo "demo: the foundation is in place; the engine, queue and report arrive with later issues"
