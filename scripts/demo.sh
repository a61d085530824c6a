#!/usr/bin/env bash
# The main job: builds cryodrill and runs the built-in demo into run-demo/.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh
# Threads that sleep at barriers instead of spinning: on a shared or loaded
# machine spinning makes a two-thread run many times slower (README, "Speed").
export OMP_WAIT_POLICY="${OMP_WAIT_POLICY:-passive}"
./build/cryodrill run -o run-demo "$@"
