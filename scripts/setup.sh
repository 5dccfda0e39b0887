#!/usr/bin/env bash
# Installs every Debian 12 package the navigator needs to build, test and benchmark; with
# --demo only what building the navigator program and running scripts/demo.sh need.
# Safe to run twice: apt-get skips what is already installed.
set -euo pipefail

DEMO_PACKAGES=(
  build-essential cmake ninja-build pkg-config
  libeigen3-dev libgeographiclib-dev libsqlite3-dev libboost-dev
  libosmium2-dev libprotozero-dev zlib1g-dev libbz2-dev libexpat1-dev
  nlohmann-json3-dev gzip
)

PACKAGES=(
  build-essential cmake ninja-build pkg-config git
  libeigen3-dev libgeographiclib-dev libsqlite3-dev libboost-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  libosmium2-dev libprotozero-dev zlib1g-dev libbz2-dev libexpat1-dev
  gdal-bin sqlite3 osmium-tool python3 bzip2 gzip
  nlohmann-json3-dev pmccabe python3-distributed
  clang libclang-rt-14-dev
  gpsd gpsd-clients
  python3-gdal libxml2-utils chromium
)

if [ "${1:-}" = "--demo" ]; then PACKAGES=("${DEMO_PACKAGES[@]}"); fi

missing=()
for p in "${PACKAGES[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "setup: all ${#PACKAGES[@]} packages already installed"
  exit 0
fi

SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
echo "setup: installing ${missing[*]}"
$SUDO apt-get update -q
DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -q --no-install-recommends "${missing[@]}"
