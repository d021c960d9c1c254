#!/usr/bin/env python3
"""Two gains headers on one flight: before and after a tuning run.

Takes the output folders of two `tvc-tune sim` runs of the same flight (same airframe, scenario,
--seed and --flight) with different --gains, e.g.

    build/tuner/tvc-tune sim --out out/before
    build/tuner/tvc-tune sim --gains out/tuned.h --out out/after
    /usr/bin/python3 scripts/plot_compare.py out/before out/after --labels before,after

and overlays them over the powered ascent and coast (launch to a little past the drogue): tilt
from the vertical, the gimbal's x and y angles (actual, with the gimbal's limits) and the
altitude. The legend gives each run's gains and its figures from report.json. The two folders
must describe the same flight: a different seed, flight index, airframe or scenario is an error.
"""

import argparse
import os
import sys

from plot_common import (InputError, check_output_path, fmt, import_pyplot, read_csv, read_json,
                         run, save_figure)
from plot_flight import CHUTE_STATES, PHASES, load_events, phases_from_events, shade_phases

COLORS = ["tab:blue", "tab:red"]
SAME = ["seed", "flight", "airframe", "scenario", "nominal"]


def parse_args():
    p = argparse.ArgumentParser(description="Two `tvc-tune sim` runs of one flight overlaid.")
    p.add_argument("dirs", nargs=2, metavar="DIR", help="output folders of `tvc-tune sim --out`")
    p.add_argument("--labels", metavar="A,B", help="legend labels (default: the folder names)")
    p.add_argument("-o", "--output", metavar="PNG",
                   help="figure to write (default: compare.png in the second folder)")
    p.add_argument("--full", action="store_true", help="the whole flight, not the ascent")
    return p.parse_args()


def load(path):
    import numpy as np

    if not os.path.isdir(path):
        raise InputError(f"{path}: no such folder")
    truth = read_csv(os.path.join(path, "truth.csv"))
    truth.require(["time_s", "z_m", "tilt_deg", "gimbal_x_rad", "gimbal_y_rad"])
    report_path = os.path.join(path, "report.json")
    report = read_json(report_path)
    events = load_events(report, report_path)
    if len(truth) < 2:
        raise InputError(f"{truth.path}: fewer than two rows")
    return {
        "path": path, "report": report, "events": events, "t": truth.floats("time_s"),
        "tilt": truth.floats("tilt_deg"), "z": truth.floats("z_m"),
        "gx": np.degrees(truth.floats("gimbal_x_rad")),
        "gy": np.degrees(truth.floats("gimbal_y_rad")),
    }


def describe(label, r):
    rep = r["report"]
    g = rep.get("gains", {})
    return (f"{label}: Kp {fmt(g.get('kp_per_s2', float('nan')))}, "
            f"Ki {fmt(g.get('ki_per_s3', float('nan')))}, Kd {fmt(g.get('kd_per_s', float('nan')))}, "
            f"cutoff {fmt(g.get('cutoff_hz', float('nan')))} Hz; tilt RMS "
            f"{fmt(rep.get('tilt_rms_deg', float('nan')))} deg, max "
            f"{fmt(rep.get('tilt_max_deg', float('nan')))} deg, gimbal rate RMS "
            f"{fmt(rep.get('gimbal_rate_rms_dps', float('nan')))} deg/s")


def main():
    args = parse_args()
    import numpy as np

    if args.labels is not None:
        labels = [s.strip() for s in args.labels.split(",")]
        if len(labels) != 2:
            raise InputError(f"--labels: {len(labels)} label(s) for 2 folders")
    else:
        labels = [os.path.basename(os.path.abspath(d)) for d in args.dirs]
    output = args.output or os.path.join(args.dirs[1], "compare.png")
    check_output_path(output)
    runs = [load(d) for d in args.dirs]
    for key in SAME:
        a, b = runs[0]["report"].get(key), runs[1]["report"].get(key)
        if a != b:
            raise InputError(f"{args.dirs[1]}/report.json: {key} {b!r} differs from "
                             f"{args.dirs[0]}/report.json's {a!r}: not the same flight")

    events = runs[0]["events"]
    t_end = max(float(r["t"][-1]) for r in runs)
    starts = [te for te, s in events if s in PHASES]
    t_lo = min(0.0, (min(starts) if starts else 0.0) - 1.0)
    chute = [te for r in runs for te, s in r["events"] if s in CHUTE_STATES]
    t_hi = t_end if args.full or not chute else min(t_end, max(chute) * 1.15 + 1.0)
    limit = runs[0]["report"].get("gimbal_limit_deg")

    plt = import_pyplot()
    fig, axes = plt.subplots(4, 1, sharex=True, figsize=(11, 10.5),
                             gridspec_kw={"height_ratios": [1.2, 1, 1, 0.9]})
    phases = phases_from_events(events, t_end)
    panels = [("tilt", "tilt [deg]"), ("gx", "gimbal x actual [deg]"),
              ("gy", "gimbal y actual [deg]"), ("z", "altitude AGL [m]")]
    for ax, (key, ylabel) in zip(axes, panels):
        shade_phases(ax, phases, t_lo, t_hi, labels=(ax is axes[0]))
        for k, (label, r) in enumerate(zip(labels, runs)):
            m = (r["t"] >= t_lo) & (r["t"] <= t_hi)
            ax.plot(r["t"][m], r[key][m], color=COLORS[k], lw=1.0,
                    label=describe(label, r) if key == "tilt" else label)
            for te, s in r["events"]:
                if s == "PYRO_DROGUE" and t_lo <= te <= t_hi:
                    ax.axvline(te, color=COLORS[k], lw=0.8, ls="-.", alpha=0.8)
        if key == "tilt" and chute:
            ax.axvspan(min(chute), t_hi, facecolor="none", edgecolor="0.55", hatch="//", lw=0)
            ax.text(min(chute), 0.5, "attitude frozen under\nthe parachute (model)  ",
                    transform=ax.get_xaxis_transform(), fontsize=7.5, color="0.3", ha="right",
                    va="center", bbox=dict(facecolor="white", edgecolor="0.7", alpha=0.85))
        if key in ("gx", "gy") and isinstance(limit, (int, float)):
            for sign in (1, -1):
                ax.axhline(sign * limit, color="k", lw=0.8, ls=(0, (6, 3)), alpha=0.6,
                           label=f"limit ±{limit:g} deg" if sign > 0 else None)
        ax.set_ylabel(ylabel)
        ax.grid(True, alpha=0.3)
        ax.legend(loc="upper left", fontsize=7.5)
    axes[-1].set_xlim(t_lo, t_hi)
    axes[-1].set_xlabel("time since start of simulation [s]  (dash-dot: drogue fired)")
    rep = runs[0]["report"]
    fig.suptitle(f"two headers on one flight: seed {rep.get('seed')}, flight {rep.get('flight')}, "
                 f"{'nominal' if rep.get('nominal') else 'scenario ' + os.path.basename(str(rep.get('scenario')))}"
                 "\nshaded: flight phases of the first run", fontsize=10)
    fig.tight_layout(rect=(0, 0, 1, 0.95))
    save_figure(fig, output)
    print(f"wrote {output}")


if __name__ == "__main__":
    sys.exit(run(main))
