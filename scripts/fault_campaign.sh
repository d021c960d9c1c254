#!/usr/bin/env bash
# Fault-injection campaign: 10^4 SIL flights flown to landing, each of the 12 injectable fault
# kinds alone on 500 flights (evaluate --faults all) and the mixed scenario data/scenarios/
# faults.toml (each kind on about one flight in ten, several on some) on 4000 more, with the
# default airframe and gains. Prints both tables; the JSON reports go to OUT (default out/faults).
# Usage: scripts/fault_campaign.sh [OUT] [THREADS]     (about 6 minutes on 2 cores)
set -euo pipefail
here="$(cd "$(dirname "$0")/.." && pwd)"
out="${1:-out/faults}"
threads="${2:-2}"
tvc="${TVC_TUNE:-$here/build/tuner/tvc-tune}"
mkdir -p "$out"
"$tvc" evaluate --faults all --flights 6000 --seed 12 --threads "$threads" \
  --report "$out/alone.json"
"$tvc" evaluate --scenario "$here/data/scenarios/faults.toml" --flights 4000 --seed 13 \
  --threads "$threads" --report "$out/mixed.json"
