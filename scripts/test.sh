#!/usr/bin/env bash
# The whole test suite: installs the Debian packages, builds Release and runs every test, then
# builds the ASan+UBSan configuration (clang 14) and runs the core, reader, two-level, RBF (OpenCL
# host included), parcoords, sdof, flowfc, processvis, harness and conformance tests under it
# (CMakePresets.json "sanitize" leaves out the slowest cases, the VTK peers' child processes and
# the Graphviz peers, whose plugins load with RTLD_DEEPBIND, which the sanitizer runtime refuses),
# then runs every fuzz target of that build for a few seconds.
set -euo pipefail
cd "$(dirname "$0")/.."
# The browser peer (chromium, ~2 minutes to install) is left out of the test run unless asked
# for (FCV_BROWSER_PEER=1): its tests then skip, saying so; the main job installs it.
FCV_BROWSER_PEER="${FCV_BROWSER_PEER:-0}" bash scripts/install-deps.sh
export OMP_WAIT_POLICY=passive
bash scripts/build.sh release
ctest --preset release
if [ "${FCV_SKIP_SANITIZE:-0}" != 1 ]; then
  bash scripts/build.sh sanitize fcv fcv_tests_core fcv_tests_datasets fcv_tests_twolevel fcv_tests_rbf fcv_tests_parcoords fcv_tests_sdof \
    fcv_tests_flowfc fcv_tests_processvis fcv_tests_harness fcv_tests_conformance
  ASAN_OPTIONS=detect_leaks=0 UBSAN_OPTIONS=print_stacktrace=1 ctest --preset sanitize
fi

# ---- short fuzz pass (issue 14, fuzz/README.md): every libFuzzer target, built in the same
# instrumented build folder from the libraries the sanitizer tests above used (only the targets'
# own sources compile here), for FCV_FUZZ_SECONDS (default 5) seconds over its committed corpus,
# which includes the regression inputs of fixed findings; any crash, sanitizer report, leak,
# hang over 1 s or allocation over 2 GiB fails the run, except in the targets of
# FCV_FUZZ_KNOWN_OPEN: by default the three whose open findings are inside VTK 9.1's readers
# (reports/reliability.md "Open"): they still run and print their result. FCV_FUZZ=0 leaves the
# pass out.
if [ "${FCV_SKIP_SANITIZE:-0}" != 1 ] && [ "${FCV_FUZZ:-1}" = 1 ]; then
  FCV_FUZZ_KNOWN_OPEN="${FCV_FUZZ_KNOWN_OPEN-metaimage vtk_legacy exodus}" bash scripts/fuzz.sh all "${FCV_FUZZ_SECONDS:-5}"
fi
