#!/usr/bin/env bash
# libFuzzer pass over fcv's readers and parsers (issue 14; fuzz/README.md).
# Usage: scripts/fuzz.sh [TARGET|all] [SECONDS]     (default: all, 10 seconds per target)
# Configures the "sanitize" preset (build/sanitize: clang-14, ASan + UBSan + libFuzzer coverage on
# every library; the sanitizer tests are built from the same libraries), builds the targets, then
# runs each target for SECONDS with its committed seeds (fuzz/corpus/TARGET, read only) and its
# dictionary; new inputs go to build/sanitize/fuzz/corpus/TARGET, crash/timeout/oom/leak inputs to
# build/sanitize/fuzz/artifacts/TARGET/, the log to build/sanitize/fuzz/logs/TARGET.log. Prints
# execs/s, coverage (cov, ft) and the verdict per target; exits 1 if any target found a crash.
# Environment: FCV_FUZZ_BUILD_DIR (another build folder of that preset, default build/sanitize),
# FCV_FUZZ_JOBS (build jobs, default nproc), FCV_FUZZ_NICE (niceness of the runs,
# default 0), FCV_FUZZ_NO_BUILD=1 (use the built targets), FCV_FUZZ_ARGS (extra libFuzzer flags),
# FCV_FUZZ_KNOWN_OPEN ("target ..." whose findings are open and recorded in
# reports/reliability.md: still run and reported, but they do not fail the exit status; default none).
set -euo pipefail
cd "$(dirname "$0")/.."
which=${1:-all}
seconds=${2:-10}
all_targets=(nrrd nrrd_detached nrrd_gzip metaimage vtk_legacy vtk_xml plot3d exodus csv scene rbf_model brush suite results fen listing geojson
             process_description process_stream)
if [ "$which" = all ]; then targets=("${all_targets[@]}"); else targets=("$which"); fi
for t in "${targets[@]}"; do
  [ -f "fuzz/targets/$t.cpp" ] || { echo "fuzz.sh: no target '$t' (fuzz/targets/*.cpp: ${all_targets[*]})" >&2; exit 2; }
done
# Leaks inside VTK 9.1 that fcv cannot free (reports/reliability.md): vtk_legacy: the legacy reader
# leaks its vtkCellArray on some malformed CELLS/CELL_TYPES sections (vtkDataReader::ReadCells from
# vtkUnstructuredGridReader::ReadMeshSimple) and other objects at exit; vtk_xml: VTK's objects on the
# frames an exception unwinds through Update(), and array iterators; exodus: 90 bytes in
# vtkExodusIIReaderPrivate::RequestInformation on a header-valid file that fcv then rejects. These
# three targets run without leak detection (libFuzzer's per-input check and LeakSanitizer's at
# exit); crashes, other exceptions and the limits still count.
leaks_of() {
  case "$1" in
    vtk_legacy | vtk_xml | exodus) echo 0 ;;
    *) echo 1 ;;
  esac
}
dict_of() {
  case "$1" in
    nrrd*) echo nrrd ;;
    *) echo "$1" ;;
  esac
}

build=${FCV_FUZZ_BUILD_DIR:-build/sanitize}
out=$build/fuzz
if ! command -v clang++-14 >/dev/null || ! ls /usr/lib/llvm-14/lib/clang/*/lib/linux/libclang_rt.fuzzer-x86_64.a >/dev/null 2>&1; then
  echo "fuzz.sh: needs clang-14 and libFuzzer: apt-get install clang-14 libclang-rt-14-dev" >&2
  exit 2
fi
if [ "${FCV_FUZZ_NO_BUILD:-0}" != 1 ]; then
  cmake --preset sanitize -B "$build" -G Ninja >/dev/null
  build_targets=()
  for t in "${targets[@]}"; do build_targets+=(--target "fuzz_$t"); done
  cmake --build "$build" -j "${FCV_FUZZ_JOBS:-$(nproc)}" "${build_targets[@]}"
fi

export ASAN_OPTIONS="${ASAN_OPTIONS:-detect_leaks=1:allocator_may_return_null=0:handle_abort=1}"
export UBSAN_OPTIONS="${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}"
failed=()
printf '%-20s %8s %10s %7s %7s %7s  %s\n' target seconds execs execs/s cov ft result
for t in "${targets[@]}"; do
  mkdir -p "$out/corpus/$t" "$out/artifacts/$t" "$out/logs"
  log="$out/logs/$t.log"
  dict="fuzz/dict/$(dict_of "$t").dict"
  dict_arg=()
  [ -f "$dict" ] && dict_arg=(-dict="$dict")
  rc=0
  # shellcheck disable=SC2086
  ASAN_OPTIONS="$ASAN_OPTIONS:detect_leaks=$(leaks_of "$t")" nice -n "${FCV_FUZZ_NICE:-0}" "$out/bin/fuzz_$t" "$out/corpus/$t" "fuzz/corpus/$t" "${dict_arg[@]}" \
    -max_total_time="$seconds" -timeout=1 -rss_limit_mb=2048 -malloc_limit_mb=2048 -print_final_stats=1 \
    -artifact_prefix="$out/artifacts/$t/" -detect_leaks="$(leaks_of "$t")" ${FCV_FUZZ_ARGS:-} >"$log" 2>&1 || rc=$?
  execs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -1)
  rate=$(sed -n 's/^stat::average_exec_per_sec: *//p' "$log" | tail -1)
  cov=$(grep -oE 'cov: [0-9]+' "$log" | tail -1 | cut -d' ' -f2 || true)
  ft=$(grep -oE 'ft: [0-9]+' "$log" | tail -1 | cut -d' ' -f2 || true)
  found=$(ls "$out/artifacts/$t" 2>/dev/null | wc -l)
  if [ "$rc" != 0 ] && [[ " ${FCV_FUZZ_KNOWN_OPEN:-} " == *" $t "* ]]; then
    result="FAILED, known open (reports/reliability.md; exit $rc; see $log)"
  elif [ "$rc" != 0 ]; then
    result="FAILED (exit $rc; see $log, inputs in $out/artifacts/$t/)"
    failed+=("$t")
  else
    result=ok
  fi
  printf '%-20s %8s %10s %7s %7s %7s  %s\n' "$t" "$seconds" "${execs:-?}" "${rate:-?}" "${cov:-?}" "${ft:-?}" "$result"
  [ "$found" = 0 ] || [ "$rc" != 0 ] || echo "  note: $found earlier artifact(s) in $out/artifacts/$t/"
done
if [ ${#failed[@]} -gt 0 ]; then
  echo "fuzz.sh: crashes in: ${failed[*]}" >&2
  for t in "${failed[@]}"; do grep -m3 -E 'ERROR|SUMMARY|contract violation|invalid object|runtime error' "$out/logs/$t.log" >&2 || true; done
  exit 1
fi
