#!/usr/bin/env python3
"""Landing-dispersion map over the pad from `tvc-tune evaluate --stop landing --flights-csv FILE`.

The landing points (x East, y North of the pad, metres) of the flights that landed, the pad at the
origin, the 1, 2 and 3-sigma ellipses of the points (the contours at Mahalanobis distance 1, 2, 3
of their mean and sample covariance, as `evaluate` reports them: for a normal distribution 39.3 %,
86.5 % and 98.9 % of the landings fall inside), the mean landing point and a circle through the
farthest landing. Failed flights are drawn as crosses (and kept in the statistics if they landed,
as `evaluate` does). With `--report` (the same run's `--report`), the script checks that its
ellipses are the report's and fails if they are not.
"""

import argparse
import math
import os
import sys

from plot_common import InputError, import_pyplot, read_table_to_plot, read_json, run, save_figure

COLUMNS = ["flight", "failed", "landing_x_m", "landing_y_m"]
ELLIPSE_COLORS = ["tab:red", "tab:orange", "goldenrod"]


def parse_args():
    p = argparse.ArgumentParser(description="Landing map of `tvc-tune evaluate --stop landing`.")
    p.add_argument("csv", metavar="CSV", help="flights CSV of `evaluate --stop landing --flights-csv`")
    p.add_argument("--report", metavar="JSON", help="the same run's --report, to check against")
    p.add_argument("-o", "--output", metavar="PNG", help="figure to write (default: CSV with .png)")
    p.add_argument("--title", help="figure title (default: the CSV's name)")
    return p.parse_args()


def dispersion(x, y):
    """Mean, one-sigma semi-axes, major axis azimuth (deg clockwise from North), inside shares."""
    import numpy as np

    n = x.size
    mx, my = float(x.mean()), float(y.mean())
    if n > 1:
        c = np.cov(np.vstack([x, y]), ddof=1)
    else:
        c = np.zeros((2, 2))
    sxx, syy, sxy = float(c[0, 0]), float(c[1, 1]), float(c[0, 1])
    mid, half = 0.5 * (sxx + syy), math.hypot(0.5 * (sxx - syy), sxy)
    major, minor = math.sqrt(mid + half), math.sqrt(max(mid - half, 0.0))
    from_east = 0.5 * math.atan2(2.0 * sxy, sxx - syy)
    azimuth = (90.0 - math.degrees(from_east)) % 180.0
    det = sxx * syy - sxy * sxy
    dx, dy = x - mx, y - my
    m2 = (syy * dx * dx - 2 * sxy * dx * dy + sxx * dy * dy) / det if det > 0 else np.zeros(n)
    inside = [float(np.mean(m2 <= k * k)) for k in (1, 2, 3)]
    return mx, my, major, minor, azimuth, inside


def check_report(path, n, mx, my, major, minor, azimuth):
    landing = read_json(path).get("evaluation", {}).get("landing")
    if not isinstance(landing, dict):
        raise InputError(f"{path}: no evaluation.landing (a run with --stop landing?)")
    ref = landing["ellipses"][0]

    def close(a, b, what):
        if not math.isclose(a, b, rel_tol=1e-6, abs_tol=1e-6):
            raise InputError(f"{path}: {what} {b} in the report, {a} from the CSV: not the same run")

    if landing.get("landed") != n:
        raise InputError(f"{path}: {landing.get('landed')} landed in the report, {n} in the CSV")
    close(mx, landing["mean"]["x_m"], "mean x")
    close(my, landing["mean"]["y_m"], "mean y")
    close(major, ref["semi_major_m"], "1-sigma semi-major axis")
    close(minor, ref["semi_minor_m"], "1-sigma semi-minor axis")
    if major - minor > 1e-6 * major:
        close(azimuth, ref["azimuth_deg"], "azimuth")


