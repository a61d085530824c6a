#!/usr/bin/env bash
# Copies a finished paper case's small outputs into the repository, as
# issue 16 asks: results/paper/CASE/ gets summary.json, the TMP, soil and
# drilling histories (tool_thermal.csv, soil.csv, drilling.csv) thinned to at
# most 2,000 rows each (the first and the last row always kept), the PNG
# figures and the resolved scenario. No VTU, no checkpoint.
#
#   scripts/paper_results.sh RUN_DIR CASE     e.g. ... /var/tmp/cryodrill-runs/air_3wt_G4e7 air_3wt
set -euo pipefail

if [[ $# -ne 2 ]]; then
  sed -n '2,8p' "$0" | sed 's/^# \{0,1\}//'
  exit 2
fi
run=$1
case_name=$2
if [[ ! -f $run/summary.json ]]; then
  echo "paper_results: $run has no summary.json: the run has not finished" >&2
  exit 1
fi
here=$(cd "$(dirname "$0")" && pwd)
out=$here/../results/paper/$case_name
mkdir -p "$out"

# Every k-th data row, k the smallest that leaves at most 2,000, and the last.
thin() {
  awk -v max=2000 'NR == FNR { rows = FNR - 1; next }
    FNR == 1 { k = int((rows + max - 2) / (max - 1)); if (k < 1) k = 1; print; next }
    (FNR - 2) % k == 0 || FNR == rows + 1 { print }' "$1" "$1" > "$2"
}

cp "$run/summary.json" "$run/scenario.resolved.toml" "$out/"
for csv in tool_thermal.csv soil.csv drilling.csv; do
  [[ -f $run/$csv ]] && thin "$run/$csv" "$out/$csv"
done
for png in "$run"/*.png; do
  [[ -f $png ]] && cp "$png" "$out/"
done
du -sh "$out"
