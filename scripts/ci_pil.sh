#!/usr/bin/env bash
# Processor in the loop: builds the flight software for the Cortex-M7 (firmware/pil, the cross
# build's toolchain and flags) against the header tvc-tune sim loads (firmware/generated), then
# flies the default airframe's nominal flight of seed 1 twice, in the host SIL and on QEMU's
# mps2-an500 in lockstep (tvc-tune sim --pil), and fails if the events differ or the gimbal
# commands differ by more than the stated float tolerance. Skipped (exit 0, one line) without
# qemu-system-arm. About 10 s on this machine.
set -euo pipefail
cd "$(dirname "$0")/.."
if ! command -v qemu-system-arm >/dev/null; then
  echo "ci_pil: skipped: qemu-system-arm not installed (scripts/setup.sh installs it)"
  exit 0
fi
build="${TVC_PIL_BUILD_DIR:-build-pil}"
cmake -S firmware/pil -B "$build" -DCMAKE_TOOLCHAIN_FILE="$PWD/firmware/cross/arm-none-eabi.cmake" \
  -DCMAKE_BUILD_TYPE=MinSizeRel -DTVC_GAINS_DIR="$PWD/firmware/generated" >/dev/null
cmake --build "$build" -j 2
build/tuner/tvc-tune sim --nominal --seed 1 --pil "$build/tvc_pil_m7.elf" --out "$build/sim"
