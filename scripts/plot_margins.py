#!/usr/bin/env python3
"""Plot the stability margins of a `tvc-tune margins --report M.json` file.

Four panels, one colour per flight condition (rail exit, max dynamic pressure, burnout): the open
loop's Bode magnitude and phase (broken at the gimbal command, the discrete loop at the control
rate up to its Nyquist frequency) with the gain crossover, the phase margin and the gain margin
marked; the Nichols chart (gain against phase) with the -1 point; and the closed loop's tilt after
a unit step of the tilt reference, the condition frozen.
"""

import argparse
import math
import os

from plot_common import InputError, check_output_path, fmt, import_pyplot, read_json, run, save_figure

COLORS = ["tab:blue", "tab:orange", "tab:green", "tab:red"]


def parse_args():
    p = argparse.ArgumentParser(description="Bode, Nichols and step response of a margins report.")
    p.add_argument("report", metavar="M.json", help="written by tvc-tune margins --report")
    p.add_argument("-o", "--output", metavar="PNG",
                   help="figure to write (default: the report with .png)")
    return p.parse_args()


def field(obj, key, where):
    if not isinstance(obj, dict) or key not in obj:
        raise InputError(f"{where}: missing '{key}'")
    return obj[key]


def main():
    args = parse_args()
    output = args.output or os.path.splitext(args.report)[0] + ".png"
    check_output_path(output)
    report = read_json(args.report)
    if field(report, "command", args.report) != "margins":
        raise InputError(f"{args.report}: not a margins report (command {report.get('command')!r})")
    conditions = field(report, "conditions", args.report)
    responses = field(report, "responses", args.report)
    if not conditions or len(conditions) != len(responses):
        raise InputError(f"{args.report}: conditions and responses do not match")

    import numpy as np

    plt = import_pyplot()
    fig, axes = plt.subplots(2, 2, figsize=(12, 8.5))
    ax_mag, ax_nic = axes[0]
    ax_ph, ax_step = axes[1]
    for k, (cond, resp) in enumerate(zip(conditions, responses)):
        where = f"{args.report}: responses[{k}]"
        c = COLORS[k % len(COLORS)]
        f = np.asarray(field(resp, "frequency_hz", where), float)
        mag = np.asarray(field(resp, "magnitude_db", where), float)
        ph = np.asarray(field(resp, "phase_deg", where), float)
        if not (len(f) == len(mag) == len(ph)) or len(f) < 2:
            raise InputError(f"{where}: frequency, magnitude and phase differ in length")
        # The phase is unwrapped from the lowest frequency; shift it so the crossover's phase lies
        # in (-360, 0], where the margin is read against -180.
        gm = cond.get("gain_margin_db")
        pm = cond.get("phase_margin_deg")
        dm = cond.get("delay_margin_ms")
        fc = cond.get("crossover_hz")
        fp = cond.get("phase_crossover_hz")
        if fc:
            ph_c = float(np.interp(math.log(fc), np.log(f), ph))
            shift = -360.0 * math.floor((ph_c + 360.0) / 360.0) if ph_c > 0 or ph_c <= -360 else 0.0
            ph = ph + shift
        label = (f"{cond['name']} (t {cond['t_s']:.2f} s, V {cond['speed_mps']:.0f} m/s): GM "
                 f"+{fmt(gm)}/-{fmt(cond.get('gain_margin_low_db'))} dB, PM {fmt(pm)} deg, "
                 f"DM {fmt(dm)} ms")
        ax_mag.semilogx(f, mag, color=c, lw=1.4, label=label)
        ax_ph.semilogx(f, ph, color=c, lw=1.4)
        ax_nic.plot(ph, mag, color=c, lw=1.4)
        if fc:
            ax_mag.plot([fc], [0.0], "o", color=c)
            ph_c = float(np.interp(math.log(fc), np.log(f), ph))
            ax_ph.annotate("", xy=(fc, ph_c), xytext=(fc, -180.0),
                           arrowprops=dict(arrowstyle="<->", color=c, lw=1.2))
            ax_ph.text(fc * 1.08, -230.0 - 25.0 * k, f"PM {fmt(pm)} deg at {fmt(fc)} Hz", color=c,
                       fontsize=8)
        if fp and gm is not None and math.isfinite(gm):
            ax_mag.annotate("", xy=(fp, 0.0), xytext=(fp, -gm),
                            arrowprops=dict(arrowstyle="<->", color=c, lw=1.2))
            ax_mag.text(fp * 1.08, -12.0 - 5.0 * k, f"GM {fmt(gm)} dB at {fmt(fp)} Hz", color=c,
                        fontsize=8)
        t = np.asarray(field(resp, "step_t_s", where), float)
        y = np.asarray(field(resp, "step_tilt", where), float)
        ax_step.plot(t, y, color=c, lw=1.4, label=cond["name"])

    nyquist = 0.5 * report["timing"]["control_rate_hz"]
    for ax in (ax_mag, ax_ph):
        ax.axvline(nyquist, color="0.5", lw=0.8, ls=":")
        ax.grid(True, which="both", alpha=0.3)
    ax_mag.axhline(0.0, color="k", lw=0.8)
    ax_mag.set_ylabel("|L| [dB]")
    ax_mag.set_ylim(-40, 60)
    ax_mag.set_title("open loop L(e^{jwT}), broken at the gimbal command")
    ax_mag.legend(fontsize=7, loc="upper right")
    ax_ph.axhline(-180.0, color="k", lw=0.8)
    ax_ph.set_ylabel("phase [deg]")
    ax_ph.set_xlabel("frequency [Hz] (dotted: Nyquist)")
    ax_ph.set_ylim(-450, 0)
    ax_nic.plot([-180.0], [0.0], "k+", ms=12, mew=2)
    ax_nic.set_xlim(-360, 0)
    ax_nic.set_ylim(-30, 40)
    ax_nic.set_xlabel("phase [deg]")
    ax_nic.set_ylabel("|L| [dB]")
    ax_nic.set_title("Nichols chart (+: the critical point -1)")
    ax_nic.grid(True, alpha=0.3)
    ax_step.axhline(1.0, color="k", lw=0.8)
    ax_step.set_xlabel("time [s]")
    ax_step.set_ylabel("tilt / reference step")
    ax_step.set_title("closed-loop tilt, unit step of the reference (condition frozen)")
    ax_step.legend(fontsize=8)
    ax_step.grid(True, alpha=0.3)
    g = report["gains"]
    verdict = "met" if report.get("meets_limits") else "NOT met"
    fig.suptitle(f"{os.path.basename(report.get('gains_header', '?'))}: Kp {fmt(g['kp_per_s2'])}, "
                 f"Ki {fmt(g['ki_per_s3'])}, Kd {fmt(g['kd_per_s'])}, cutoff "
                 f"{fmt(g['cutoff_hz'])} Hz; margin limits {verdict}")
    fig.tight_layout()
    save_figure(fig, output)
    print(output)


if __name__ == "__main__":
    run(main)
