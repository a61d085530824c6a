# Compares columns of two time histories (CSV with a time_s column), as the
# time-scaling and sleeping studies need (docs/speed.md):
#   awk -v columns=tmp_e2_c,sample_mean_c -f compare_histories.awk REF.csv RUN.csv
# For each column, the reference is interpolated linearly at every time of
# the run inside the reference's time range; rows where either value is not a
# number (nan, the empty sample of the first rows) are left out. Prints one
# line per column: its name, the rows compared, the largest |run - ref| and
# the difference at the run's last compared row (all in the column's units).
BEGIN { FS = ","; n_columns = split(columns, wanted, ",") }
FNR == 1 {
  file++
  for (k = 1; k <= NF; k++) index_of[file, $k] = k
  if (!((file, "time_s") in index_of)) { print FILENAME ": no time_s column" > "/dev/stderr"; failed = 1; exit 2 }
  for (c = 1; c <= n_columns; c++)
    if (!((file, wanted[c]) in index_of)) { print FILENAME ": no column " wanted[c] > "/dev/stderr"; failed = 1; exit 2 }
  next
}
function finite(text) { return text ~ /^-?[0-9.]+([eE][-+]?[0-9]+)?$/ }
file == 1 {
  rows++
  ref_time[rows] = $index_of[1, "time_s"]
  for (c = 1; c <= n_columns; c++) ref[c, rows] = $index_of[1, wanted[c]]
  next
}
{
  t = $index_of[2, "time_s"]
  if (t < ref_time[1] || t > ref_time[rows]) next
  while (at < rows - 1 && ref_time[at + 1] <= t) at++
  if (at == 0) at = 1
  lo = at; hi = at + 1 <= rows ? at + 1 : at
  for (c = 1; c <= n_columns; c++) {
    value = $index_of[2, wanted[c]]
    if (!finite(value) || !finite(ref[c, lo]) || !finite(ref[c, hi])) continue
    span = ref_time[hi] - ref_time[lo]
    w = span > 0 ? (t - ref_time[lo]) / span : 0
    expected = ref[c, lo] + w * (ref[c, hi] - ref[c, lo])
    d = value - expected
    compared[c]++
    if (d < 0 ? -d > worst[c] : d > worst[c]) worst[c] = d < 0 ? -d : d
    last[c] = d
  }
}
END {
  if (failed) exit 2
  for (c = 1; c <= n_columns; c++)
    printf "%s rows=%d max_abs_diff=%.3f last_diff=%.3f\n", wanted[c], compared[c], worst[c], last[c]
}
