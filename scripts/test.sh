#!/usr/bin/env bash
# Set-up, build and every test: the host suites under ctest, then the extra jobs (the Cortex-M7
# cross build of the flight software, which must link without malloc or operator new, the Teensy
# 4.1 build from ../shared/teensy-sdk (skipped without an SDK), and the
# others below), each timed. TVC_SKIP_JOBS="name ..." skips jobs by name (e.g. for a quick local
# run); CI runs them all.
set -euo pipefail
cd "$(dirname "$0")/.."
source scripts/jobs.sh

run_job setup scripts/setup.sh
run_job build scripts/build.sh
run_job ctest bash -c 'cd build && ctest --output-on-failure -j "$(nproc)"'
run_job cross-build scripts/cross_build.sh
run_job teensy-build scripts/teensy_build.sh
run_job pil scripts/ci_pil.sh
jobs_summary
