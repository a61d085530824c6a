#!/usr/bin/env bash
# Configures and builds cryodrill (Release) into build/, or into $BUILD_DIR.
# Usage: scripts/build.sh [cmake args]
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
build_dir="${BUILD_DIR:-build}"
cmake -S . -B "$build_dir" -G Ninja -DCMAKE_BUILD_TYPE=Release "$@" >/dev/null
cmake --build "$build_dir" --parallel "$(nproc)"
