#!/usr/bin/env bash
# Builds cryodrill and runs the whole test suite with CTest.
#
#   scripts/test.sh                  the Release build in build/
#   scripts/test.sh --sanitize [ARGS]  a build with AddressSanitizer and
#       UndefinedBehaviorSanitizer in build-sanitize/ (any undefined
#       behaviour, bad access or leak fails the test it happens in); ARGS go
#       to ctest, e.g. -R 'ScenarioFuzz|Checkpoint'
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh --test
if [[ "${1:-}" == "--sanitize" ]]; then
  shift
  BUILD_DIR=build-sanitize bash scripts/build.sh -DCRYODRILL_SANITIZE=ON \
    -DCMAKE_BUILD_TYPE=RelWithDebInfo
  export ASAN_OPTIONS="detect_leaks=1:abort_on_error=1:strict_string_checks=1"
  export LSAN_OPTIONS="suppressions=$PWD/tests/lsan.supp:print_suppressions=0"
  export UBSAN_OPTIONS="halt_on_error=1:print_stacktrace=1"
  ctest --test-dir build-sanitize --output-on-failure "$@"
  exit
fi
bash scripts/build.sh
# One test at a time: the tests that use two OpenMP threads would otherwise
# compete for the two cores of the reference machine.
ctest --test-dir build --output-on-failure
