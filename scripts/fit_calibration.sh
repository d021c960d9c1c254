#!/usr/bin/env bash
# Calibration study of `tvc-tune fit`: flies the default airframe in the SIL with a known C_d and
# v_e (20 % above and 8 % below the file's 0.45 and 1789.36 m/s), nominal world (no disturbances)
# with the scenario's sensor noise on, one flight per seed; fits each log twice (the full log,
# and altitude only with --no-axial-accel) from the file's values, and summarises: mean and max
# |error| of C_d and v_e in %, and the fraction of flights whose truth lies within 1 and 2 sigma
# of the fit (a normal posterior puts 68 % and 95 % there).
#
# Usage: scripts/fit_calibration.sh TVC_TUNE [FLIGHTS=50] [WORK_DIR=a temporary directory]
#          [GAINS_HEADER=the committed one]
# Seeds FIRST_SEED (environment, default 1) to FIRST_SEED + FLIGHTS - 1.
# Prints the summary table; the per-flight figures go to WORK_DIR/calibration.csv.
set -euo pipefail

tvc_tune=${1:?usage: fit_calibration.sh TVC_TUNE [FLIGHTS] [WORK_DIR] [GAINS_HEADER]}
flights=${2:-50}
work=${3:-$(mktemp -d)}
gains=()
if [[ -n "${4:-}" ]]; then gains=(--gains "$4"); fi
true_cd=0.54
true_ve=1646.21

mkdir -p "$work"
first=${FIRST_SEED:-1}
for seed in $(seq "$first" $((first + flights - 1))); do
  dir="$work/seed$seed"
  "$tvc_tune" sim "${gains[@]}" --nominal --seed "$seed" --stop apogee --set aero.cd=$true_cd \
    --set motor.exhaust_velocity_mps=$true_ve --out "$dir" --quiet
  "$tvc_tune" fit --log "$dir/flight.csv" --report "$dir/fit_full.json" --quiet
  "$tvc_tune" fit --log "$dir/flight.csv" --no-axial-accel --report "$dir/fit_altitude.json" \
    --quiet
done

/usr/bin/python3 - "$work" "$first" "$flights" "$true_cd" "$true_ve" <<'EOF'
import json, sys

work, first, flights = sys.argv[1], int(sys.argv[2]), int(sys.argv[3])
true_cd, true_ve = float(sys.argv[4]), float(sys.argv[5])
truth = {"cd": true_cd, "exhaust_velocity_mps": true_ve}
rows = []
for case in ("full", "altitude"):
    errs = {k: [] for k in truth}
    z = {k: [] for k in truth}
    times, iters = [], []
    for seed in range(first, first + flights):
        rep = json.load(open(f"{work}/seed{seed}/fit_{case}.json"))
        p = {q["name"]: q for q in rep["parameters"]}
        line = [case, str(seed)]
        for k, t in truth.items():
            e = p[k]["value"] - t
            errs[k].append(abs(e) / t * 100.0)
            z[k].append(abs(e) / p[k]["sigma"])
            line += [f"{p[k]['value']:.6g}", f"{p[k]['sigma']:.4g}"]
        times.append(rep["solve_time_s"])
        iters.append(rep["iterations"])
        rows.append(",".join(line + [f"{rep['solve_time_s']:.4f}"]))
    print(f"{case} log, {flights} flights, seeds {first}-{first + flights - 1} (fit time mean {sum(times) / len(times):.3f} s, "
          f"max {max(times):.3f} s; iterations mean {sum(iters) / len(iters):.0f})")
    for k in truth:
        n = len(z[k])
        within1 = sum(1 for v in z[k] if v <= 1.0) / n * 100.0
        within2 = sum(1 for v in z[k] if v <= 2.0) / n * 100.0
        print(f"  {k:<21} |error| mean {sum(errs[k]) / n:.3f} %  max {max(errs[k]):.3f} %  "
              f"within 1 sigma {within1:.0f} %  within 2 sigma {within2:.0f} %  "
              f"max |error|/sigma {max(z[k]):.2f}")
with open(f"{work}/calibration.csv", "w") as f:
    f.write("log,seed,cd,cd_sigma,ve_mps,ve_sigma_mps,solve_time_s\n")
    f.write("\n".join(rows) + "\n")
print(f"per-flight figures: {work}/calibration.csv")
EOF
