#!/usr/bin/env bash
# Calibration study of `tvc-tune identify`: flies the default airframe in the SIL under the
# default scenario (every hardware figure drawn per flight), one flight per seed; identifies each
# flight computer's log and checks the identified figures against the flight's drawn hardware
# (`sim --report`'s `hardware` object): mean and largest |error| per parameter, the fraction of
# flights whose truth lies within 1 and 2 sigma (a normal posterior: 68 % and 95 %), and the time
# per identification.
#
# Truths: servo_time_constant_s, servo_rate_dps (only the flights where it is identifiable),
# imu_latency_s (the mean read age), servo_play_deg (the servo's deadband plus the linkage's
# backlash) and each of the two (servo_deadband_deg, linkage_backlash_deg), gimbal_zero_x/y_deg,
# gyro_bias_x/y_radps (the IMU model's draw).
# The log cannot tell the gimbal's zero from the thrust line's misalignment (both tilt the thrust
# by a constant angle) nor from a lateral thrust offset (a constant moment under thrust): the
# zero's truth is the sum, the misalignment's and offset's equivalent gimbal angles (x: -m sin(az),
# y: m cos(az); the offset's over the 0.42 m moment arm) added to the drawn zero offset.
#
# Usage: scripts/identify_calibration.sh TVC_TUNE [FLIGHTS=50] [WORK_DIR=a temporary directory]
#          [SCENARIO=data/scenarios/default.toml]
# Seeds FIRST_SEED (environment, default 1) to FIRST_SEED + FLIGHTS - 1.
# Prints the summary table; the per-flight figures go to WORK_DIR/calibration.csv.
set -euo pipefail

tvc_tune=${1:?usage: identify_calibration.sh TVC_TUNE [FLIGHTS] [WORK_DIR] [SCENARIO]}
flights=${2:-50}
work=${3:-$(mktemp -d)}
scenario=()
if [[ -n "${4:-}" ]]; then scenario=(--scenario "$4"); fi

mkdir -p "$work"
first=${FIRST_SEED:-1}
for seed in $(seq "$first" $((first + flights - 1))); do
  dir="$work/seed$seed"
  "$tvc_tune" sim "${scenario[@]}" --seed "$seed" --stop apogee --out "$dir" --quiet
  "$tvc_tune" identify --log "$dir/flight.csv" --report "$dir/identify.json" --quiet
done

/usr/bin/python3 - "$work" "$first" "$flights" <<'EOF'
import json, math, re, sys

work, first, flights = sys.argv[1], int(sys.argv[2]), int(sys.argv[3])
ARM_M = 0.42  # the default airframe's pivot-to-CG arm in the burn, for the thrust offset

def truths(rep):
    hw = rep["hardware"]
    d = rep["disturbances"]
    m = re.search(r"misalignment ([-0-9.]+) deg at azimuth ([-0-9.]+) deg, offset ([-0-9.]+) mm "
                  r"at azimuth ([-0-9.]+) deg", d)
    ma, maz = float(m.group(1)), math.radians(float(m.group(2)))
    off, oaz = float(m.group(3)) * 1e-3, math.radians(float(m.group(4)))
    off_deg = math.degrees(off / ARM_M)
    return {
        "servo_time_constant_s": hw["servo_time_constant_s"],
        "servo_rate_dps": hw["servo_rate_dps"],
        "imu_latency_s": hw["imu_latency_s"],
        "servo_play_deg": hw["servo_deadband_deg"] + hw["servo_backlash_deg"],
        "servo_deadband_deg": hw["servo_deadband_deg"],
        "linkage_backlash_deg": hw["servo_backlash_deg"],
        "gyro_bias_x_radps": hw["gyro_bias_x_radps"],
        "gyro_bias_y_radps": hw["gyro_bias_y_radps"],
        "gimbal_zero_x_deg": hw["gimbal_zero_x_deg"] - ma * math.sin(maz) - off_deg * math.sin(oaz),
        "gimbal_zero_y_deg": hw["gimbal_zero_y_deg"] + ma * math.cos(maz) + off_deg * math.cos(oaz),
    }

names = ["servo_time_constant_s", "servo_rate_dps", "imu_latency_s", "servo_play_deg",
         "servo_deadband_deg", "linkage_backlash_deg", "gimbal_zero_x_deg", "gimbal_zero_y_deg",
         "gyro_bias_x_radps", "gyro_bias_y_radps"]
stats = {k: {"err": [], "z": [], "zi": [], "flagged": 0} for k in names}
scale, times, rows = [], [], []
for seed in range(first, first + flights):
    sim = json.load(open(f"{work}/seed{seed}/report.json"))
    rep = json.load(open(f"{work}/seed{seed}/identify.json"))
    p = {q["name"]: q for q in rep["parameters"]}
    t = truths(sim)
    line = [str(seed)]
    for k in names:
        e = p[k]["value"] - t[k]
        line += [f"{t[k]:.6g}", f"{p[k]['value']:.6g}", f"{p[k]['sigma']:.4g}",
                 str(int(p[k]["identifiable"]))]
        z = abs(e) / p[k]["sigma"] if p[k]["sigma"] > 0 else math.inf
        stats[k]["err"].append(abs(e))
        stats[k]["z"].append(z)
        if p[k]["identifiable"]:
            stats[k]["zi"].append(z)
        else:
            stats[k]["flagged"] += 1
    scale.append(p["control_effectiveness_scale"]["value"])
    times.append(rep["solve_time_s"])
    rows.append(",".join(line + [f"{scale[-1]:.4f}", f"{rep['solve_time_s']:.4f}"]))

with open(f"{work}/calibration.csv", "w") as f:
    head = ["seed"] + [f"{k}_{c}" for k in names for c in ("truth", "value", "sigma", "identifiable")]
    f.write(",".join(head + ["control_effectiveness_scale", "solve_time_s"]) + "\n")
    f.write("\n".join(rows) + "\n")

print(f"{flights} flights of the default scenario, seeds {first}-{first + flights - 1}; identify "
      f"time mean {sum(times) / len(times):.3f} s, max {max(times):.3f} s")
print("every flight (identifiable: the flights not flagged; the last column over those only)")
print(f"{'parameter':<24} {'identifiable':>12} {'mean |err|':>11} {'max |err|':>10} "
      f"{'in 1 sigma':>10} {'in 2 sigma':>10} {'(identifiable)':>14}")
for k in names:
    s = stats[k]
    n = len(s["z"])
    in1 = sum(z <= 1.0 for z in s["z"]) / n * 100.0
    in2 = sum(z <= 2.0 for z in s["z"]) / n * 100.0
    ni = len(s["zi"])
    in2i = f"{sum(z <= 2.0 for z in s['zi']) / ni * 100.0:.0f}%" if ni else "-"
    print(f"{k:<24} {ni:>6}/{flights:<5} {sum(s['err']) / n:>11.4g} {max(s['err']):>10.4g} "
          f"{in1:>9.0f}% {in2:>9.0f}% {in2i:>14}")
ms = sum(scale) / len(scale)
sd = math.sqrt(sum((x - ms) ** 2 for x in scale) / max(1, len(scale) - 1))
print(f"control_effectiveness_scale: mean {ms:.3f}, spread (sd) {sd:.3f} over the flights")
EOF
