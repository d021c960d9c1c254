#!/usr/bin/env python3
"""Plot the per-flight figures of one or two `tvc-tune evaluate --flights-csv` runs.

Six panels of histograms, the runs overlaid on the same bins: tilt RMS and largest tilt over the
powered ascent, horizontal drift at apogee, gimbal rate RMS, apogee, and the landing distance
from the pad (flights to touchdown, `evaluate --stop landing`; empty for flights to apogee).
Failed flights (loss of control, non-finite state, missed or early pyro) are counted in the
legend and left out of the histograms, since their figures describe a flight that did not happen
as designed. The landing map over the pad is scripts/plot_landing.py.
"""

import argparse
import os
import sys

from plot_common import InputError, check_output_path, fmt, import_pyplot, read_csv, run, save_figure

PANELS = [
    ("tilt_rms_deg", "tilt RMS, powered ascent [deg]"),
    ("tilt_max_deg", "largest tilt, powered ascent [deg]"),
    ("drift_at_apogee_m", "horizontal drift at apogee [m]"),
    ("gimbal_rate_rms_dps", "gimbal rate RMS [deg/s]"),
    ("apogee_m", "apogee above the pad [m]"),
    ("landing_distance_m", "landing distance from the pad [m]"),
]
# Columns older flights CSVs (before the landing columns) do not have.
OPTIONAL = {"landing_distance_m"}
COLORS = ["tab:blue", "tab:orange"]
BINS = 30


def parse_args():
    p = argparse.ArgumentParser(
        description="Histograms of one or two `tvc-tune evaluate --flights-csv` files.")
    p.add_argument("csv", nargs="+", metavar="CSV", help="flights CSV (one or two files)")
    p.add_argument("--labels", metavar="A,B", help="legend labels, comma-separated (default: file names)")
    p.add_argument("-o", "--output", metavar="PNG",
                   help="figure to write (default: the first CSV with .png)")
    args = p.parse_args()
    if len(args.csv) > 2:
        p.error("at most two CSV files")
    return args


def main():
    args = parse_args()
    import numpy as np

    if args.labels is not None:
        labels = [s.strip() for s in args.labels.split(",")]
        if len(labels) != len(args.csv):
            raise InputError(f"--labels: {len(labels)} label(s) for {len(args.csv)} file(s)")
    else:
        labels = [os.path.splitext(os.path.basename(c))[0] for c in args.csv]
    output = args.output or os.path.splitext(args.csv[0])[0] + ".png"
    check_output_path(output)

    runs = []
    for path, label in zip(args.csv, labels):
        table = read_csv(path)
        table.require(["failed"] + [c for c, _ in PANELS if c not in OPTIONAL])
        if len(table) == 0:
            raise InputError(f"{path}: no flights (header only)")
        failed = table.floats("failed") != 0.0
        columns = {c: table.floats(c) if c in table.header else np.full(len(table), np.nan)
                   for c, _ in PANELS}
        runs.append((label, failed, columns))

    plt = import_pyplot()
    fig, axes = plt.subplots(3, 2, figsize=(11, 11))
    for ax, (column, title) in zip(axes.flat, PANELS):
        kept = [cols[column][~failed] for _, failed, cols in runs]
        kept = [v[np.isfinite(v)] for v in kept]
        pooled = np.concatenate(kept)
        if pooled.size == 0:
            note = ("no landings: flights to apogee\n(evaluate --stop landing flies to the ground)"
                    if column == "landing_distance_m" else "no successful flights")
            ax.text(0.5, 0.5, note, ha="center", va="center", transform=ax.transAxes)
            ax.set_xlabel(title)
            continue
        lo, hi = float(pooled.min()), float(pooled.max())
        if hi <= lo:
            lo, hi = lo - 0.5, hi + 0.5
        edges = np.linspace(lo, hi, BINS + 1)
        for k, ((label, failed, _), values) in enumerate(zip(runs, kept)):
            if values.size == 0:
                continue
            text = (f"{label}: mean {fmt(values.mean(), 4)}, "
                    f"p95 {fmt(np.percentile(values, 95), 4)}; "
                    f"failed {int(failed.sum())}/{failed.size}")
            ax.hist(values, bins=edges, color=COLORS[k], alpha=0.45, label=text)
            ax.hist(values, bins=edges, color=COLORS[k], histtype="step", lw=1.3)
            ax.axvline(np.median(values), color=COLORS[k], ls="--", lw=1.0)
        ax.set_xlabel(title)
        ax.set_ylabel("flights")
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize=7.5, loc="upper right")
    fig.suptitle("Monte Carlo flights: " + " vs ".join(
        f"{label} ({failed.size} flights)" for label, failed, _ in runs)
        + "\ndashed: median; failed flights counted in the legend, not in the bars", fontsize=10)
    fig.tight_layout(rect=(0, 0, 1, 0.95))
    save_figure(fig, output)
    print(f"wrote {output}")


if __name__ == "__main__":
    sys.exit(run(main))
