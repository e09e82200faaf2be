#!/usr/bin/env bash
# Installs the Debian package openclipart-svg (public-domain clip art, about
# 7,400 SVG files, 25 MB download) for `bguard gen clipart --source openclipart`
# (docs/datasets.md, "Clip art"). On request only: scripts/setup.sh --with-openclipart
# calls this; CI never does. Prints the directory that holds the SVG files.
set -euo pipefail
if ! dpkg-query -W -f='${Status}' openclipart-svg 2>/dev/null | grep -q "install ok installed"; then
  echo "[openclipart] installing Debian package openclipart-svg" >&2
  SUDO=""; [ "$(id -u)" -ne 0 ] && SUDO="sudo"
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get -o DPkg::Lock::Timeout=600 install -y -qq --no-install-recommends openclipart-svg
fi
n=$(dpkg -L openclipart-svg | grep -ci '\.svg$' || true)
echo "[openclipart] openclipart-svg installed: $n SVG files under $(dpkg -L openclipart-svg | grep -i '\.svg$' | head -1 | cut -d/ -f1-5)" >&2
