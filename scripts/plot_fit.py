#!/usr/bin/env python3
"""Plot the residuals of a fit: `tvc-tune fit --log LOG --residuals RESIDUALS.csv`.

For each fitted channel (altitude, axial acceleration, vertical speed, as the CSV has them) two
panels against time: the logged samples and the fitted model, then the residual (model - logged)
with the band of +-1 and +-3 of the channel's sigma in the final solve. The legend gives the
residual RMS against that sigma: a residual that wanders outside the band over a stretch of the
flight is where the model does not describe the flight.
"""

import argparse
import os
import sys

from plot_common import InputError, fmt, import_pyplot, read_table_to_plot, run, save_figure

COLUMNS = ["time_s", "channel", "logged", "model", "residual", "sigma"]
CHANNELS = [
    ("altitude", "altitude [m]", "m"),
    ("axial_accel", "axial acceleration [m/s²]", "m/s²"),
    ("vertical_speed", "vertical speed [m/s]", "m/s"),
]


def parse_args():
    p = argparse.ArgumentParser(description="Residuals of `tvc-tune fit --residuals FILE`.")
    p.add_argument("csv", metavar="CSV", help="the residuals CSV of `tvc-tune fit --residuals`")
    p.add_argument("-o", "--output", metavar="PNG", help="figure to write (default: CSV with .png)")
    p.add_argument("--title", help="figure title (default: the CSV's name)")
    return p.parse_args()


def with_gaps(t, v):
    """The series with NaN where samples were skipped (e.g. the accelerometer's clipped rows), so
    the model's line is not drawn across them."""
    import numpy as np

    if t.size < 3:
        return t, v
    dt = np.diff(t)
    step = float(np.median(dt))
    cut = np.flatnonzero(dt > 2.5 * step)
    return np.insert(t, cut + 1, np.nan), np.insert(v, cut + 1, np.nan)


def main():
    args = parse_args()
    import numpy as np

    table, output = read_table_to_plot(args.csv, args.output, COLUMNS, "samples")
    channel = np.array(table.strings("channel"))
    known = {c for c, _, _ in CHANNELS}
    unknown = sorted(set(channel) - known)
    if unknown:
        raise InputError(f"{args.csv}: unknown channel(s) {', '.join(unknown)} "
                         f"(expected {', '.join(sorted(known))})")
    t, logged, model = table.floats("time_s"), table.floats("logged"), table.floats("model")
    residual, sigma = table.floats("residual"), table.floats("sigma")
    present = [c for c in CHANNELS if (channel == c[0]).any()]

    plt = import_pyplot()
    fig, axes = plt.subplots(2 * len(present), 1, sharex=True, figsize=(11, 3.4 * len(present) + 1),
                             gridspec_kw={"height_ratios": [1.3, 1] * len(present)})
    axes = np.atleast_1d(axes)
    for k, (name, ylabel, unit) in enumerate(present):
        m = channel == name
        ax_v, ax_r = axes[2 * k], axes[2 * k + 1]
        ax_v.plot(t[m], logged[m], ".", ms=1.8, color="tab:gray", label=f"logged ({m.sum()} samples)")
        ax_v.plot(*with_gaps(t[m], model[m]), color="tab:blue", lw=1.2, label="fitted model")
        ax_v.set_ylabel(ylabel)
        ax_v.legend(loc="lower right" if name == "altitude" else "upper right", fontsize=8)
        ax_v.grid(True, alpha=0.3)
        r, s = residual[m], sigma[m]
        rms = float(np.sqrt(np.mean(r[np.isfinite(r)] ** 2)))
        s_typ = float(np.median(s[np.isfinite(s)])) if np.isfinite(s).any() else float("nan")
        ax_r.fill_between(t[m], -3 * s, 3 * s, color="tab:orange", alpha=0.12, lw=0,
                          label="±3 sigma")
        ax_r.fill_between(t[m], -s, s, color="tab:orange", alpha=0.25, lw=0, label="±1 sigma")
        ax_r.plot(t[m], r, ".", ms=1.8, color="k", label="model - logged")
        ax_r.set_title(f"{name}: residual RMS {fmt(rms)} {unit}, sigma {fmt(s_typ)} {unit} "
                       f"(RMS/sigma {fmt(rms / s_typ if s_typ > 0 else float('nan'))})",
                       fontsize=9, loc="left")
        ax_r.axhline(0.0, color="tab:blue", lw=0.8)
        ax_r.set_ylabel(f"residual [{unit}]")
        ax_r.legend(loc="upper right", fontsize=7.5, ncol=3, framealpha=0.9)
        ax_r.grid(True, alpha=0.3)
        finite = r[np.isfinite(r)]
        if finite.size:  # the bulk of the residuals, not one outlier, sets the scale
            lim = max(4 * s_typ if np.isfinite(s_typ) else 0.0,
                      1.15 * float(np.percentile(np.abs(finite), 99.5)))
            if lim > 0:
                ax_r.set_ylim(-lim, lim)
    axes[-1].set_xlabel("time [s] (the log's clock)")
    title = args.title or os.path.basename(args.csv)
    fig.suptitle(f"fit residuals: {title}\nband: the channel's sigma in the final solve", fontsize=10)
    fig.tight_layout(rect=(0, 0, 1, 0.95))
    save_figure(fig, output)
    print(f"wrote {output}")


if __name__ == "__main__":
    sys.exit(run(main))
