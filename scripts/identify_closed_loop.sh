#!/usr/bin/env bash
# The loop closed on an identified plant: a flight of the default airframe on a plant far from
# the default scenario (servo lag x1.6, IMU latency 25 ms as the mean read age, the gimbal's
# zero 0.3 deg on both axes; every other draw the default scenario's), `tvc-tune identify` on its
# log with --write-scenario, `tvc-tune --scenario` tuned on the identified scenario, and both
# headers (the committed one, tuned on the default scenario, and the retuned one) validated with
# `tvc-tune evaluate` on that plant, on the same flights.
#
# Usage: scripts/identify_closed_loop.sh TVC_TUNE [WORK_DIR=a temporary directory]
#          [FLIGHTS=500] [MAX_EVALS=200] [TRAINING_FLIGHTS=48]
# Prints the identified figures and the validation of both headers; the files stay in WORK_DIR.
set -euo pipefail

tvc_tune=${1:?usage: identify_closed_loop.sh TVC_TUNE [WORK_DIR] [FLIGHTS] [MAX_EVALS] [TRAINING]}
work=${2:-$(mktemp -d)}
flights=${3:-500}
evals=${4:-200}
training=${5:-48}
root=$(cd "$(dirname "$0")/.." && pwd)
mkdir -p "$work"

# The off-nominal plant: the default scenario with the servo's lag 1.6 times the airframe's, the
# IMU's latency 20 ms + [0, 10 ms] jitter (25 ms mean read age), the zero 0.3 deg.
plant=(--scenario-set "gimbal.time_constant=[0.6, 0.6]"
       --scenario-set "imu.latency_s=[0.020, 0.020]"
       --scenario-set "gimbal.zero_offset_deg=[0.3, 0.3]")
# (the scenario allows a spread or its _sigma form: the plant file drops the sigma form)
sed -e 's/^zero_offset_deg_sigma/# zero_offset_deg_sigma/' "$root/data/scenarios/default.toml" \
  > "$work/plant_base.toml"

"$tvc_tune" sim --scenario "$work/plant_base.toml" "${plant[@]}" --seed 7 --stop apogee \
  --out "$work/flight" --quiet
"$tvc_tune" identify --log "$work/flight/flight.csv" --report "$work/identify.json" \
  --write-scenario "$work/identified.toml"
/usr/bin/python3 - "$work" <<'EOF'
import json, sys
w = sys.argv[1]
hw = json.load(open(f"{w}/flight/report.json"))["hardware"]
p = {q["name"]: q for q in json.load(open(f"{w}/identify.json"))["parameters"]}
for k in ("servo_time_constant_s", "imu_latency_s", "gimbal_zero_x_deg", "gimbal_zero_y_deg"):
    print(f"  {k:<24} truth {hw[k]:.4g}  identified {p[k]['value']:.4g} +- {p[k]['sigma']:.2g}")
EOF

# Both headers tuned with the same budget: on the default scenario, and on the identified one.
"$tvc_tune" --max-evals "$evals" --flights "$training" --validation-flights 100 \
  --out "$work/default.h" --report "$work/tune_default.json" --force > "$work/tune_default.log" 2>&1
"$tvc_tune" --scenario "$work/identified.toml" --max-evals "$evals" --flights "$training" \
  --validation-flights 100 --out "$work/retuned.h" --report "$work/tune_identified.json" --force \
  > "$work/tune_identified.log" 2>&1

for h in default retuned; do
  "$tvc_tune" evaluate --gains "$work/$h.h" --scenario "$work/plant_base.toml" "${plant[@]}" \
    --flights "$flights" --seed 1000 --report "$work/eval_$h.json" > "$work/eval_$h.log" 2>&1
done
/usr/bin/python3 - "$work" "$flights" <<'EOF'
import json, sys
w, n = sys.argv[1], sys.argv[2]
print(f"validation on the off-nominal plant, {n} flights (seed 1000), both headers:")
print(f"{'header':<34} {'tilt RMS mean':>13} {'tilt p95':>9} {'tilt max mean':>13} "
      f"{'gimbal rate RMS':>15} {'saturated s':>11} {'failures':>8}")
for h, label in (("default", "tuned on the default scenario"),
                 ("retuned", "tuned on the identified scenario")):
    r = json.load(open(f"{w}/eval_{h}.json"))
    e = r["evaluation"]
    print(f"{label:<34} {e['tilt_rms_deg']['mean']:>11.3f} d {e['tilt_rms_deg']['p95']:>7.3f} d "
          f"{e['tilt_max_deg']['mean']:>11.3f} d {e['gimbal_rate_rms_dps']['mean']:>11.1f} dps "
          f"{e['gimbal_saturated_time_s']['mean']:>11.3f} {e['failures']:>8}")
    print(f"{'':<34} gains {r['gains']}")
EOF
