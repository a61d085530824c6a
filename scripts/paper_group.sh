#!/usr/bin/env bash
# Starts the paper cases of one feed as one mechanical run (docs/speed.md,
# "Several cases from one mechanical run"): the air and vacuum cases and
# each one's torque twin (M = 0, for the sensitivity to the torque,
# docs/results.md) as thermal fields of one run.
#
#   scripts/paper_group.sh GROUP RUN_ROOT [cryodrill run options...]
#
# GROUP is 3wt, 4wt, 5wt (air, vacuum and their twins: four cases) or 0wt
# (air and its twin). The cases write RUN_ROOT/GROUP/<case>/; the first,
# air_<GROUP>, holds the progress and the checkpoint: stop the run with
# SIGINT and continue it with `cryodrill resume RUN_ROOT/GROUP/air_<GROUP>`.
# The twins' scenarios are the cases' with torque_nm = 0.0, written under
# RUN_ROOT/GROUP-scenarios/. Options after RUN_ROOT go to `cryodrill run`
# (e.g. --threads 1, with two groups running at a time: docs/results.md; or
# --set drilling.depth_mm=20 for every case).
set -euo pipefail

if [[ $# -lt 2 ]]; then
  sed -n '2,16p' "$0" | sed 's/^# \{0,1\}//'
  exit 2
fi
group=$1
root=$2
shift 2
here=$(cd "$(dirname "$0")/.." && pwd)
cryodrill=${CRYODRILL:-$here/build/cryodrill}

case $group in
  3wt | 4wt | 5wt) cases=("air_$group" "vacuum_$group") ;;
  0wt) cases=("air_$group") ;;
  *)
    echo "paper_group: GROUP is 0wt, 3wt, 4wt or 5wt, not '$group'" >&2
    exit 2
    ;;
esac

scenarios=$root/$group-scenarios
mkdir -p "$scenarios"
fields=()
for c in "${cases[@]}"; do
  source=$here/scenarios/paper/$c.toml
  if ! grep -q '^torque_nm = ' "$source"; then
    echo "paper_group: $source has no 'torque_nm = ' line to make its twin from" >&2
    exit 1
  fi
  sed 's/^torque_nm = .*/torque_nm = 0.0  # the torque twin (scripts\/paper_group.sh)/' \
    "$source" > "$scenarios/${c}_M0.toml"
  if [[ $c != "${cases[0]}" ]]; then
    fields+=(--field "$source")
  fi
  fields+=(--field "$scenarios/${c}_M0.toml")
done

exec "$cryodrill" run "$here/scenarios/paper/${cases[0]}.toml" "${fields[@]}" -o "$root/$group" "$@"
