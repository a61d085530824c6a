#!/usr/bin/env bash
# The main job: builds cryodrill and runs the built-in demo into run-demo/.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh
./build/cryodrill run -o run-demo "$@"
