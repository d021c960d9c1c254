#!/usr/bin/env bash
# The committed finless example (docs/EXAMPLES.md): its tuned header and its start header, each
# flown as written on the airframe they were generated for. The tuned header must meet the
# airframe's margin limits at rail exit, max q and burnout and lose no flight; both headers must
# match the airframe and motor files (no header warning: a changed airframe file means the example
# must be tuned again with the command of docs/EXAMPLES.md).
# Usage: finless_example_test.sh TVC_TUNE_BINARY SOURCE_DIR
set -uo pipefail
tool=$1
src=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
failures=0
fail() { echo "FAIL: $*"; failures=$((failures + 1)); }

airframe="$src/data/airframes/finless_F39T.toml"
tuned="$src/data/examples/finless_F39T_gains.h"
start="$src/data/examples/finless_F39T_reference.h"

"$tool" margins --airframe "$airframe" --gains "$tuned" --report "$work/margins.json" \
  >"$work/margins.txt" || fail "margins of $tuned: exit $?"
for h in tuned start; do
  "$tool" evaluate --airframe "$airframe" --gains "${!h}" --flights 16 --seed 77 \
    --report "$work/$h.json" >"$work/$h.txt" 2>&1 || fail "evaluate $h: exit $?"
done

/usr/bin/python3 - "$work" <<'PY' || fail "report checks"
import json, os, sys
work = sys.argv[1]
ok = True
def check(cond, what):
    global ok
    if not cond:
        print("FAIL:", what)
        ok = False
m = json.load(open(os.path.join(work, "margins.json")))
check(m["meets_limits"] is True, "tuned header misses the margin limits")
names = [c["name"] for c in m["conditions"]]
check(names == ["rail_exit", "max_q", "burnout"], f"conditions {names}")
for c in m["conditions"]:
    if c["name"] != "rail_exit":
        check(c["aero_stiffness_per_s2"] < 0.0, f"{c['name']}: the finless airframe is not unstable")
for h in ("tuned", "start"):
    r = json.load(open(os.path.join(work, h + ".json")))
    check(r["header_warnings"] == [], f"{h}: header warnings {r['header_warnings']}")
    check(r["evaluation"]["flights"] == 16, f"{h}: {r['evaluation']['flights']} flights")
    check(r["evaluation"]["failures"] == 0, f"{h}: {r['evaluation']['failures']} failures")
t = json.load(open(os.path.join(work, "tuned.json")))
check(t["margins"]["meets_limits"] is True, "evaluate: tuned header misses the margin limits")
sys.exit(0 if ok else 1)
PY

if ((failures)); then
  cat "$work"/*.txt
  echo "$failures failure(s)"
  exit 1
fi
echo "finless_example_test: all checks passed"
