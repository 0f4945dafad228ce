#!/usr/bin/env bash
# The main job: installs the Debian packages, builds fcv, runs the `paper` suite on the
# bundled data and writes the paper-style report to reports/paper/.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
bash scripts/build.sh release
mkdir -p reports/paper
status=0
./build/release/fcv run paper --out reports/paper/results.json --images reports/paper/images || status=$?
# fcv run exits 1 when a variant breaks its error budget (results are complete then);
# anything else is a real failure.
[ "$status" -le 1 ] || exit "$status"
./build/release/fcv report reports/paper/results.json --out reports/paper
[ "$status" -eq 0 ] || echo "paper: some variants broke their error budget; see the 'Within budget' column"
echo "report: reports/paper/index.md"
