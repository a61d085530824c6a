#!/usr/bin/env bash
# Compares finished runs with a reference run, as the studies of docs/speed.md
# do: per run its wall time and step count and, against the reference, the
# largest and the last difference of each TMP, of the sample's mean and
# maximum and of the soil's maximum, in °C.
#
#   scripts/compare_runs.sh REF_RUN_DIR RUN_DIR...
#
# The histories are compared in physical time (scripts/compare_histories.awk).
set -euo pipefail

if [[ $# -lt 2 ]]; then
  sed -n '2,9p' "$0" | sed 's/^# \{0,1\}//'
  exit 2
fi
here=$(cd "$(dirname "$0")" && pwd)
compare=$here/compare_histories.awk
ref=$1
shift

summary_number() { grep -o "\"$2\": *[0-9.e+-]*" "$1/summary.json" | head -1 | sed 's/.*: *//'; }
describe() { printf 'wall %.0f s, %s steps' "$(summary_number "$1" wall_time_s)" "$(summary_number "$1" steps)"; }

# The TMP columns of the reference, from its header.
tmps=$(head -1 "$ref/tool_thermal.csv" | tr ',' '\n' | grep '^tmp_' | paste -sd, -)
printf 'reference %s: %s\n' "$ref" "$(describe "$ref")"
for dir in "$@"; do
  printf '\n%s: %s\n' "$dir" "$(describe "$dir")"
  awk -v columns="$tmps" -f "$compare" "$ref/tool_thermal.csv" "$dir/tool_thermal.csv"
  awk -v columns=sample_mean_c,sample_max_c,soil_max_c -f "$compare" "$ref/soil.csv" "$dir/soil.csv"
done
