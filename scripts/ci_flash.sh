#!/usr/bin/env bash
# CI's flash-dry-run job: scripts/flash.sh --dry-run end to end, from a header to the loader's
# command line. CI runs the README's command 1 before command 2, so firmware/generated/tvc_gains.h
# is the header that tuning run just wrote and the teensy-build job has just built
# build-teensy/tvc_teensy41.hex from it: the preflight checks that image (no second build). When
# the header is not a validated tuning run's (a local run of scripts/test.sh without command 1)
# or there is no image, flash.sh builds one from the committed default example header instead;
# without a Teensy SDK it says it skipped. Exit as flash.sh: 0 GO, 3 NO-GO, 2 an error.
set -euo pipefail
cd "$(dirname "$0")/.."
header=firmware/generated/tvc_gains.h
image=build-teensy/tvc_teensy41.hex
if grep -q '^inline constexpr char kProvenanceVerdict\[\] = "validated";' "$header" && [[ -f $image ]]; then
  echo "ci_flash: $header (a validated tuning run's) and $image, built from it by teensy_build.sh"
  exec scripts/flash.sh --dry-run --gains "$header" --image "$image"
fi
echo "ci_flash: $header is not a validated tuning run's, or no $image: building data/examples/default_gains.h"
exec scripts/flash.sh --dry-run --gains data/examples/default_gains.h
