#!/usr/bin/env bash
# Configures and builds one preset (default: release). Usage: scripts/build.sh [release|sanitize|no-opencl]
set -euo pipefail
cd "$(dirname "$0")/.."
preset=${1:-release}
jobs=$(nproc)
cmake --preset "$preset" -G Ninja >/dev/null
cmake --build --preset "$preset" -j "$jobs"
