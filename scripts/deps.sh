#!/usr/bin/env bash
# Installs the Debian 12 packages sekiryu builds with, only those missing (idempotent).
set -euo pipefail
pkgs=(cmake ninja-build g++ pkg-config libhdf5-dev libyaml-cpp-dev libcli11-dev nlohmann-json3-dev
      libeigen3-dev libgtest-dev libgdal-dev gdal-bin
      libegl-dev libopengl-dev libegl-mesa0 libgl1-mesa-dri libcairo2-dev ffmpeg
      libopenvdb-dev libtbb-dev libboost-iostreams-dev)
missing=()
for p in "${pkgs[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "sekiryu: installing ${missing[*]}"
  SUDO=""; [ "$(id -u)" -ne 0 ] && SUDO=sudo
  $SUDO apt-get update -q
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -q --no-install-recommends "${missing[@]}"
fi
