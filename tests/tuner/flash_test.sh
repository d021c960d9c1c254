#!/usr/bin/env bash
# scripts/flash.sh end to end with --dry-run on an image given with --image (no Teensy build:
# the image is a small Intel HEX carrying the tag "TVCHDR:<hash>" as firmware/src/gains_tag.cpp
# puts it in the flight image; CI's flash-dry-run job builds the real one):
#   a validated header and the image built from it: GO, the loader's command printed;
#   the same header and an image built from another header: NO-GO (exit 3), nothing run;
#   a header written with --force: NO-GO on its verdict.
#   tests/tuner/flash_test.sh TVC_TUNE SOURCE_DIR
set -uo pipefail
tool=$1
src=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
fail() { echo "flash_test: $*" >&2; exit 1; }

# An image of `bytes` with the tag of the header's hash (the first 16 hex digits of its SHA-256).
image_for() {  # HEADER OUT
  python3 - "$1" "$2" <<'PY'
import hashlib, sys
h = hashlib.sha256(open(sys.argv[1], "rb").read()).hexdigest()[:16]
data = b"\x11" * 40 + b"TVCHDR:" + h.encode() + b"\x00"
def rec(off, typ, d):
    b = bytes([len(d), off >> 8, off & 255, typ]) + d
    return ":" + (b + bytes([(-sum(b)) & 255])).hex().upper() + "\n"
out = rec(0, 4, b"\x60\x00")
for i in range(0, len(data), 16):
    out += rec(i, 0, data[i:i + 16])
open(sys.argv[2], "w").write(out + rec(0, 1, b""))
PY
}

good=$src/data/examples/default_gains.h
image_for "$good" "$work/good.hex"
image_for "$src/firmware/reference/tvc_gains.h" "$work/other.hex"
args=(-- --flights 4)

out=$(TVC_TUNE=$tool "$src/scripts/flash.sh" --dry-run --gains "$good" --image "$work/good.hex" "${args[@]}" 2>&1)
rc=$?
[[ $rc -eq 0 ]] || fail "a validated header and its image: exit $rc, expected 0: $out"
grep -q "^GO: 7 checks passed" <<<"$out" || fail "no GO line: $out"
grep -qx "flash: GO; dry run, would run: teensy_loader_cli --mcu=TEENSY41 -w -v $work/good.hex" <<<"$out" ||
  fail "no loader command line: $out"

out=$(TVC_TUNE=$tool "$src/scripts/flash.sh" --dry-run --gains "$good" --image "$work/other.hex" "${args[@]}" 2>&1)
rc=$?
[[ $rc -eq 3 ]] || fail "an image of another header: exit $rc, expected 3: $out"
grep -q "FAIL  image .*built from another header" <<<"$out" || fail "no image FAIL: $out"
grep -q "teensy_loader_cli" <<<"$out" && fail "a NO-GO printed the loader's command: $out"
grep -q "^flash: NO-GO" <<<"$out" || fail "no NO-GO line: $out"

forced=$src/data/examples/finless_F39T_reference.h
image_for "$forced" "$work/forced.hex"
out=$(TVC_TUNE=$tool "$src/scripts/flash.sh" --dry-run --gains "$forced" --image "$work/forced.hex" \
  -- --airframe "$src/data/airframes/finless_F39T.toml" --flights 2 2>&1)
rc=$?
[[ $rc -eq 3 ]] || fail "a forced header: exit $rc, expected 3: $out"
grep -q "FAIL  verdict .*written with --force" <<<"$out" || fail "no verdict FAIL: $out"
grep -q "fix: tvc-tune --airframe" <<<"$out" || fail "the NO-GO does not say what to run: $out"

# Bad input: a header that is not there, an unknown option.
TVC_TUNE=$tool "$src/scripts/flash.sh" --dry-run --gains "$work/none.h" >/dev/null 2>&1
[[ $? -eq 2 ]] || fail "a missing header did not exit 2"
TVC_TUNE=$tool "$src/scripts/flash.sh" --frobnicate >/dev/null 2>&1
[[ $? -eq 2 ]] || fail "an unknown option did not exit 2"
echo "flash_test: ok"
