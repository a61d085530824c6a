#!/usr/bin/env bash
# The time-scaling study of docs/speed.md: one drilling scenario run at
# several time scales S (and, with --set, any other change such as sleeping),
# each compared with the first run of the list, the reference.
#
#   scripts/time_scale_sweep.sh OUT_DIR "1 5 10 20" [cryodrill run arguments...]
#
# Runs `cryodrill run ARGS --set simulation.time_scale=S -o OUT_DIR/S<S>` for
# each S (a run whose summary.json is already there is kept), then prints per
# run its wall time and, against the reference, the largest difference of
# each TMP and of the sample's temperatures over the run, in °C
# (scripts/compare_runs.sh).
# CRYODRILL names the binary (default: build/cryodrill).
set -euo pipefail

if [[ $# -lt 2 ]]; then
  sed -n '2,12p' "$0" | sed 's/^# \{0,1\}//'
  exit 2
fi
out=$1
read -r -a scales <<<"$2"
shift 2
here=$(cd "$(dirname "$0")" && pwd)
cryodrill=${CRYODRILL:-$here/../build/cryodrill}
mkdir -p "$out"

for s in "${scales[@]}"; do
  dir=$out/S$s
  [[ -f $dir/summary.json ]] && continue
  "$cryodrill" run "$@" --set "simulation.time_scale=$s" -o "$dir" >"$out/S$s.log" 2>&1
done

runs=()
for s in "${scales[@]}"; do runs+=("$out/S$s"); done
"$here/compare_runs.sh" "${runs[@]}"
