#!/usr/bin/env bash
# The main job: installs the Debian packages, builds fcv, runs a suite (default `paper`) on the
# bundled data and writes its paper-style report to reports/<suite>/ (results.json, images/,
# index.md, charts/, tables/).
#
#   bash scripts/paper.sh [SUITE] [--no-images]
#
# Results must come from committed code: with uncommitted changes to tracked files (outside
# reports/) it refuses, unless FCV_ALLOW_DIRTY=1, and then the report says at its top
# that its results come from uncommitted code. The run is written into a temporary folder beside
# reports/<suite>/ that replaces it only once the run and the report are complete: a failed or
# interrupted run leaves the old report as it was.
set -euo pipefail
cd "$(dirname "$0")/.."

suite=paper
images=1
for arg in "$@"; do
  case "$arg" in
    --no-images) images=0 ;;
    -*) echo "usage: bash scripts/paper.sh [SUITE] [--no-images]" >&2; exit 2 ;;
    *) suite=$arg ;;
  esac
done
out=reports/$suite

if command -v git >/dev/null 2>&1 && git rev-parse --git-dir >/dev/null 2>&1; then
  # reports/ holds generated reports, which do not change results (bench/runner/machine.cpp ignores it too)
  changes=$(git status --porcelain --untracked-files=no -- . ":(exclude)reports")
  if [ -n "$changes" ]; then
    if [ "${FCV_ALLOW_DIRTY:-0}" != 1 ]; then
      echo "paper.sh: the checkout has uncommitted changes, so no commit would reproduce the results:" >&2
      echo "$changes" | head -20 >&2
      echo "paper.sh: commit them first, or set FCV_ALLOW_DIRTY=1 for a report marked as from uncommitted code" >&2
      exit 2
    fi
    echo "paper.sh: FCV_ALLOW_DIRTY=1: running on uncommitted changes; the report will say so at its top" >&2
  fi
else
  echo "paper.sh: not a git checkout: the report cannot name the commit of its results" >&2
fi

bash scripts/install-deps.sh
bash scripts/build.sh release

work=$(mktemp -d "reports/.$suite.XXXXXX.tmp")   # *.tmp is ignored by git
trap 'rm -rf "$work"' EXIT
image_args=()
[ "$images" = 1 ] && image_args=(--images "$work/images")
status=0
./build/release/fcv run "$suite" --out "$work/results.json" "${image_args[@]}" || status=$?
# fcv run exits 1 when a variant breaks its error budget (results are complete then);
# anything else is a real failure.
[ "$status" -le 1 ] || exit "$status"
./build/release/fcv report "$work/results.json" --out "$work"
chmod "$(printf "%o" $((0777 & ~0$(umask))))" "$work"   # mktemp makes it private

# Swap the finished run in; the old report is removed only once the new one is in place.
if [ -e "$out" ]; then
  mv "$out" "$work.old"
  mv "$work" "$out" || { mv "$work.old" "$out"; exit 1; }
  rm -rf "$work.old"
else
  mv "$work" "$out"
fi
trap - EXIT
[ "$status" -eq 0 ] || echo "$suite: some variants broke their error budget; see the 'Within budget' column"
echo "report: $out/index.md"
