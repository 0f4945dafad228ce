#!/usr/bin/env bash
# Installs every Debian package fcv needs, in one apt-get command. Idempotent:
# when everything is already installed it returns without touching apt.
set -euo pipefail
PACKAGES=(
  build-essential cmake ninja-build pkg-config
  libvtk9-dev libembree-dev libopenimageio-dev openimageio-tools libopencv-core-dev
  pocl-opencl-icd ocl-icd-opencl-dev opencl-headers opencl-clhpp-headers clinfo
  libbenchmark-dev libgtest-dev libgmock-dev libvolpack1-dev libeigen3-dev libtbb-dev
  nlohmann-json3-dev libcli11-dev zlib1g-dev python3 python3-matplotlib xvfb xauth valgrind
)
missing=()
for p in "${PACKAGES[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#PACKAGES[@]} packages present"
  exit 0
fi
echo "install-deps: installing ${#missing[@]} packages: ${missing[*]}"
SUDO=""
[ "$(id -u)" -eq 0 ] || SUDO=sudo
$SUDO apt-get update
DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y --no-install-recommends "${PACKAGES[@]}"
