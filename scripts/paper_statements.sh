#!/usr/bin/env bash
# The figures docs/results.md sets beside the paper's statements, from a
# drilling run's directory (finished, or stopped: then for its last state):
# the TMPs at every 10 mm of depth and their rises, the soil's heating by
# distance from the axis, the particles above -150/-140/-130 °C and the
# hottest ones, the surface near the tool and away from it (hot soil carried
# up; the rod's buried rule), and the sample's and the ice's figures from
# summary.json.
#
#   scripts/paper_statements.sh RUN_DIR
set -euo pipefail

if [[ $# -ne 1 ]]; then
  sed -n '2,10p' "$0" | sed 's/^# \{0,1\}//'
  exit 2
fi
run=$1
# The tool's axis (x, y) from the resolved scenario.
axis=$(grep '^axis_m' "$run/scenario.resolved.toml" | tr -d '[] ' | cut -d= -f2)
ax=${axis%,*}
ay=${axis#*,}

echo "== TMPs (°C) at every 10 mm of depth, and the rise over each 10 mm"
awk -F, 'NR == 1 { for (i = 1; i <= NF; ++i) { name[i] = $i; if ($i == "depth_mm") d = i }
                   printf "depth_mm"; for (i = 1; i <= NF; ++i) if (name[i] ~ /^tmp_/) printf " %s", name[i]; print ""; next }
  { depth = $d; mark = int(depth / 10 + 1e-9) * 10
    if (mark > last || NR == 2) { last = mark; line = sprintf("%6.1f", depth)
      for (i = 1; i <= NF; ++i) if (name[i] ~ /^tmp_/) {
        line = line sprintf(" %8.2f", $i); if (NR > 2) line = line sprintf(" (%+.2f)", $i - prev[i]); prev[i] = $i }
      print line } }' "$run/tool_thermal.csv"

echo
echo "== the particles at the end (particles_final.csv), r from the axis"
hottest=$(mktemp)
trap 'rm -f "$hottest"' EXIT
awk -F, -v ax="$ax" -v ay="$ay" -v hottest="$hottest" 'NR == 1 { next }
  { r = sqrt(($2 - ax)^2 + ($3 - ay)^2) * 1e3; z = $4 * 1e3; top = z + $5 * 1e3; t = $6
    band = r < 10 ? "0-10 mm" : r < 15 ? "10-15 mm" : r < 25 ? "15-25 mm" : "25+ mm"
    n[band]++; if (t > -190) warm[band]++
    if (t > -150) a150++; if (t > -140) a140++; if (t > -130) a130++
    if (r < 15 && top > near) near = top; if (r >= 25 && top > far) far = top
    print t, r, z > hottest }
  END { for (b in n) printf "%-9s %6d particles, %6d above -190 °C\n", b, n[b], warm[b] + 0
        printf "above -150 °C: %d, above -140: %d, above -130: %d (of %d)\n", a150, a140, a130, NR - 1
        printf "highest particle top within 15 mm of the axis: %.2f mm; beyond 25 mm: %.2f mm\n", near, far }' \
  "$run/particles_final.csv"
echo "hottest (°C, r mm, z mm):"
# awk reads the whole sorted list (head would stop sort with SIGPIPE, which
# pipefail turns into a failure of the script).
sort -g -r "$hottest" | awk 'NR <= 8 { printf "  %.1f %.1f %.1f\n", $1, $2, $3 }'

echo
echo "== summary.json: energies (J), the sample, the soil and the ice"
grep -E '"(soil_to_tool|source|environment_to_tool|final_max_c|final_mean_c|peak_max_c|peak_mean_c|soil_max_c|depth_mm|sample_lost_pct|worst_particle_lost_pct|soil_lost_pct|verdict|mean_of_rows|max_of_rows)"' \
  "$run/summary.json" | sed 's/^ */  /'
