#!/usr/bin/env bash
# Processor in the loop: builds the flight software for the Cortex-M7 (firmware/pil, the cross
# build's toolchain and flags) against a gains header and flies that header's airframe's nominal
# flight of seed 1 with the host's flight software and the image on QEMU's mps2-an500 in lockstep
# (tvc-tune sim --pil: the same inputs every tick, the host driving the plant), failing if the
# pyro lines or the flight state ever differ or a command or estimate differs by more than the
# stated float tolerance. Every header: the committed firmware/generated one (on the default
# airframe) and each tuning-corpus header (data/corpus.txt) on its own airframe. Skipped (exit 0,
# one line) without qemu-system-arm. About 5 s per header on this machine.
set -euo pipefail
cd "$(dirname "$0")/.."
if ! command -v qemu-system-arm >/dev/null; then
  echo "ci_pil: skipped: qemu-system-arm not installed (scripts/setup.sh installs it)"
  exit 0
fi
build="${TVC_PIL_BUILD_DIR:-build-pil}"
failures=0
# fly NAME AIRFRAME HEADER: the image built against HEADER (one build folder, reconfigured: only
# what includes the header is rebuilt), the lockstep flight on AIRFRAME.
fly() {
  local name=$1 airframe=$2 header=$3
  local gains="$PWD/$build/gains-$name"
  mkdir -p "$gains"
  cp "$header" "$gains/tvc_gains.h"
  cmake -S firmware/pil -B "$build" -DCMAKE_TOOLCHAIN_FILE="$PWD/firmware/cross/arm-none-eabi.cmake" \
    -DCMAKE_BUILD_TYPE=MinSizeRel -DTVC_GAINS_DIR="$gains" >/dev/null
  cmake --build "$build" -j 2 >/dev/null
  echo "== $name: $header on $airframe"
  build/tuner/tvc-tune sim --nominal --seed 1 --airframe "$airframe" --gains "$header" \
    --pil "$build/tvc_pil_m7.elf" --out "$build/sim-$name" "${@:4}" || {
    echo "ci_pil: FAIL: $name"
    failures=$((failures + 1))
  }
}
# The committed header's run also writes the scenario with the image's own timing, which the
# Monte Carlo must then fly (faults.loop_overrun_fraction: the share of ticks over 10 ms).
fly committed data/airframes/default.toml firmware/generated/tvc_gains.h \
  --write-scenario "$build/timed_scenario.toml"
if ! grep -q '^loop_overrun_fraction = 0$' "$build/timed_scenario.toml" ||
  ! build/tuner/tvc-tune evaluate --scenario "$build/timed_scenario.toml" --flights 2 >/dev/null; then
  echo "ci_pil: FAIL: the scenario written with the image's timing"
  failures=$((failures + 1))
fi
while read -r airframe header _; do
  case "$airframe" in '' | '#'*) continue ;; esac
  fly "$(basename "$airframe" .toml)" "data/$airframe" "data/$header"
done <data/corpus.txt
if ((failures)); then
  echo "ci_pil: $failures header(s) failed"
  exit 1
fi
echo "ci_pil: every header agrees"
