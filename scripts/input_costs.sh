#!/usr/bin/env bash
# What each command costs on the largest input it accepts: wall time and peak memory (GNU time's
# maximum resident set size) of every command of docs/LIMITS.md's "What each command costs",
# printed as that table's rows. The inputs are made here, at their bounds (docs/LIMITS.md, "What an
# input may cost"): a 4 MiB airframe, scenario and gains header (comments), a 4 MiB motor file
# (its points), an .ork design of 9 900 components, a flight log at 64 MiB, the smallest physics
# step, and the flight counts the commands scale with.
# Usage: scripts/input_costs.sh [TOOL [PATTERN]]   (TOOL default build/tuner/tvc-tune; PATTERN: only
# the rows whose command matches it, an extended regular expression; all rows take about 5 minutes
# on 2 idle cores)
set -euo pipefail
cd "$(dirname "$0")/.."
tool=$(realpath "${1:-build/tuner/tvc-tune}")
only=${2:-}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

# Runs a command under GNU time; prints "| what | input | wall s | peak MB | exit |".
row() {
  local what=$1 input=$2
  shift 2
  [[ -z $only || $what =~ $only ]] || return 0
  local status=0
  /usr/bin/time -f '%e %M' -o "$work/time" "$@" >"$work/out" 2>"$work/err" || status=$?
  read -r wall kb < <(tail -n 1 "$work/time")  # after GNU time's "Command exited ..." line
  printf '| `%s` | %s | %s | %.0f | %s |\n' "$what" "$input" "$wall" "$((kb / 1024))" "$status"
  if ((status != 0 && status != 3)); then tail -3 "$work/err" >&2; fi
}

# A file padded to just under 4 MiB with comment lines (the bound is 4 MiB).
pad_to_4mib() {
  local file=$1 prefix=$2
  /usr/bin/python3 - "$file" "$prefix" <<'PY'
import sys
path, prefix = sys.argv[1], sys.argv[2]
text = open(path).read()
line = prefix + " " + "x" * 100 + "\n"
n = ((4 << 20) - 4096 - len(text)) // len(line)
open(path, "w").write(text + line * n)
PY
}

cp data/airframes/default.toml "$work/airframe.toml"
sed -i "s|file = \"../motors/|file = \"$PWD/data/motors/|" "$work/airframe.toml"
pad_to_4mib "$work/airframe.toml" "#"
cp data/scenarios/default.toml "$work/scenario.toml"
pad_to_4mib "$work/scenario.toml" "#"
cp firmware/generated/tvc_gains.h "$work/gains.h"
pad_to_4mib "$work/gains.h" "//"
# A motor of 4 MiB: 230 000 points of a 2 s burn.
/usr/bin/python3 - "$work/big.eng" <<'PY'
import math, sys
n, burn = 230000, 2.0
rows = ["; 230 000 points", "BIG 38 300 0 0.3 0.6 TEST"]
for i in range(1, n + 1):
    t = burn * i / n
    rows.append(f"{t:.7f} {0.0 if i == n else 60 + 5 * math.sin(50 * t):.4f}")
open(sys.argv[1], "w").write("\n".join(rows) + "\n")
PY
# OpenRocket's simple example with 9 900 mass components in its body tube (the bound is 10^4
# components).
/usr/bin/python3 - tests/data/openrocket/simple_model_rocket.ork "$work/wide.ork" <<'PY'
import re, sys, zipfile
xml = zipfile.ZipFile(sys.argv[1]).read("rocket.ork").decode()
xml = re.sub(r"<databranch.*?</databranch>", "", xml, flags=re.S)
part = ("<masscomponent><name>m</name><position type=\"top\">0.01</position>"
        "<mass>0.00001</mass><packedlength>0.001</packedlength>"
        "<packedradius>0.001</packedradius></masscomponent>")
at = xml.index("<bodytube>")
at = xml.index("<subcomponents>", at) + len("<subcomponents>")
xml = xml[:at] + part * 9900 + xml[at:]
with zipfile.ZipFile(sys.argv[2], "w", zipfile.ZIP_DEFLATED) as z:
    z.writestr("rocket.ork", xml)
PY
# The firmware's own log of a default flight, its first pad row repeated before launch up to just under
# 64 MiB (the bound): about an hour on the pad, then the flight (its times shifted).
"$tool" sim --nominal --stop landing --out "$work/flight" --quiet
/usr/bin/python3 - "$work/flight/flight.csv" "$work/long.csv" <<'PY'
import sys
lines = open(sys.argv[1]).read().splitlines(keepends=True)
first = next(i for i, l in enumerate(lines) if l[:1].isdigit())  # the first row, on the pad
row = lines[first].split(",")
n = ((64 << 20) - (1 << 20) - sum(map(len, lines))) // (len(lines[first]) + 6)  # times grow
pad = [",".join([f"{0.01 * k:.3f}"] + row[1:]) for k in range(n)]
later = []
for l in lines[first:]:
    if l[:1].isdigit():
        cells = l.split(",")
        cells[0] = f"{float(cells[0]) + 0.01 * n:.3f}"
        l = ",".join(cells)
    later.append(l)
open(sys.argv[2], "w").write("".join(lines[:first] + pad + later))
PY

echo "| command | largest accepted input | wall s | peak MB | exit |"
echo "|---|---|---|---|---|"
row "sim" "4 MiB airframe, scenario and gains header" \
  "$tool" sim --airframe "$work/airframe.toml" --scenario "$work/scenario.toml" \
  --gains "$work/gains.h" --out "$work/s1" --quiet
row "sim --step 1e-05 --stop landing" "the smallest physics step, a flight to landing" \
  "$tool" sim --step 1e-05 --stop landing --out "$work/s2" --quiet
row "sim --motor big.eng" "a 4 MiB motor file (230 000 points)" \
  "$tool" sim --motor "$work/big.eng" --out "$work/s3" --quiet
row "evaluate --motor big.eng --flights 20" "the same motor, 20 flights" \
  "$tool" evaluate --motor "$work/big.eng" --flights 20 --report "$work/e1.json"
row "evaluate --flights 100000" "10^5 flights of the default scenario" \
  "$tool" evaluate --flights 100000 --report "$work/e2.json"
row "import-ork" "a design of 9 900 components" \
  "$tool" import-ork "$work/wide.ork" --out "$work/wide.toml" --quiet
row "fit" "the firmware's log, $(($(stat -c %s "$work/long.csv") >> 20)) MiB ($(wc -l <"$work/long.csv") lines)" \
  "$tool" fit --log "$work/long.csv" --report "$work/fit.json"
row "margins" "4 MiB airframe and gains header" \
  "$tool" margins --airframe "$work/airframe.toml" --gains "$work/gains.h" --report "$work/m.json"
row "robustness --flights 200" "every row, 200 flights each" \
  "$tool" robustness --flights 200 --report "$work/r.json"
row "tvc-tune --objective tilt_rms" "the default budget (200 evaluations, 48 + 200 flights)" \
  "$tool" --objective tilt_rms --out "$work/tuned.h" --report "$work/t.json"
