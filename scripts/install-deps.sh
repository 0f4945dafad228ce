#!/usr/bin/env bash
# Installs every Debian package fcv needs, in one apt-get command. Idempotent:
# when everything is already installed it returns without touching apt.
#
# FCV_BROWSER_PEER=1 (the default) also installs the browser peer of parcoords (`plotly`,
# accelerated/parcoords/plotly_peer.cpp): Debian's chromium (measured: ~2 minutes, ~140 MB
# download, ~480 MB on disk), node and npm when the `node`/`npm` commands are missing (an image's
# own node build may bundle npm: Debian's npm is then not installed), and `npm ci` in
# peers/plotly from its committed package-lock.json (plotly.js-dist-min, puppeteer-core; ~20 s,
# ~65 MB; nothing is downloaded at run time). FCV_BROWSER_PEER=0 leaves it out: the plotly peer
# then fails with a message naming this step, and its tests skip.
set -euo pipefail
cd "$(dirname "$0")/.."
BROWSER_PEER="${FCV_BROWSER_PEER:-1}"
PACKAGES=(
  build-essential cmake ninja-build pkg-config
  libvtk9-dev libembree-dev libopenimageio-dev openimageio-tools libopencv-core-dev libopencv-imgproc-dev fonts-dejavu-core libgraphviz-dev jq clang-14 libclang-rt-14-dev
  pocl-opencl-icd ocl-icd-opencl-dev opencl-headers opencl-clhpp-headers clinfo
  libbenchmark-dev libgtest-dev libgmock-dev libvolpack1-dev libeigen3-dev libtbb-dev
  nlohmann-json3-dev libcli11-dev zlib1g-dev python3 python3-matplotlib xvfb xauth valgrind
)
if [ "$BROWSER_PEER" = 1 ]; then
  PACKAGES+=(chromium)
  command -v node >/dev/null 2>&1 || PACKAGES+=(nodejs)
  command -v npm >/dev/null 2>&1 || PACKAGES+=(npm)
fi
missing=()
for p in "${PACKAGES[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#PACKAGES[@]} packages present"
else
  echo "install-deps: installing ${#missing[@]} packages: ${missing[*]}"
  SUDO=""
  [ "$(id -u)" -eq 0 ] || SUDO=sudo
  $SUDO apt-get update
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y --no-install-recommends "${PACKAGES[@]}"
fi

if [ "$BROWSER_PEER" = 1 ]; then
  # The plotly peer's node modules, exactly as locked; redone only when the lockfile changed.
  lock=peers/plotly/package-lock.json
  installed=peers/plotly/node_modules/.package-lock.json
  if [ ! -f "$installed" ] || [ "$lock" -nt "$installed" ]; then
    echo "install-deps: npm ci in peers/plotly (the browser peer)"
    (cd peers/plotly && npm ci --ignore-scripts --no-audit --no-fund)
  else
    echo "install-deps: peers/plotly/node_modules present"
  fi
else
  echo "install-deps: FCV_BROWSER_PEER=0: the browser peer (chromium, peers/plotly/node_modules) is not installed"
fi
