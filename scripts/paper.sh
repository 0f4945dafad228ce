#!/usr/bin/env bash
# The main job: installs the Debian packages, builds fcv, runs the `paper` suite on the
# bundled data and writes the paper-style report to reports/paper/.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
bash scripts/build.sh release
mkdir -p reports/paper
./build/release/fcv run paper --out reports/paper/results.json --images reports/paper/images || status=$?
./build/release/fcv report reports/paper/results.json --out reports/paper
echo "report: reports/paper/index.md"
exit "${status:-0}"
