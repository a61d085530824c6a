#!/usr/bin/env bash
# The figures docs/results.md compares across the cases of one group
# (scripts/paper_group.sh): at every STEP mm of depth (default 20) and at the
# last row, each case's TMPs and the sample's mean and maximum and the soil's
# maximum, then the differences the paper's statements are about: vacuum
# minus air (same torque) and, per N m, each case minus its M = 0 twin
# (CASE_M0; the temperatures are affine in the torque, docs/results.md). The
# cases of a group share one mechanical run, so their rows fall at the same
# times and are compared row by row. Markdown tables, °C. A stopped group
# gives its figures so far.
#
#   scripts/paper_group_table.sh GROUP_DIR [STEP_MM]   e.g. /var/tmp/cryodrill-runs/3wt
set -euo pipefail

if [[ $# -lt 1 || $# -gt 2 ]]; then
  sed -n '2,12p' "$0" | sed 's/^# \{0,1\}//'
  exit 2
fi
group=${1%/}
step=${2:-20}
cases=()
for dir in "$group"/*/; do
  [[ -f $dir/tool_thermal.csv && -f $dir/soil.csv ]] && cases+=("$(basename "$dir")")
done
if [[ ${#cases[@]} -eq 0 ]]; then
  echo "paper_group_table: no case directory with tool_thermal.csv and soil.csv in $group" >&2
  exit 1
fi

# One line per case and row: case, row, the case's torque (N m), depth and the
# figures, from its two tables (the same rows: both are written at each
# output interval).
rows() {
  local name=$1 dir=$group/$1 torque
  torque=$(grep '^torque_nm' "$dir/scenario.resolved.toml" | head -1 | sed 's/.*= *//')
  paste -d, "$dir/tool_thermal.csv" "$dir/soil.csv" | awk -F, -v name="$name" -v torque="${torque:-nan}" '
    NR == 1 { for (i = 1; i <= NF; ++i) column[$i] = i; next }
    { printf "%s %d %s %.2f %s %s %s %s %s %s %s\n", name, NR - 1, torque, $column["depth_mm"],
        $column["tmp_e2_c"], $column["tmp_e6_c"], $column["tmp_e14_c"], $column["tmp_e21_c"],
        $column["sample_mean_c"], $column["sample_max_c"], $column["soil_max_c"] }'
}

for name in "${cases[@]}"; do rows "$name"; done | awk -v step="$step" '
  function figures(c, r,   line, k) {
    line = ""
    for (k = 1; k <= 7; ++k) line = line sprintf(" | %.2f", value[c, r, k])
    return line
  }
  # (a - b) / per at row r, each figure.
  function difference(a, b, per, r,   line, k, d) {
    line = ""
    for (k = 1; k <= 7; ++k) {
      if (value[a, r, k] == "nan" || value[b, r, k] == "nan") { line = line " | nan"; continue }
      d = (value[a, r, k] - value[b, r, k]) / per
      line = line sprintf(" | %+.2f", d)
    }
    return line
  }
  {
    c = $1; r = $2; torque[c] = $3
    if (!(c in seen)) { seen[c] = 1; order[++n] = c }
    depth[r] = $4; if (r > last) last = r
    for (k = 1; k <= 7; ++k) value[c, r, k] = $(k + 4)
  }
  END {
    # The rows shown: the first at or past each STEP mm, and the last.
    mark = 0
    for (r = 1; r <= last; ++r)
      if (depth[r] >= mark - 1e-6) { shown[++m] = r; while (mark <= depth[r] + 1e-6) mark += step }
    if (shown[m] != last) shown[++m] = last
    header = " | bit e2 | e6 | e14 | e21 | sample mean | sample max | soil max |"
    print "| depth mm | case" header
    print "| --- | --- | --- | --- | --- | --- | --- | --- | --- |"
    for (i = 1; i <= m; ++i)
      for (j = 1; j <= n; ++j) printf "| %.1f | %s%s |\n", depth[shown[i]], order[j], figures(order[j], shown[i])
    # The pairs: X against X_M0, and vacuum_Y against air_Y.
    for (j = 1; j <= n; ++j) {
      c = order[j]
      b = c "_M0"
      if (b in seen && torque[c] != torque[b])
        pair[++p] = c SUBSEP b SUBSEP (torque[c] - torque[b]) SUBSEP c ": per N m (against " b ")"
      if (c ~ /^vacuum_/) { a = c; sub(/^vacuum_/, "air_", a)
        if (a in seen) pair[++p] = c SUBSEP a SUBSEP 1 SUBSEP c " - " a }
    }
    if (p == 0) exit
    print ""
    print "| depth mm | difference" header
    print "| --- | --- | --- | --- | --- | --- | --- | --- | --- |"
    for (i = 2; i <= m; ++i)  # not the first row: every case starts alike
      for (q = 1; q <= p; ++q) { split(pair[q], part, SUBSEP)
        printf "| %.1f | %s%s |\n", depth[shown[i]], part[4], difference(part[1], part[2], part[3], shown[i]) }
  }'
