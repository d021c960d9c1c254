#!/usr/bin/env python3
"""Plot a `tvc-tune robustness --csv R.csv` table.

One pair of horizontal bars per plant change: the mean tilt RMS over the powered ascent of header
A and header B (the same flights), a tick at each one's 95th percentile, the failures written
beside the bar when there are any, and the relative difference of A against B at the right; a
row where A is more than 3 % worse than B (or fails more often) is marked in red.
"""

import argparse
import os

from plot_common import InputError, import_pyplot, read_table_to_plot, run, save_figure

COLUMNS = ["group", "change", "a_mean_deg", "a_p95_deg", "a_failures", "b_mean_deg", "b_p95_deg",
           "b_failures", "difference_percent"]


def parse_args():
    p = argparse.ArgumentParser(description="Bar chart of a tvc-tune robustness table.")
    p.add_argument("csv", metavar="R.csv", help="written by tvc-tune robustness --csv")
    p.add_argument("--labels", metavar="A,B", default="A (--gains),B (--against)",
                   help="names of the two headers (default: 'A (--gains),B (--against)')")
    p.add_argument("-o", "--output", metavar="PNG", help="figure (default: the CSV with .png)")
    return p.parse_args()


def main():
    args = parse_args()
    labels = args.labels.split(",")
    if len(labels) != 2:
        raise InputError(f"--labels: expected two names separated by a comma, got {args.labels!r}")
    table, output = read_table_to_plot(args.csv, args.output, COLUMNS, "rows")

    import numpy as np

    names = [f"{g}: {c}" for g, c in zip(table.strings("group"), table.strings("change"))]
    a, b = table.floats("a_mean_deg"), table.floats("b_mean_deg")
    a95, b95 = table.floats("a_p95_deg"), table.floats("b_p95_deg")
    af, bf = table.floats("a_failures"), table.floats("b_failures")
    diff = table.floats("difference_percent")

    plt = import_pyplot()
    n = len(names)
    fig, ax = plt.subplots(figsize=(10, 0.45 * n + 1.8))
    y = np.arange(n)[::-1]
    h = 0.38
    ax.barh(y + h / 2, a, h, color="tab:blue", label=f"{labels[0]}: mean")
    ax.barh(y - h / 2, b, h, color="tab:gray", label=f"{labels[1]}: mean")
    ax.plot(a95, y + h / 2, "|", color="navy", ms=10, mew=2, label="95th percentile")
    ax.plot(b95, y - h / 2, "|", color="k", ms=10, mew=2)
    right = 1.08 * np.nanmax(np.concatenate([a95, b95]))
    for k in range(n):
        if af[k] > 0:
            ax.text(a95[k], y[k] + h / 2, f"  {int(af[k])} failed", va="center", fontsize=7,
                    color="tab:red")
        if bf[k] > 0:
            ax.text(b95[k], y[k] - h / 2, f"  {int(bf[k])} failed", va="center", fontsize=7,
                    color="tab:red")
        worse = diff[k] > 3.0 or af[k] > bf[k]
        ax.text(right, y[k], f"{diff[k]:+.1f} %", va="center", fontsize=8,
                color="tab:red" if worse else "k")
    ax.set_yticks(y)
    ax.set_yticklabels(names, fontsize=8)
    ax.set_xlim(0, right * 1.12)
    ax.set_xlabel("tilt RMS over the powered ascent [deg]  (right: A against B)")
    ax.grid(True, axis="x", alpha=0.3)
    ax.legend(fontsize=8, loc="lower right")
    ax.set_title(f"{os.path.basename(args.csv)}: one plant change at a time, same flights")
    fig.tight_layout()
    save_figure(fig, output)
    print(output)


if __name__ == "__main__":
    run(main)
