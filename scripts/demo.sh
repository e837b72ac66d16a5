#!/usr/bin/env bash
# The demo: the whole pipeline on the demo campaign, into demo/.
#   grain scan -> image analysis -> sphericity distribution (campaigns/data/)
#   campaign -> queue (demo/shearlab.db) -> local workers -> results -> report
set -euo pipefail
build=${1:-build}
bin="$build/cli/shearlab"
out=demo
mkdir -p "$out"
db="$out/shearlab.db"
step() { printf '\n== %s\n' "$*"; }

"$bin" version

step "grain image analysis: a synthetic 600 dpi scan of 300 angular grains"
"$bin" grains synth --image "$out/grains/scan.png" --width 2400 --height 1800 --grains 300 \
  --dpi 600 --seed 1
"$bin" grains analyze "$out/grains/scan.png" --dpi 600 --out "$out/grains"
# The demo campaign's sphericity distribution is this analysis' output, committed so that
# the campaign is valid on a fresh checkout; the demo checks it is still what the analysis gives.
if cmp -s "$out/grains/sphericity.csv" campaigns/data/demo-scan-sphericity.csv; then
  echo "campaigns/data/demo-scan-sphericity.csv: identical to this analysis"
else
  echo "warning: campaigns/data/demo-scan-sphericity.csv differs from this analysis" >&2
fi

step "campaign: validate and submit (a second submit adds nothing)"
"$bin" campaign validate campaigns/demo.json
"$bin" --db "$db" campaign submit campaigns/demo.json
"$bin" --db "$db" campaign submit campaigns/demo.json

step "run: 2 local workers, one child process per job"
"$bin" --db "$db" run --workers 2

step "status and results"
"$bin" --db "$db" status --verify
"$bin" --db "$db" export --csv -o "$out/results.csv"
"$bin" --db "$db" export --json -o "$out/results.json"
"$bin" --db "$db" query --campaign demo

step "report"
"$bin" --db "$db" report --campaign demo --out "$out/report"
echo
echo "demo done: database $db, report $out/report/report.html, results $out/results.csv"
