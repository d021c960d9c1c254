#!/usr/bin/env bash
# Installs what tvc-tune needs from Debian 12's (or Ubuntu's) archive, skipping what is present.
set -euo pipefail
packages=(
  cmake g++ make pkg-config
  libeigen3-dev libceres-dev libnlopt-cxx-dev libfmt-dev libcli11-dev libtomlplusplus-dev
  nlohmann-json3-dev
  libgtest-dev libbenchmark-dev libpugixml-dev libzip-dev libnetcdf-dev
  gcc-arm-none-eabi libnewlib-arm-none-eabi libstdc++-arm-none-eabi-newlib qemu-system-arm
  teensy-loader-cli
  python3 python3-matplotlib
  libopenmpi-dev openmpi-bin
  clang-14 libfuzzer-14-dev libclang-rt-14-dev
)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]})); then
  echo "setup: installing ${missing[*]}"
  sudo=""
  [ "$(id -u)" -eq 0 ] || sudo="sudo"
  $sudo apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}"
else
  echo "setup: all packages present"
fi
