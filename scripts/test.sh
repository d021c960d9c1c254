#!/usr/bin/env bash
# Set-up, build and every test, each job timed: the host suites under ctest; the Cortex-M7 cross
# build of the flight software (it must link without malloc or operator new); the Teensy 4.1 build
# from ../shared/teensy-sdk (skipped without an SDK), and scripts/flash.sh --dry-run from that
# image's header to the loader's command (scripts/ci_flash.sh: the preflight GO, the image reused;
# skipped without an SDK); the flight software on QEMU's Cortex-M7 in lockstep with
# the simulator (PIL), and over its emulated UART on a pty, clean and through a relay that damages
# bytes (HIL); the whole ctest suite under ASan and UBSan; each libFuzzer harness for 20 s. TVC_SKIP_JOBS="name ..." skips jobs by name (e.g. for a quick local run); CI
# runs them all.
set -euo pipefail
cd "$(dirname "$0")/.."
source scripts/jobs.sh

run_job setup scripts/setup.sh
run_job build scripts/build.sh
run_job ctest bash -c 'cd build && ctest --output-on-failure -j "$(nproc)"'
run_job cross-build scripts/cross_build.sh
run_job teensy-build scripts/teensy_build.sh
run_job flash-dry-run scripts/ci_flash.sh
run_job pil scripts/ci_pil.sh
run_job hil scripts/ci_hil.sh
run_job sanitizers scripts/ci_sanitizers.sh
run_job fuzz env TVC_FUZZ_SECONDS=20 scripts/ci_fuzz.sh
jobs_summary
