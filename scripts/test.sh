#!/usr/bin/env bash
# The whole test suite: installs the Debian packages, builds Release and runs every test, then
# builds the ASan+UBSan configuration and runs the core, reader, two-level, RBF (OpenCL host
# included), parcoords, harness and conformance tests under it (CMakePresets.json "sanitize"
# leaves out the slowest cases and the VTK peers' child processes).
set -euo pipefail
cd "$(dirname "$0")/.."
# The browser peer (chromium, ~2 minutes to install) is left out of the test run unless asked
# for (FCV_BROWSER_PEER=1): its tests then skip, saying so; the main job installs it.
FCV_BROWSER_PEER="${FCV_BROWSER_PEER:-0}" bash scripts/install-deps.sh
export OMP_WAIT_POLICY=passive
bash scripts/build.sh release
ctest --preset release
if [ "${FCV_SKIP_SANITIZE:-0}" != 1 ]; then
  bash scripts/build.sh sanitize fcv fcv_tests_core fcv_tests_datasets fcv_tests_twolevel fcv_tests_rbf fcv_tests_parcoords \
    fcv_tests_harness fcv_tests_conformance
  ASAN_OPTIONS=detect_leaks=0 UBSAN_OPTIONS=print_stacktrace=1 ctest --preset sanitize
fi
