#!/usr/bin/env bash
# Re-measures the ETC of every paper case (scenarios/paper/*.toml) where the
# drill works, and fails if one is more than 5 % off its target (the paper's
# measured ETC, docs/etc.md "The paper cases, calibrated"). Not a CI test: the
# first run prepares the 56,000-particle sample (about 10 to 45 minutes, then
# cached; the seven cases share it), and each case's hot wire takes a few
# minutes.
#
#   scripts/etc_paper_cases.sh [OUT_DIR [CASE...]]   (default /tmp/cryodrill-etc, all cases)
#
# The measurement (the one the cases are calibrated on): the hot wire on the
# axis, in the core zone (lateral radius 10 mm, the 1.0 mm particles), over
# the drilled depth, the band from 100 mm below the sample's top to the top.
# Every JSON result is written to OUT_DIR/<case>.json.
set -euo pipefail
cd "$(dirname "$0")/.."
out="${1:-/tmp/cryodrill-etc}"
shift || true
cases=("$@")
[ ${#cases[@]} -gt 0 ] || cases=(air_0wt air_3wt air_4wt air_5wt vacuum_3wt vacuum_4wt vacuum_5wt)
mkdir -p "$out"
cli=build/cryodrill
[ -x "$cli" ] || bash scripts/build.sh

# The measured ETC of each case (paper sec. 3 and 5.1), W/mK.
declare -A target=(
  [air_0wt]=0.209 [air_3wt]=0.554 [air_4wt]=0.677 [air_5wt]=0.861
  [vacuum_3wt]=0.408 [vacuum_4wt]=0.509 [vacuum_5wt]=0.591
)
# The drilled 100 mm below the prepared sample's surface (where its solid
# fraction falls to half: docs/sample.md), in the core.
band=(--below-surface 0.100 --lateral-radius 0.010)

failed=0
for case in "${cases[@]}"; do
  json="$out/$case.json"
  "$cli" etc "scenarios/paper/$case.toml" --method hotwire "${band[@]}" --json "$json" >/dev/null
  etc=$(python3 -c "import json,sys; print(json.load(open(sys.argv[1]))['etc_w_mk'])" "$json")
  verdict=$(awk -v e="$etc" -v t="${target[$case]}" 'BEGIN {
    d = (e - t) / t; printf "%+.1f %%", 100 * d; exit (d > 0.05 || d < -0.05) }') || {
    failed=1
    verdict="$verdict  MORE THAN 5 % OFF"
  }
  printf '%-11s ETC %.4f W/mK, target %.3f: %s\n' "$case" "$etc" "${target[$case]}" "$verdict"
done
exit $failed