def main():
    args = parse_args()
    import numpy as np

    table, output = read_table_to_plot(args.csv, args.output, COLUMNS, "flights")
    x, y = table.floats("landing_x_m"), table.floats("landing_y_m")
    failed = table.floats("failed") != 0.0
    landed = np.isfinite(x) & np.isfinite(y)
    if not landed.any():
        raise InputError(f"{args.csv}: no flight landed (run evaluate with --stop landing)")
    xl, yl = x[landed], y[landed]
    mx, my, major, minor, azimuth, inside = dispersion(xl, yl)
    if args.report:
        check_report(args.report, int(landed.sum()), mx, my, major, minor, azimuth)
    distance = np.hypot(xl, yl)
    far = float(distance.max())

    plt = import_pyplot()
    from matplotlib.patches import Circle, Ellipse

    fig, ax = plt.subplots(figsize=(13, 8.6))
    ok = landed & ~failed
    ax.scatter(x[ok], y[ok], s=9, color="tab:blue", alpha=0.55, lw=0,
               label=f"landing points ({int(ok.sum())} flights)")
    if (landed & failed).any():
        ax.scatter(x[landed & failed], y[landed & failed], s=22, marker="x", color="k",
                   label=f"failed flights ({int((landed & failed).sum())})")
    angle_from_east = 90.0 - azimuth  # matplotlib: counter-clockwise from +x (East)
    normal = [1 - math.exp(-0.5 * k * k) for k in (1, 2, 3)]
    for k in (1, 2, 3):
        ax.add_patch(Ellipse((mx, my), 2 * k * major, 2 * k * minor, angle=angle_from_east,
                             fill=False, lw=1.6, color=ELLIPSE_COLORS[k - 1],
                             label=(f"{k}-sigma ellipse {k * major:.0f} x {k * minor:.0f} m: "
                                    f"{100 * inside[k - 1]:.1f} % inside "
                                    f"(normal {100 * normal[k - 1]:.1f} %)")))
    ax.add_patch(Circle((0, 0), far, fill=False, lw=1.0, ls="--", color="0.4",
                        label=f"farthest landing {far:.0f} m from the pad"))
    ax.plot([mx], [my], marker="+", ms=14, mew=2, color="tab:red", ls="none",
            label=f"mean landing point ({round(mx) + 0:+d} m E, {round(my) + 0:+d} m N)")
    ax.plot([0], [0], marker="^", ms=11, color="k", ls="none", label="pad")
    # Range rings every round distance, labelled on the North axis.
    step = 10 ** math.floor(math.log10(max(far, 1.0) / 2))
    step *= 5 if far / step > 20 else 2 if far / step > 8 else 1
    lim = max(far, 3 * major + math.hypot(mx, my)) * 1.12
    for r in np.arange(step, lim * 1.5, step):
        ax.add_patch(Circle((0, 0), r, fill=False, lw=0.5, color="0.85", zorder=0))
        if r < 0.97 * lim:
            ax.text(0, r, f"{r:.0f} m", fontsize=7, color="0.55", ha="center", va="bottom")
    ax.set_xlim(-lim, lim)
    ax.set_ylim(-lim, lim)
    ax.set_aspect("equal")
    ax.annotate("N", xy=(0.95, 0.95), xytext=(0.95, 0.86), xycoords="axes fraction",
                ha="center", fontsize=11, arrowprops=dict(arrowstyle="-|>", color="k"))
    ax.set_xlabel("East of the pad [m]")
    ax.set_ylabel("North of the pad [m]")
    ax.grid(True, alpha=0.25)
    ax.legend(loc="center left", bbox_to_anchor=(1.02, 0.5), fontsize=8.5, framealpha=0.9)
    title = args.title or os.path.basename(args.csv)
    ax.set_title(f"landing dispersion: {title}\n{int(landed.sum())} of {len(table)} flights landed; "
                 f"distance from the pad mean {distance.mean():.0f} m, "
                 f"p95 {np.percentile(distance, 95):.0f} m, max {far:.0f} m; "
                 f"major axis at {azimuth:.0f} deg", fontsize=9.5)
    # The square map on the left, the legend right of it.
    fig.subplots_adjust(left=0.07, right=0.64, bottom=0.07, top=0.91)
    save_figure(fig, output)
    print(f"wrote {output}")


if __name__ == "__main__":
    sys.exit(run(main))
