#!/usr/bin/env python3
"""Plot a `tvc-tune sensitivity --csv S.csv` ranking.

One panel per figure (tilt RMS, gimbal saturation, landing distance): the inputs that explain the
largest first-order shares of the figure's variance, as horizontal bars with a +-1 sigma error
bar (the bootstrap's), largest on top. --top sets how many inputs each panel shows; a second
ranking (--against, e.g. the same scenario flown with another header) is drawn beside the first
for the inputs of the first's ranking.
"""

import argparse
import os

from plot_common import InputError, import_pyplot, read_csv, read_table_to_plot, run, save_figure

COLUMNS = ["figure", "rank", "input", "unit", "index", "sigma"]
TITLES = {
    "tilt_rms_deg": "tilt RMS (powered)",
    "gimbal_saturated_time_s": "gimbal saturated time",
    "landing_distance_m": "landing distance from the pad",
}


def parse_args():
    p = argparse.ArgumentParser(description="Bar chart of tvc-tune sensitivity rankings.")
    p.add_argument("csv", metavar="S.csv", help="written by tvc-tune sensitivity --csv")
    p.add_argument("--against", metavar="T.csv", help="a second ranking to draw beside the first")
    p.add_argument("--labels", metavar="A,B", default="S.csv,T.csv",
                   help="names of the two rankings with --against")
    p.add_argument("--top", type=int, default=8, help="inputs per figure (default 8)")
    p.add_argument("-o", "--output", metavar="PNG", help="figure (default: the CSV with .png)")
    return p.parse_args()


def rankings(table):
    """{figure: [(input, index, sigma), ...] in rank order}, figures in file order."""
    out = {}
    for f, i, s, e in zip(table.strings("figure"), table.strings("input"), table.floats("index"),
                          table.floats("sigma")):
        out.setdefault(f, []).append((i, s, e))
    return out


def main():
    args = parse_args()
    if args.top < 1:
        raise InputError(f"--top: expected at least 1, got {args.top}")
    table, output = read_table_to_plot(args.csv, args.output, COLUMNS, "rankings")
    first = rankings(table)
    second = None
    labels = [os.path.basename(args.csv), None]
    if args.against:
        other = read_csv(args.against)
        other.require(COLUMNS)
        second = rankings(other)
        labels = args.labels.split(",")
        if len(labels) != 2:
            raise InputError(f"--labels: expected two names separated by a comma, got "
                             f"{args.labels!r}")

    import numpy as np

    plt = import_pyplot()
    figures = list(first)
    fig, axes = plt.subplots(1, len(figures), figsize=(5.2 * len(figures), 0.42 * args.top + 1.8),
                             squeeze=False)
    for ax, name in zip(axes[0], figures):
        rows = first[name][: args.top]
        inputs = [r[0] for r in rows]
        y = np.arange(len(rows))[::-1]
        h = 0.38 if second else 0.7
        ax.barh(y + (h / 2 if second else 0.0), [100 * r[1] for r in rows], h,
                xerr=[100 * r[2] for r in rows], color="tab:blue", capsize=3, label=labels[0])
        if second:
            theirs = {r[0]: r for r in second.get(name, [])}
            ax.barh(y - h / 2, [100 * theirs[i][1] if i in theirs else np.nan for i in inputs], h,
                    xerr=[100 * theirs[i][2] if i in theirs else 0.0 for i in inputs],
                    color="tab:gray", capsize=3, label=labels[1])
        ax.set_yticks(y)
        ax.set_yticklabels(inputs, fontsize=8)
        ax.axvline(0.0, color="k", lw=0.6)
        ax.set_xlabel("first-order share of the variance [%]  (+-1 sigma)")
        ax.set_title(TITLES.get(name, name), fontsize=10)
        ax.grid(True, axis="x", alpha=0.3)
        if second:
            ax.legend(fontsize=8, loc="best")
    fig.suptitle(f"{os.path.basename(args.csv)}: which draw drives each figure", fontsize=10)
    fig.tight_layout()
    save_figure(fig, output)
    print(output)


if __name__ == "__main__":
    run(main)
