#!/usr/bin/env bash
# The whole test suite: installs the Debian packages, builds Release and runs every test,
# then builds the ASan+UBSan configuration of the core and reader tests and runs them.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
export OMP_WAIT_POLICY=passive
bash scripts/build.sh release
ctest --preset release
if [ "${FCV_SKIP_SANITIZE:-0}" != 1 ]; then
  bash scripts/build.sh sanitize fcv_tests_core fcv_tests_datasets
  ASAN_OPTIONS=detect_leaks=0 UBSAN_OPTIONS=print_stacktrace=1 ctest --preset sanitize
fi
