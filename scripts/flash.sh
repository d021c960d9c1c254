#!/usr/bin/env bash
# From header to board: builds the Teensy 4.1 image with a gains header (scripts/teensy_build.sh),
# runs `tvc-tune preflight` on the header and that image, and only on GO flashes it with
# `teensy_loader_cli --mcu=TEENSY41 -w -v IMAGE` (Debian's teensy-loader-cli, scripts/setup.sh;
# press the board's button if it waits). docs/commands/preflight.md has the bench check after it.
#
#   scripts/flash.sh [--gains H] [--image HEX] [--dry-run] [-- PREFLIGHT OPTIONS...]
#
#   --gains H    the header to build and check (default: firmware/generated/tvc_gains.h)
#   --image HEX  flash this image instead of building one (preflight still checks that it was
#                built from H)
#   --dry-run    print the loader's command line instead of running it
#   after --     passed to tvc-tune preflight: --airframe, --scenario, --robustness-report,
#                --flights, --report, ...
#
# Exit status: 0 GO (flashed, or the command printed), 3 NO-GO (nothing flashed; preflight says
# what to run), 2 bad input or a failed build. Without a Teensy SDK (and no --image) the build is
# skipped as scripts/teensy_build.sh skips it: one line, exit 0, nothing checked or flashed.
# TVC_TUNE names the tvc-tune binary (default: build/tuner/tvc-tune, then the PATH's);
# TVC_FLASH_BUILD_DIR the build's folder (default: build-flash).
set -euo pipefail
cd "$(dirname "$0")/.."

gains=firmware/generated/tvc_gains.h
image=""
dry_run=0
preflight_args=()
while (($#)); do
  case "$1" in
    --gains) gains=${2:?flash: --gains needs a header}; shift 2 ;;
    --image) image=${2:?flash: --image needs a .hex}; shift 2 ;;
    --dry-run) dry_run=1; shift ;;
    --) shift; preflight_args=("$@"); break ;;
    -h|--help) sed -n '2,20p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    *) echo "flash: unknown option '$1' (see --help; preflight's options go after --)" >&2; exit 2 ;;
  esac
done
[[ -f "$gains" ]] || { echo "flash: $gains: no such header" >&2; exit 2; }
[[ -z "$image" || -f "$image" ]] || { echo "flash: $image: no such image" >&2; exit 2; }

tool=${TVC_TUNE:-}
if [[ -z "$tool" ]]; then
  if [[ -x build/tuner/tvc-tune ]]; then tool=build/tuner/tvc-tune
  elif command -v tvc-tune >/dev/null; then tool=$(command -v tvc-tune)
  else echo "flash: no tvc-tune (scripts/build.sh builds build/tuner/tvc-tune)" >&2; exit 2
  fi
fi

if [[ -z "$image" ]]; then
  # The build compiles tvc_gains.h from a folder of its own: a copy of the header, the same bytes
  # and so the same hash.
  out=${TVC_FLASH_BUILD_DIR:-build-flash}
  mkdir -p "$out/gains"
  cp "$gains" "$out/gains/tvc_gains.h"
  rm -f "$out/tvc_teensy41.hex"
  log="$out/teensy_build.log"
  if ! TVC_GAINS_DIR="$out/gains" TVC_TEENSY_BUILD_DIR="$out" scripts/teensy_build.sh >"$log" 2>&1; then
    cat "$log" >&2
    echo "flash: the Teensy build failed (above); nothing flashed" >&2
    exit 2
  fi
  if grep -q '^teensy_build: skipped' "$log"; then
    echo "flash: skipped: $(sed -n 's/^teensy_build: skipped: //p' "$log")"
    exit 0
  fi
  grep -E '^teensy_build: (gains header|FLASH)' "$log" | sed 's/^teensy_build/flash: build/'
  image="$out/tvc_teensy41.hex"
fi

set +e
"$tool" preflight --gains "$gains" --image "$image" "${preflight_args[@]}"
rc=$?
set -e
if ((rc == 3)); then
  echo "flash: NO-GO: $image not flashed (each FAIL above says what to run)"
  exit 3
elif ((rc != 0)); then
  echo "flash: preflight failed (exit $rc); nothing flashed" >&2
  exit 2
fi

loader=(teensy_loader_cli --mcu=TEENSY41 -w -v "$image")
if ((dry_run)); then
  echo "flash: GO; dry run, would run: ${loader[*]}"
  exit 0
fi
command -v teensy_loader_cli >/dev/null ||
  { echo "flash: teensy_loader_cli not found (scripts/setup.sh installs teensy-loader-cli)" >&2; exit 2; }
echo "flash: GO; ${loader[*]} (press the board's button if it waits)"
"${loader[@]}"
