#!/usr/bin/env bash
# Re-encodes the RBF models the example scenes render (scenes/rbf/*.model.json) with the
# current encoder, at the RBF paper's criterion: mean |error| just under 2% of the value range
# (seed paper §7). About a minute on 2 cores. Usage: scripts/encode-models.sh [build-dir]
set -euo pipefail
cd "$(dirname "$0")/.."
fcv="${1:-build/release}/fcv"
[ -x "$fcv" ] || { echo "encode-models: $fcv not found; build first (scripts/build.sh)" >&2; exit 2; }
# neghip: widths at most 5% of the diagonal (5.5 voxels): fewer RBFs (500 instead of 532) and
# 10.6x fewer Gaussians in the octree instead of 6.9x (the wide ones reach every cell).
"$fcv" encode neghip --criterion mean --tolerance 0.02 --max-width 0.05 --out scenes/rbf/neghip.model.json
"$fcv" encode bluntfin --criterion mean --tolerance 0.02 --out scenes/rbf/bluntfin.model.json
"$fcv" encode disk-out-ref --attribute Temp --criterion mean --tolerance 0.02 --out scenes/rbf/disk_out_ref.model.json
