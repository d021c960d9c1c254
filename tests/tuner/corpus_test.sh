#!/usr/bin/env bash
# The tuning corpus (data/corpus.txt): every committed tuned header, flown as written on the
# airframe it was tuned for. Each must match its airframe and motor files (no header warning: a
# changed airframe file asks for `scripts/corpus_report.py --write` again), meet the airframe's
# margin limits at rail exit, max q and burnout, and lose none of 8 flights of the default
# scenario.
# Usage: corpus_test.sh TVC_TUNE_BINARY SOURCE_DIR
set -uo pipefail
tool=$1
src=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
failures=0
count=0
while read -r airframe header _; do
  case "$airframe" in '' | '#'*) continue ;; esac
  count=$((count + 1))
  name=$(basename "$airframe" .toml)
  a="$src/data/$airframe"
  h="$src/data/$header"
  "$tool" margins --airframe "$a" --gains "$h" --report "$work/$name.margins.json" \
    >"$work/$name.margins.txt" 2>&1 || { echo "FAIL: margins of $h: exit $?"; failures=$((failures + 1)); }
  "$tool" evaluate --airframe "$a" --gains "$h" --flights 8 --seed 77 \
    --report "$work/$name.evaluate.json" >"$work/$name.evaluate.txt" 2>&1 ||
    { echo "FAIL: evaluate $h: exit $?"; failures=$((failures + 1)); }
  /usr/bin/python3 - "$work" "$name" <<'PY' || { failures=$((failures + 1)); cat "$work/$name".*.txt; }
import json, os, sys
work, name = sys.argv[1], sys.argv[2]
ok = True
def check(cond, what):
    global ok
    if not cond:
        print(f"FAIL: {name}: {what}")
        ok = False
m = json.load(open(os.path.join(work, name + ".margins.json")))
check(m["meets_limits"] is True, "the committed header misses the margin limits")
e = json.load(open(os.path.join(work, name + ".evaluate.json")))
check(e["header_warnings"] == [], f"header warnings {e['header_warnings']}")
check(e["evaluation"]["flights"] == 8, f"{e['evaluation']['flights']} flights")
check(e["evaluation"]["failures"] == 0, f"{e['evaluation']['failures']} failures")
sys.exit(0 if ok else 1)
PY
done <"$src/data/corpus.txt"

# The plain tuning command on airframes no committed header was made for (small budgets): from the
# default rocket's tuned header, which misses the finless airframe's margins (a start that misses
# them is no bar to a feasible winner), and with no --gains at all (the start from the airframe's
# own figures). Both exit 0.
tune_small() {
  "$tool" --objective tilt_rms --flights 8 --validation-flights 16 --max-evals 40 --dry-run \
    --report "$work/tune.json" "$@" >"$work/tune.txt" 2>&1
}
tune_small --airframe "$src/data/airframes/finless_F39T.toml" \
  --gains "$src/data/examples/default_gains.h" ||
  { echo "FAIL: finless_F39T from the default's header: exit $?"; cat "$work/tune.txt"; failures=$((failures + 1)); }
tune_small --airframe "$src/data/airframes/small_29mm_G40W.toml" ||
  { echo "FAIL: small_29mm_G40W, plain: exit $?"; cat "$work/tune.txt"; failures=$((failures + 1)); }
grep -q '"start_from": "from the airframe' "$work/tune.json" ||
  { echo "FAIL: small_29mm_G40W, plain: the start is not from its own figures"; failures=$((failures + 1)); }

if ((count < 6)); then
  echo "FAIL: the corpus holds $count airframes, 6 or more expected"
  failures=$((failures + 1))
fi
if ((failures)); then
  echo "$failures failure(s)"
  exit 1
fi
echo "corpus_test: $count airframes, all checks passed"
