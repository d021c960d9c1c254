#!/usr/bin/env python3
"""Plot a tuning run's trace (`tvc-tune --trace T.csv`).

Top: every evaluation's score (dots) and the best score so far (line) against the evaluation
number; a log y axis when the scores span more than a decade (a failed flight scores 60 deg, so
early, wild candidates dwarf the fine work near the optimum). Below: the path of each gain (Kp,
Ki, Kd, cutoff) through the search, coloured by score, with the best-so-far gains as a line.
"""

import argparse
import os
import sys

from plot_common import InputError, fmt, import_pyplot, read_table_to_plot, run, save_figure

GAINS = [
    ("kp_per_s2", "Kp [1/s²]"),
    ("ki_per_s3", "Ki [1/s³]"),
    ("kd_per_s", "Kd [1/s]"),
    ("cutoff_hz", "cutoff [Hz]"),
]


def parse_args():
    p = argparse.ArgumentParser(description="Plot the score and gains of a `tvc-tune --trace` file.")
    p.add_argument("trace", metavar="TRACE.csv", help="trace written by tvc-tune --trace")
    p.add_argument("-o", "--output", metavar="PNG",
                   help="figure to write (default: TRACE with .png)")
    p.add_argument("--linear", action="store_true", help="linear score axis even over decades")
    return p.parse_args()


def main():
    args = parse_args()
    import numpy as np
    from matplotlib.colors import LogNorm, Normalize

    columns = ["evaluation", "score", "best"] + [c for c, _ in GAINS]
    table, output = read_table_to_plot(args.trace, args.output, columns, "evaluations")
    n = table.floats("evaluation")
    score = table.floats("score")
    best = table.floats("best")
    ok = np.isfinite(score)
    if "margin_shortfall" in table.header:
        # Only candidates that meet the stability-margin limits (shortfall <= 0) can be the best.
        ok &= table.floats("margin_shortfall") <= 0.0
    if not ok.any():
        raise InputError(f"{args.trace}: no finite score of a candidate that meets the margins")

    # The best-so-far candidate, recomputed from the scores, so the gains' path can be drawn and
    # the trace's own 'best' column checked against it.
    masked = np.where(ok, score, np.inf)
    running = np.minimum.accumulate(masked)
    best_index = np.array([int(np.argmin(masked[: i + 1])) for i in range(len(masked))])
    mismatch = np.flatnonzero(np.isfinite(best) & (np.abs(best - running) > 1e-9 * np.abs(running)))
    if mismatch.size:
        sys.stderr.write(
            f"{args.trace}: warning: the 'best' column differs from the running minimum of "
            f"'score' at {mismatch.size} evaluation(s), first at evaluation {int(n[mismatch[0]])}\n")

    plt = import_pyplot()
    fig = plt.figure(figsize=(11, 9))
    grid = fig.add_gridspec(3, 2, height_ratios=[1.4, 1, 1])
    ax_score = fig.add_subplot(grid[0, :])
    finite_scores = score[ok]
    positive = finite_scores.min() > 0
    use_log = (not args.linear and positive
               and finite_scores.max() / finite_scores.min() > 10.0)
    norm = LogNorm(finite_scores.min(), finite_scores.max()) if positive else Normalize(
        finite_scores.min(), finite_scores.max())

    points = ax_score.scatter(n[ok], score[ok], c=score[ok], cmap="viridis_r", norm=norm, s=16,
                              zorder=3, label="evaluation score")
    ax_score.step(n, best, where="post", color="tab:red", lw=1.6, label="best so far (trace)")
    i_best = int(np.argmin(masked))
    ax_score.scatter([n[i_best]], [score[i_best]], marker="*", s=160, color="tab:red", zorder=4,
                     label=f"best: {fmt(score[i_best], 4)} deg at evaluation {int(n[i_best])}")
    if use_log:
        ax_score.set_yscale("log")
    ax_score.set_xlabel("evaluation")
    ax_score.set_ylabel("score [deg]")
    ax_score.grid(True, which="both", alpha=0.3)
    ax_score.legend(fontsize=8, loc="upper right")
    fig.colorbar(points, ax=ax_score, label="score [deg]", pad=0.01)

    for k, (column, title) in enumerate(GAINS):
        ax = fig.add_subplot(grid[1 + k // 2, k % 2], sharex=ax_score)
        values = table.floats(column)
        ax.scatter(n[ok], values[ok], c=score[ok], cmap="viridis_r", norm=norm, s=12, zorder=3)
        ax.step(n, values[best_index], where="post", color="tab:red", lw=1.3,
                label=f"best so far (final {fmt(values[i_best], 4)})")
        ax.scatter([n[0]], [values[0]], marker="s", s=40, facecolor="none", edgecolor="k",
                   zorder=4, label=f"start {fmt(values[0], 4)}")
        if values.min() > 0 and values.max() / values.min() > 20.0:
            ax.set_yscale("log")
        ax.set_ylabel(title)
        ax.set_xlabel("evaluation")
        ax.grid(True, which="both", alpha=0.3)
        ax.legend(fontsize=7.5, loc="best")

    fig.suptitle(f"{os.path.basename(args.trace)}: {len(table)} evaluations, score from "
                 f"{fmt(score[0], 4)} to {fmt(score[i_best], 4)} deg", fontsize=10)
    fig.tight_layout(rect=(0, 0, 1, 0.96))
    save_figure(fig, output)
    print(f"wrote {output}")


if __name__ == "__main__":
    sys.exit(run(main))
