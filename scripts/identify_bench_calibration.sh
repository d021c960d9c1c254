#!/usr/bin/env bash
# Calibration study of `tvc-tune identify` on bench logs: for each seed, `tvc-tune sim --bench
# step` runs the console's step sequence through the firmware with the default scenario's drawn
# gimbal and IMU (the IMU on the gimbal's ring, core bench_sil.hpp), `identify` fits the bench
# log, and the identified figures are checked against the drawn hardware (the report's
# `hardware`): mean and largest |error| per parameter, the fraction of truths within 1 and 2
# sigma, and the time per identification.
#
# Truths: servo_time_constant_s, servo_rate_dps (the servo horn's rate), imu_latency_s (the mean
# read age), servo_play_deg (deadband + backlash), linkage_gain_x/y, and gimbal_zero_x/y_deg
# against the drawn zero alone (the accelerometer also sees its bias and the IMU's mounting: the
# reason identify flags it).
#
# Usage: scripts/identify_bench_calibration.sh TVC_TUNE [RUNS=50] [WORK_DIR=a temporary directory]
# Prints the summary table; the per-run figures go to WORK_DIR/bench_calibration.csv.
set -euo pipefail

tvc_tune=${1:?usage: identify_bench_calibration.sh TVC_TUNE [RUNS] [WORK_DIR]}
runs=${2:-50}
work=${3:-$(mktemp -d)}
mkdir -p "$work"
for seed in $(seq 1 "$runs"); do
  dir="$work/seed$seed"
  "$tvc_tune" sim --bench step --seed "$seed" --out "$dir" --quiet
  "$tvc_tune" identify --log "$dir/bench.csv" --report "$dir/identify.json" --quiet
done

/usr/bin/python3 - "$work" "$runs" <<'PY'
import json, math, sys

work, runs = sys.argv[1], int(sys.argv[2])
names = ["servo_time_constant_s", "servo_rate_dps", "imu_latency_s", "servo_play_deg",
         "linkage_gain_x", "linkage_gain_y", "gimbal_zero_x_deg", "gimbal_zero_y_deg"]
scale = {"servo_time_constant_s": (1e3, "ms"), "imu_latency_s": (1e3, "ms"),
         "servo_rate_dps": (1, "deg/s"), "servo_play_deg": (1, "deg"),
         "linkage_gain_x": (1, ""), "linkage_gain_y": (1, ""),
         "gimbal_zero_x_deg": (1, "deg"), "gimbal_zero_y_deg": (1, "deg")}
stats = {k: {"err": [], "z": [], "ident": 0} for k in names}
times = []
with open(f"{work}/bench_calibration.csv", "w") as out:
    out.write("seed," + ",".join(f"{k}_truth,{k},{k}_sigma" for k in names) + "\n")
    for seed in range(1, runs + 1):
        hw = json.load(open(f"{work}/seed{seed}/report.json"))["hardware"]
        rep = json.load(open(f"{work}/seed{seed}/identify.json"))
        p = {q["name"]: q for q in rep["parameters"]}
        truth = dict(hw)
        truth["servo_play_deg"] = hw["servo_deadband_deg"] + hw["servo_backlash_deg"]
        cells = [str(seed)]
        for k in names:
            e = p[k]["value"] - truth[k]
            s = p[k]["sigma"]
            stats[k]["err"].append(abs(e))
            stats[k]["z"].append(abs(e) / s if s > 0 else math.inf)
            stats[k]["ident"] += int(p[k]["identifiable"])
            cells += [f"{truth[k]:.6g}", f"{p[k]['value']:.6g}", f"{s:.4g}"]
        out.write(",".join(cells) + "\n")
        times.append(rep["solve_time_s"])
print(f"{runs} bench logs (step), seeds 1-{runs}")
print("| parameter | flagged identifiable | mean / largest error | within 1 sigma | within 2 sigma |")
print("|---|---|---|---|---|")
for k in names:
    f, u = scale[k]
    s = stats[k]
    n = len(s["err"])
    w1 = 100.0 * sum(z <= 1 for z in s["z"]) / n
    w2 = 100.0 * sum(z <= 2 for z in s["z"]) / n
    print(f"| `{k}` | {s['ident']} / {n} | {f * sum(s['err']) / n:.3g} / {f * max(s['err']):.3g} {u} "
          f"| {w1:.0f} % | {w2:.0f} % |")
print(f"time per identification: mean {sum(times) / len(times):.3f} s, largest {max(times):.3f} s")
PY
