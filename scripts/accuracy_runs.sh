#!/usr/bin/env bash
# The runs of issue 15's accuracy study on the full paper sample (docs/speed.md,
# "The plain reference on the full sample"), by name, so that any of them can be
# started again on a new machine: the 3 wt% air case's first 20 mm of drilling
# (12.2 s), the heat interval at 0.01 of the bound in every one of them (the
# reference's), into RUN_ROOT/ref/NAME. Compare a finished one with the
# reference by
#   scripts/compare_runs.sh RUN_ROOT/ref/plain RUN_ROOT/ref/NAME
#
#   scripts/accuracy_runs.sh NAME RUN_ROOT [cryodrill run options...]
#
# NAME               S    step (of the Rayleigh time)  sleeping  G (Pa)
# plain              1    0.2                          off       4e7   the reference
# s1_step04_sleep    1    0.4                          on        4e7
# s15_step04_sleep   1.5  0.4                          on        4e7
# s3_step04_sleep    3    0.4                          on        4e7   (the 3wt group's settings)
# g1e7_s3            3    0.4                          on        1e7
# g1e7_s15           1.5  0.4                          on        1e7
# g1e7_s1            1    0.4                          on        1e7
# s3_nodomain        3    0.4                          on        4e7   no dynamic domain
#   (the paper's sec. 4.1: what the domain saves and changes; against s3_step04_sleep,
#   or the S = 3 group's air_3wt, which has the same settings; docs/speed.md)
# G = 1e7 conducts as 4e7 (conduction_shear_modulus_pa) with k 29.9 W/mK, the k
# that gives its own sample the case's ETC (docs/etc.md: 0.554 / 0.01850); its
# sample is prepared on the first such run (15 min). Options after RUN_ROOT go
# to `cryodrill run` (e.g. --threads 1).
# Each ends at 12.2 s (20 mm); `cryodrill resume --stop-at-s T RUN_ROOT/ref/NAME`
# runs a finished one on to T. ref/s1_step04_sleep_on is a copy of
# s1_step04_sleep run on to 30.5 s (50 mm) so, to set beside the S = 1.5
# group's air_3wt (docs/speed.md, "Time scaling past 20 mm").
set -euo pipefail

if [[ $# -lt 2 ]]; then
  sed -n '2,30p' "$0" | sed 's/^# \{0,1\}//'
  exit 2
fi
name=$1
root=$2
shift 2
here=$(cd "$(dirname "$0")/.." && pwd)
cryodrill=${CRYODRILL:-$here/build/cryodrill}

soft=(--set material.0.shear_modulus_pa=1e7 --set material.0.conduction_shear_modulus_pa=4e7
  --set material.0.conductivity_w_mk=29.9)
case $name in
  plain)
    lever=(--set simulation.time_scale=1.0 --set simulation.rayleigh_fraction=0.2
      --set simulation.sleep.enabled=false)
    ;;
  s1_step04_sleep) lever=(--set simulation.time_scale=1.0) ;;
  s15_step04_sleep) lever=(--set simulation.time_scale=1.5) ;;
  s3_step04_sleep) lever=(--set simulation.time_scale=3.0) ;;
  g1e7_s3) lever=("${soft[@]}" --set simulation.time_scale=3.0) ;;
  g1e7_s15) lever=("${soft[@]}" --set simulation.time_scale=1.5) ;;
  g1e7_s1) lever=("${soft[@]}" --set simulation.time_scale=1.0) ;;
  s3_nodomain) lever=(--set simulation.time_scale=3.0 --set drilling.domain_below_bit_m=0) ;;
  *)
    echo "accuracy_runs: no run named '$name' (run the script alone for the list)" >&2
    exit 2
    ;;
esac

mkdir -p "$root/ref"
exec "$cryodrill" run "$here/scenarios/paper/air_3wt.toml" "${lever[@]}" \
  --set simulation.thermal_fraction=0.01 --set drilling.stop_at_s=12.2 \
  -o "$root/ref/$name" "$@"
