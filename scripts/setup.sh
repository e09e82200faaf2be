#!/usr/bin/env bash
# Installs every dependency bguard needs (Debian packages + PyPI) and builds it.
# Idempotent: packages already present are not reinstalled; the build is incremental.
# Usage: scripts/setup.sh [--no-build] [--with-openclipart]
#   --with-openclipart: also install the Debian package openclipart-svg (the real clip art of
#                       `bguard gen clipart`, docs/datasets.md; on request only, never in CI)
set -euo pipefail
cd "$(dirname "$0")/.."
NO_BUILD=0; WITH_OPENCLIPART=0
for a in "$@"; do
  case "$a" in
    --no-build) NO_BUILD=1 ;;
    --with-openclipart) WITH_OPENCLIPART=1 ;;
    *) echo "usage: scripts/setup.sh [--no-build] [--with-openclipart]" >&2; exit 2 ;;
  esac
done

DEB_PACKAGES=(
  build-essential cmake ninja-build pkg-config
  libcgal-dev libgmp-dev libmpfr-dev libboost-dev libeigen3-dev
  libceres-dev                                             # bguard optimize: the geometric solver (docs/design.md)
  libopenmesh-dev                                          # bguard optimize: half-edge mesh of the combinatorial phase (BG Sec. 4.2)
  nlohmann-json3-dev libgtest-dev googletest libbenchmark-dev libjemalloc-dev
  python3 python3-pip
  # shared libraries that the gmsh and vtk wheels (export tests) load
  libgl1 libglu1-mesa libxrender1 libxcursor1 libxft2 libxinerama1 libfontconfig1 libgomp1
  libxml2-dev libfreetype-dev                              # bguard import svg|font (docs/formats.md)
  fonts-dejavu-core fonts-urw-base35                      # TrueType and CFF fonts for the import tests
  chromium  # headless: tests/reports check that the dashboard site renders without console errors
)
missing=()
for p in "${DEB_PACKAGES[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "[setup] installing Debian packages: ${missing[*]}"
  SUDO=""; [ "$(id -u)" -ne 0 ] && SUDO="sudo"
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq "${missing[@]}"
fi

# Python side (reports/): pandas + matplotlib from PyPI; gmsh, meshio, vtk for the export tests.
if [ -f reports/requirements.txt ]; then
  if ! python3 -c 'import pandas, matplotlib, numpy, pytest, gmsh, meshio, vtk' 2>/dev/null; then
    echo "[setup] installing Python packages from reports/requirements.txt"
    python3 -m pip install -q -r reports/requirements.txt || \
      python3 -m pip install -q --break-system-packages -r reports/requirements.txt
  fi
fi

[ "$WITH_OPENCLIPART" = 1 ] && bash scripts/fetch_openclipart.sh
[ "$NO_BUILD" = 1 ] && exit 0

BUILD_TYPE="${BGUARD_BUILD_TYPE:-Release}"
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE="$BUILD_TYPE" >/dev/null
cmake --build build -j "$(nproc)"
echo "[setup] built: build/bin/bguard ($BUILD_TYPE)"
