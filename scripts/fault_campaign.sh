#!/usr/bin/env bash
# Fault-injection campaign: 10500 SIL flights flown to landing, each of the 13 fault kinds alone
# on 500 flights (evaluate --faults all gives flight k the (k mod 13)-th kind, fc_reset included)
# and the mixed scenario data/scenarios/faults.toml (each kind but fc_reset on about one flight
# in ten, several on some) on 4000 more, with the default airframe and gains. Prints both
# tables; the JSON reports go to OUT (default out/faults).
# Usage: scripts/fault_campaign.sh [OUT] [THREADS]     (about 2 minutes on 2 cores)
set -euo pipefail
here="$(cd "$(dirname "$0")/.." && pwd)"
out="${1:-out/faults}"
threads="${2:-2}"
tvc="${TVC_TUNE:-$here/build/tuner/tvc-tune}"
mkdir -p "$out"
"$tvc" evaluate --faults all --flights 6500 --seed 12 --threads "$threads" \
  --report "$out/alone.json"
"$tvc" evaluate --scenario "$here/data/scenarios/faults.toml" --flights 4000 --seed 13 \
  --threads "$threads" --report "$out/mixed.json"
