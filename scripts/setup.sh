#!/usr/bin/env bash
# Installs every Debian 12 package pcl_smac needs to build, test and run. Idempotent.
# Run as root or with sudo available.
set -euo pipefail
PACKAGES=(
  build-essential cmake git pkg-config
  libpcl-dev pcl-tools libeigen3-dev libflann-dev libboost-program-options-dev
  libyaml-cpp-dev libgtest-dev libgmock-dev libbenchmark-dev
  libtorch-dev libgloo-dev libopenblas0-pthread
  libembree-dev libtbb-dev
  libplplot-dev plplot-driver-cairo fonts-dejavu-core
  xvfb xauth
  clang libclang-rt-14-dev bc valgrind python3
)
missing=()
for p in "${PACKAGES[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  SUDO=""
  [ "$(id -u)" -ne 0 ] && SUDO="sudo"
  echo "setup: installing ${missing[*]}" >&2
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi
