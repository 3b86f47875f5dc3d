#!/usr/bin/env bash
# Installs every Debian 12 package bigha needs. Idempotent: about 2 s when everything is present.
# Run as root (or with sudo). The Dockerfile runs this same script.
set -euo pipefail
PACKAGES=(
  build-essential cmake ninja-build pkg-config git
  libfastrtps-dev libfastcdr-dev fastddsgen fastdds-tools
  openssl libssl-dev
  libeigen3-dev libfcl-dev libspdlog-dev libfmt-dev
  libprotobuf-dev protobuf-compiler
  libgtest-dev libgmock-dev libbenchmark-dev
  libpng-dev
  libyaml-cpp-dev libcairo2-dev fonts-dejavu-core
  nlohmann-json3-dev libcli11-dev python3-jsonschema
  libompl-dev libboost-filesystem-dev libboost-system-dev libboost-serialization-dev
  python3-matplotlib python3-numpy
  clang libclang-rt-14-dev lld
  cyclonedds-dev cyclonedds-tools iproute2
)
missing=()
for p in "${PACKAGES[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "setup: all ${#PACKAGES[@]} packages present"
  exit 0
fi
SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
echo "setup: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y --no-install-recommends "${missing[@]}"
