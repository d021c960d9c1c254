#!/usr/bin/env bash
# Hardware in the loop without hardware: builds firmware/hil (the flight software cross-built for
# the Cortex-M7 against the committed header, framed over the mps2-an500's UART0), starts it on
# qemu-system-arm -M mps2-an500 with -serial pty, and flies the default airframe's nominal flight
# of seed 1 (tvc-tune sim --hil /dev/pts/N: the host's flight software and the board in
# lockstep over the line, the host driving the plant) twice on the same emulated board:
#   1. straight on QEMU's pty: every figure within the float tolerance, no retry of a tick;
#   2. through scripts/hil_relay.py, which drops or flips one byte in every 6000 both ways:
#      the same agreement, with retries (the link resynchronises on the next frame, the host
#      resends, the board answers a repeat from its stored reply without stepping again).
# Both fly to apogee (TVC_HIL_STOP=landing flies to the ground: about 13 000 ticks, 70 s a run):
# QEMU moves a byte from the pty to the UART per turn of its main loop, about 45 us, and a
# request is some 70 bytes. Skipped (exit 0, one line) without qemu-system-arm. About 40 s.
set -euo pipefail
cd "$(dirname "$0")/.."
if ! command -v qemu-system-arm >/dev/null; then
  echo "ci_hil: skipped: qemu-system-arm not installed (scripts/setup.sh installs it)"
  exit 0
fi
build="${TVC_HIL_BUILD_DIR:-build-hil}"
stop="${TVC_HIL_STOP:-apogee}"
every="${TVC_HIL_CORRUPT_EVERY:-6000}"
tool=build/tuner/tvc-tune
[[ -x $tool ]] || { echo "ci_hil: $tool not built (scripts/build.sh)" >&2; exit 2; }
cmake -S firmware/hil -B "$build" -DCMAKE_TOOLCHAIN_FILE="$PWD/firmware/cross/arm-none-eabi.cmake" \
  -DCMAKE_BUILD_TYPE=MinSizeRel -DTVC_GAINS_DIR="$PWD/firmware/generated" >/dev/null
cmake --build "$build" -j 2 >/dev/null

qemu_pid="" relay_pid=""
cleanup() {
  [[ -n $relay_pid ]] && kill "$relay_pid" 2>/dev/null && wait "$relay_pid" 2>/dev/null
  [[ -n $qemu_pid ]] && kill "$qemu_pid" 2>/dev/null && wait "$qemu_pid" 2>/dev/null
  return 0
}
trap cleanup EXIT

# QEMU names its pty on standard error or output: "char device redirected to /dev/pts/N (label
# serial0)".
qemu_log="$build/qemu.log"
qemu-system-arm -M mps2-an500 -cpu cortex-m7 -display none -monitor none -serial pty \
  -icount shift=0 -kernel "$build/tvc_hil_m7.elf" >"$qemu_log" 2>&1 &
qemu_pid=$!
pty=""
for _ in $(seq 50); do
  pty=$(sed -n 's/.*char device redirected to \(\/dev\/[^ ]*\).*/\1/p' "$qemu_log" | head -1)
  [[ -n $pty ]] && break
  kill -0 "$qemu_pid" 2>/dev/null || break
  sleep 0.1
done
if [[ -z $pty ]]; then
  echo "ci_hil: FAIL: QEMU named no pty:" >&2
  cat "$qemu_log" >&2
  exit 1
fi

failures=0
# fly NAME DEVICE [OPTION...]: the lockstep flight over DEVICE; its output in $build/NAME.txt.
fly() {
  local name=$1 device=$2
  shift 2
  echo "== $name: $tool sim --nominal --seed 1 --stop $stop --hil $device $*"
  local rc=0
  "$tool" sim --nominal --seed 1 --stop "$stop" --hil "$device" "$@" --out "$build/sim-$name" \
    | tee "$build/$name.txt" || rc=$?
  if ((rc != 0)); then
    echo "ci_hil: FAIL: $name (exit $rc)"
    failures=$((failures + 1))
  fi
}
retries() { sed -n 's/^  line: \([0-9]*\) retries.*/\1/p' "$build/$1.txt"; }
round_trip() { sed -n 's/.*at the first try): \(min [^;]*\);.*/\1/p' "$build/$1.txt"; }

fly direct "$pty" --write-scenario "$build/timed_scenario.toml"
# The board's own timing as the Monte Carlo's loop-overrun figure (none of its ticks over 10 ms).
grep -q '^loop_overrun_fraction = 0$' "$build/timed_scenario.toml" ||
  { echo "ci_hil: FAIL: the scenario written with the board's timing"; failures=$((failures + 1)); }
[[ "$(retries direct)" == 0 ]] || { echo "ci_hil: FAIL: retries on a clean line"; failures=$((failures + 1)); }

relay_out="$build/relay.txt"
python3 scripts/hil_relay.py "$pty" --every "$every" >"$relay_out" 2>"$build/relay.log" &
relay_pid=$!
relay_pty=""
for _ in $(seq 50); do
  relay_pty=$(head -1 "$relay_out" 2>/dev/null || true)
  [[ -n $relay_pty ]] && break
  sleep 0.1
done
if [[ -z $relay_pty ]]; then
  echo "ci_hil: FAIL: the relay named no pty:" >&2
  cat "$build/relay.log" >&2
  exit 1
fi
fly corrupted "$relay_pty" --hil-timeout-ms 100
kill "$relay_pid" && wait "$relay_pid" || true
relay_pid=""
cat "$build/relay.log"
corrupted_retries=$(retries corrupted)
if [[ -z $corrupted_retries || $corrupted_retries == 0 ]]; then
  echo "ci_hil: FAIL: no retries through the damaging relay"
  failures=$((failures + 1))
fi

echo "ci_hil: clean line: $(retries direct) retries, round trip $(round_trip direct)"
echo "ci_hil: damaged line (one byte in $every): $corrupted_retries retries, round trip" \
  "$(round_trip corrupted)"
if ((failures)); then
  echo "ci_hil: $failures check(s) failed"
  exit 1
fi
echo "ci_hil: both flights agree"
