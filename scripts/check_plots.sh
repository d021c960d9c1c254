#!/usr/bin/env bash
# Smoke test of the plotting scripts against a real tvc-tune: one simulated flight (plotted as a
# sim folder and as its flight log alone), the same flight with a tuned header (plot_compare.py),
# a fit's residuals (plot_fit.py), a small sensitivity ranking (plot_sensitivity.py), small
# Monte Carlo evaluations (control on and off; one flown to the ground for plot_landing.py,
# checked against its report), a tiny tuning run; then check
# that each PNG exists and is a PNG. Also checks that bad input gives exit status 2 and leaves no
# output file.
# Usage: scripts/check_plots.sh PATH/TO/tvc-tune   (PYTHON=... to choose the interpreter)
set -euo pipefail

if [[ $# -ne 1 || ! -x "$1" ]]; then
  echo "usage: $0 PATH/TO/tvc-tune (an executable)" >&2
  exit 2
fi
tool="$1"
scripts="$(cd "$(dirname "$0")" && pwd)"

# The scripts need matplotlib; a version-manager python3 first on PATH may lack it, so take the
# first interpreter that has it.
python="${PYTHON:-}"
if [[ -z "$python" ]]; then
  for candidate in python3 /usr/bin/python3; do
    if command -v "$candidate" >/dev/null 2>&1 &&
      "$candidate" -c "import matplotlib, numpy" >/dev/null 2>&1; then
      python="$candidate"
      break
    fi
  done
fi
if [[ -z "$python" ]]; then
  echo "$0: no python3 with matplotlib and numpy found (install python3-matplotlib)" >&2
  exit 1
fi

work="$(mktemp -d "${TMPDIR:-/tmp}/tvc-check-plots.XXXXXX")"
trap 'rm -rf "$work"' EXIT

run() {
  echo "+ $*"
  "$@" >"$work/last.log" 2>&1 || {
    cat "$work/last.log" >&2
    echo "$0: failed: $*" >&2
    exit 1
  }
}

run "$tool" sim --out "$work/sim"
run "$tool" evaluate --flights 8 --threads 1 --flights-csv "$work/on.csv" --report "$work/on.json"
run "$tool" evaluate --flights 8 --threads 1 --control off --flights-csv "$work/off.csv" \
  --report "$work/off.json"
run "$tool" evaluate --flights 8 --threads 1 --stop landing --flights-csv "$work/land.csv" \
  --report "$work/land.json"
# A tiny tuning run from the reference header may be refused on validation (exit 3); --force
# writes its header and trace all the same.
set +e
"$tool" --gains "$scripts/../firmware/reference/tvc_gains.h" --max-evals 12 --flights 4 \
  --validation-flights 4 --threads 1 --force --trace "$work/trace.csv" --report "$work/tune.json" \
  --out "$work/tuned.h" >"$work/last.log" 2>&1
rc=$?
set -e
if [[ $rc -ne 0 && $rc -ne 3 ]]; then
  cat "$work/last.log" >&2
  echo "$0: the tuning run failed ($rc)" >&2
  exit 1
fi
run "$tool" margins --report "$work/margins.json"
run "$tool" robustness --flights 4 --threads 1 --csv "$work/robustness.csv"
run "$tool" sensitivity --flights 200 --threads 1 --resamples 20 --csv "$work/sensitivity.csv"
run "$tool" sim --gains "$work/tuned.h" --out "$work/sim_tuned"
run "$tool" sim --nominal --stop apogee --set aero.cd=0.54 --out "$work/fit_sim"
run "$tool" fit --log "$work/fit_sim/flight.csv" --residuals "$work/residuals.csv"
mkdir "$work/log_only"
cp "$work/sim/flight.csv" "$work/log_only/"

run "$python" "$scripts/plot_flight.py" "$work/sim"
run "$python" "$scripts/plot_flight.py" "$work/sim" --ascent -o "$work/ascent.png"
run "$python" "$scripts/plot_flight.py" "$work/sim" --full -o "$work/full.png"
run "$python" "$scripts/plot_flight.py" "$work/sim/flight.csv" -o "$work/log.png"
run "$python" "$scripts/plot_flight.py" "$work/log_only"
run "$python" "$scripts/plot_compare.py" "$work/sim" "$work/sim_tuned" --labels "committed,tuned" \
  -o "$work/compare.png"
run "$python" "$scripts/plot_fit.py" "$work/residuals.csv"
run "$python" "$scripts/plot_montecarlo.py" "$work/on.csv" "$work/off.csv" --labels "on,off" \
  -o "$work/montecarlo.png"
run "$python" "$scripts/plot_montecarlo.py" "$work/on.csv" -o "$work/montecarlo_one.png"
run "$python" "$scripts/plot_montecarlo.py" "$work/land.csv" -o "$work/montecarlo_land.png"
run "$python" "$scripts/plot_landing.py" "$work/land.csv" --report "$work/land.json"
run "$python" "$scripts/plot_tuning.py" "$work/trace.csv" -o "$work/tuning.png"
run "$python" "$scripts/plot_margins.py" "$work/margins.json" -o "$work/margins.png"
run "$python" "$scripts/plot_robustness.py" "$work/robustness.csv" -o "$work/robustness.png"
run "$python" "$scripts/plot_sensitivity.py" "$work/sensitivity.csv" -o "$work/sensitivity.png"
run "$python" "$scripts/plot_sensitivity.py" "$work/sensitivity.csv" --against \
  "$work/sensitivity.csv" --labels "a,b" -o "$work/sensitivity_two.png"

status=0
for png in sim/flight.png ascent.png full.png log.png log_only/flight.png compare.png \
  residuals.png montecarlo.png montecarlo_one.png montecarlo_land.png land.png tuning.png \
  margins.png robustness.png sensitivity.png sensitivity_two.png; do
  if [[ ! -s "$work/$png" ]]; then
    echo "$0: $png missing or empty" >&2
    status=1
  elif [[ "$(head -c 8 "$work/$png" | od -An -tx1 | tr -d ' \n')" != "89504e470d0a1a0a" ]]; then
    echo "$0: $png is not a PNG" >&2
    status=1
  fi
done

# Bad input: exit status 2, a message, and no output file.
expect_bad() {
  local out="$1"
  shift
  set +e
  "$@" >"$work/bad.log" 2>&1
  local rc=$?
  set -e
  if [[ $rc -ne 2 || -e "$out" ]] || ! grep -q "error:" "$work/bad.log"; then
    echo "$0: expected exit 2, an error message and no $out from: $* (got $rc)" >&2
    cat "$work/bad.log" >&2
    status=1
  fi
}
expect_bad "$work/x.png" "$python" "$scripts/plot_tuning.py" "$work/no-such.csv" -o "$work/x.png"
cut -d, -f1,2 "$work/on.csv" >"$work/short.csv"
expect_bad "$work/y.png" "$python" "$scripts/plot_montecarlo.py" "$work/short.csv" -o "$work/y.png"
mkdir "$work/empty"
expect_bad "$work/empty/flight.png" "$python" "$scripts/plot_flight.py" "$work/empty"
# Flights to apogee have no landing; a report of another run does not match the CSV.
expect_bad "$work/z.png" "$python" "$scripts/plot_landing.py" "$work/on.csv" -o "$work/z.png"
expect_bad "$work/w.png" "$python" "$scripts/plot_landing.py" "$work/land.csv" \
  --report "$work/on.json" -o "$work/w.png"
# Two different flights are not a comparison of headers.
run "$tool" sim --seed 2 --out "$work/sim_seed2"
expect_bad "$work/v.png" "$python" "$scripts/plot_compare.py" "$work/sim" "$work/sim_seed2" \
  -o "$work/v.png"
expect_bad "$work/u.png" "$python" "$scripts/plot_fit.py" "$work/on.csv" -o "$work/u.png"
expect_bad "$work/t.png" "$python" "$scripts/plot_sensitivity.py" "$work/on.csv" -o "$work/t.png"

if [[ $status -eq 0 ]]; then
  echo "check_plots: all plots written and bad input rejected"
fi
exit $status
