#!/usr/bin/env bash
# Installs the Debian 12 packages pellet needs, skipping those already present.
# Usage: scripts/install-deps.sh [fuzz]   (run as root, or with sudo available; fuzz: also clang
# and its runtime, for the fuzz preset)
set -euo pipefail

packages=(
  build-essential cmake ninja-build pkg-config zlib1g-dev
  libeigen3-dev libtbb-dev libhdf5-dev libtomlplusplus-dev libcli11-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  libsundials-dev libopenvdb-dev libboost-dev libboost-iostreams-dev libcgal-dev
  libopenmpi-dev openmpi-bin
  python3-numpy python3-h5py python3-matplotlib
)
[ "${1:-}" = fuzz ] && packages+=(clang libclang-rt-14-dev)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
[ ${#missing[@]} -eq 0 ] && exit 0

echo "install-deps: installing ${missing[*]}" >&2
sudo_cmd=()
[ "$(id -u)" -eq 0 ] || sudo_cmd=(sudo)
export DEBIAN_FRONTEND=noninteractive
"${sudo_cmd[@]}" apt-get update -qq
"${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
