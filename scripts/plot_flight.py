#!/usr/bin/env python3
"""Plot one flight: a `tvc-tune sim --out DIR` folder, or a logged flight alone.

PATH is one of
  - the output folder of `tvc-tune sim --out DIR` (truth.csv, flight.csv, report.json): the
    simulated truth solid, what the firmware logged (flight.csv) dashed;
  - a flight log alone: the firmware's SD-card log (flight.csv, "# tvc-flight-log 1"), a folder
    holding only that file, or an AltOS CSV export (TeleMetrum, TeleMega, EasyMega);
    the panels show what the log has.

Ascent first: by default the stacked panels (tilt from the vertical, gimbal x and y with the
gimbal's limits, roll rate about the rocket's axis, thrust, altitude) show launch to a little past the drogue, and a last panel shows
the altitude over the whole flight with the shown window marked. `--full` stretches every panel
over the whole flight, `--tmax S` shows up to S seconds. The flight phases (powered, coast, drogue,
main) are shaded on every panel and the state changes and pyro firings are lines. In a simulated
flight the attitude is frozen under the parachutes (the descent is modelled translational only):
that part of the tilt panel is hatched and the frozen tilt drawn grey.

Time base: truth.csv and report.json count from the start of the simulated flight; the flight
log counts from the firmware's boot, which includes its time on the pad. The log is shifted onto
the truth time by matching the first state change of report.json with the log's state column. A
log alone keeps its own clock (an AltOS log: seconds from launch).
"""

import argparse
import math
import os
import re
import sys

from plot_common import (InputError, check_output_path, import_pyplot, read_csv, read_json, run,
                         save_figure)

TRUTH_COLUMNS = [
    "time_s", "z_m", "thrust_n", "tilt_deg", "gimbal_cmd_x_rad", "gimbal_cmd_y_rad",
    "gimbal_x_rad", "gimbal_y_rad",
]
LOG_COLUMNS = ["time_s", "state", "altitude_agl_m", "thrust_n"]
LOG_VERSION = "# tvc-flight-log 1"
ALTOS_COLUMNS = ["time", "state_name", "height"]
# Width of one 7.5 pt character as a fraction of the panel width (11 in figure, ~9.5 in panel).
LABEL_CHAR_WIDTH = 7.5 * 0.6 / 72.0 / 9.5

# Phases by the state that starts them (the firmware's names and AltOS's), with their shading.
PHASES = {
    "ASCENT": ("powered", "tab:orange"), "boost": ("powered", "tab:orange"),
    "CRUISE": ("coast", "tab:blue"), "fast": ("coast", "tab:blue"), "coast": ("coast", "tab:blue"),
    "DROGUE": ("drogue", "tab:green"), "drogue": ("drogue", "tab:green"),
    "MAIN": ("main", "tab:purple"), "main": ("main", "tab:purple"),
}
ENDS = {"GROUND", "landed", "INITIAL", "pad", "idle"}
CHUTE_STATES = ("DROGUE", "drogue")


def parse_args():
    p = argparse.ArgumentParser(
        description="Plot tilt, gimbal, thrust and altitude of one flight, ascent first.")
    p.add_argument("path", metavar="PATH",
                   help="`tvc-tune sim --out` folder, or a flight log (flight.csv, AltOS CSV)")
    p.add_argument("-o", "--output", metavar="PNG",
                   help="figure to write (default: flight.png in the folder, or LOG.png)")
    window = p.add_mutually_exclusive_group()
    window.add_argument("--ascent", action="store_true",
                        help="launch to a little past the drogue, and the whole flight's altitude "
                             "below (the default)")
    window.add_argument("--full", action="store_true", help="every panel over the whole flight")
    window.add_argument("--tmax", type=float, metavar="S", help="show up to S seconds")
    p.add_argument("--gimbal-limit-deg", type=float, metavar="D",
                   help="gimbal limit to draw (default: the sim report's, or for a log alone "
                        "kMaxGimbal_deg of --gains)")
    p.add_argument("--gains", metavar="HEADER",
                   help="header whose kMaxGimbal_deg is the log's gimbal limit (default: the "
                        "repository's firmware/generated/tvc_gains.h, if present)")
    p.add_argument("--title", help="figure title (default: the folder or file name)")
    return p.parse_args()


def load_events(report, path):
    events = report.get("events")
    if not isinstance(events, list):
        raise InputError(f"{path}: missing key 'events' (a list of {{state, t_s, altitude_m}})")
    out = []
    for i, e in enumerate(events):
        if not isinstance(e, dict) or "state" not in e or "t_s" not in e:
            raise InputError(f"{path}: events[{i}]: needs keys 'state' and 't_s'")
        try:
            out.append((float(e["t_s"]), str(e["state"])))
        except (TypeError, ValueError):
            raise InputError(f"{path}: events[{i}].t_s: not a number: {e['t_s']!r}") from None
    return out


def log_time_offset(log_t, log_state, events):
    """Seconds to subtract from the log's time so that its first state change meets report.json."""
    for t_event, state in events:
        for t, s in zip(log_t, log_state):
            if s == state:
                return t - t_event
    return 0.0


def state_changes(t, states):
    """(time, state) at every change of a state column, and the first row's state when it is a
    flight phase (an AltOS log starts in boost)."""
    out = [(float(t[0]), states[0])] if states and states[0] in PHASES else []
    for k in range(1, len(states)):
        if states[k] != states[k - 1]:
            out.append((float(t[k]), states[k]))
    return out


def phases_from_events(events, t_end):
    """[(t0, t1, name, color)] from the state changes (pyro events ignored)."""
    changes = [(te, s) for te, s in sorted(events) if not s.startswith("PYRO")]
    out = []
    for k, (te, s) in enumerate(changes):
        if s not in PHASES:
            continue
        t1 = changes[k + 1][0] if k + 1 < len(changes) else t_end
        name, color = PHASES[s]
        if out and out[-1][2] == name:  # AltOS: "fast" then "coast" are one coast
            out[-1] = (out[-1][0], t1, name, color)
        else:
            out.append((te, t1, name, color))
    return out


def tilt_from_quaternion(qw, qx, qy, qz):
    """Angle between the body z axis and the vertical of q_WB, degrees."""
    import numpy as np

    norm = qw * qw + qx * qx + qy * qy + qz * qz
    cos_tilt = 1.0 - 2.0 * (qx * qx + qy * qy) / np.where(norm > 0, norm, 1.0)
    return np.degrees(np.arccos(np.clip(cos_tilt, -1.0, 1.0)))


def header_gimbal_limit(path):
    try:
        with open(path) as f:
            m = re.search(r"kMaxGimbal_deg\s*=\s*([-+0-9.eE]+)\s*;", f.read())
    except OSError:
        return None
    return float(m.group(1)) if m else None


def is_altos(path):
    try:
        with open(path, newline="") as f:
            first = f.readline()
    except (OSError, UnicodeDecodeError):
        return False
    return first.startswith("#version") or (first.startswith("#") and "state_name" in first)


def read_altos(path):
    """An AltOS CSV export as a Table (the '#' of the header dropped, duplicate names kept first)."""
    import csv

    from plot_common import Table

    with open(path, newline="") as f:
        lines = f.read().splitlines()
    if not lines:
        raise InputError(f"{path}:1: empty file")
    header = [h.strip() for h in next(csv.reader([lines[0].lstrip("#")]))]
    rows = []
    for k, row in enumerate(csv.reader(lines[1:])):
        if not row:
            continue
        if len(row) != len(header):
            raise InputError(f"{path}:{k + 2}: {len(row)} fields, the header has {len(header)}")
        rows.append([c.strip() for c in row])
    table = Table(path, header, rows, 2)
    table.require(ALTOS_COLUMNS)
    return table


class Flight:
    """The series a flight plot draws; None where the input does not have them."""

    def __init__(self):
        self.title = ""
        self.time_label = ""
        self.t_end = 0.0
        self.events = []       # (t, state or PYRO_*)
        self.tilt = []         # (t, values, style, label)
        self.gimbal = {"x": [], "y": []}
        self.thrust = []
        self.roll = []  # roll rate, rev/s
        self.altitude = []
        self.thrust_label = "thrust [N]"
        self.gimbal_limit = None
        self.gimbal_limit_note = ""
        self.frozen_attitude_from = None  # simulated: the attitude is frozen from here on
        self.summary = ""


def load_sim_dir(path):
    import numpy as np

    f = Flight()
    truth = read_csv(os.path.join(path, "truth.csv"))
    truth.require(TRUTH_COLUMNS)
    log = read_csv(os.path.join(path, "flight.csv"), version_line=LOG_VERSION)
    log.require(LOG_COLUMNS)
    report_path = os.path.join(path, "report.json")
    report = read_json(report_path)
    f.events = load_events(report, report_path)
    if len(truth) < 2:
        raise InputError(f"{truth.path}: fewer than two rows")
    if len(log) < 2:
        raise InputError(f"{log.path}: fewer than two rows")
    t = truth.floats("time_s")
    log_t = log.floats("time_s")
    offset = log_time_offset(log_t, log.strings("state"), f.events)
    log_t = log_t - offset
    deg = 180.0 / math.pi
    # The truth's tilt only: the logged fused attitude (the IMU's own fusion) is pulled toward
    # the accelerometer's "down", which in the coast is the drag, so it turns over there.
    f.tilt.append((t, truth.floats("tilt_deg"), dict(color="k", lw=1.0), "tilt (truth)"))
    for axis in ("x", "y"):
        f.gimbal[axis] = [
            (t, truth.floats(f"gimbal_cmd_{axis}_rad") * deg,
             dict(color="tab:blue", lw=1.0, ls="--"), f"gimbal {axis} commanded"),
            (t, truth.floats(f"gimbal_{axis}_rad") * deg, dict(color="tab:red", lw=1.0),
             f"gimbal {axis} actual"),
        ]
    rev = 1.0 / (2.0 * math.pi)
    if "wz_radps" in truth.header:
        f.roll.append((t, truth.floats("wz_radps") * rev, dict(color="tab:brown", lw=1.0),
                       "roll rate (truth)"))
    if "gyro_z_radps" in log.header:
        f.roll.append((log_t, log.floats("gyro_z_radps") * rev,
                       dict(color="tab:gray", lw=0.8, ls="--"), "gyro z (flight log)"))
    f.thrust = [(t, truth.floats("thrust_n"), dict(color="tab:orange", lw=1.2), "thrust (truth)"),
                (log_t, log.floats("thrust_n"), dict(color="tab:purple", lw=1.0, ls="--"),
                 "thrust estimate (flight log)")]
    f.altitude = [(t, truth.floats("z_m"), dict(color="tab:green", lw=1.2), "altitude (truth)"),
                  (log_t, log.floats("altitude_agl_m"), dict(color="tab:gray", lw=1.0, ls="--"),
                   "altitude AGL (flight log)")]
    f.t_end = max(t[-1], log_t[-1], max((e[0] for e in f.events), default=0.0))
    f.time_label = "time since start of simulation [s]"
    limit = report.get("gimbal_limit_deg")
    if isinstance(limit, (int, float)):
        f.gimbal_limit = float(limit)
        f.gimbal_limit_note = "the airframe's gimbal limit"
    chute = [te for te, s in f.events if s in ("PYRO_DROGUE",) + CHUTE_STATES]
    f.frozen_attitude_from = min(chute) if chute else None
    f.summary = (f"apogee {report.get('apogee_m', float('nan')):.1f} m, "
                 f"tilt RMS (powered) {report.get('tilt_rms_deg', float('nan')):.3f} deg, "
                 f"control {'on' if report.get('control', True) else 'off'}")
    landing = report.get("landing")
    if isinstance(landing, dict) and "distance_m" in landing:
        f.summary += (f", landed {landing['distance_m']:.0f} m from the pad at "
                      f"{landing.get('bearing_deg', float('nan')):.0f} deg")
    if offset:
        f.summary += f"; flight-log time shifted by {-offset:+.2f} s"
    return f


def load_tvc_log(path):
    f = Flight()
    log = read_csv(path, version_line=LOG_VERSION)
    log.require(LOG_COLUMNS)
    if len(log) < 2:
        raise InputError(f"{path}: fewer than two rows")
    t = log.floats("time_s")
    states = log.strings("state")
    f.events = state_changes(t, states)
    for pyro, name in (("pyro_drogue", "PYRO_DROGUE"), ("pyro_main", "PYRO_MAIN")):
        if pyro in log.header:
            on = log.floats(pyro)
            for k in range(len(on)):
                if on[k] != 0 and (k == 0 or on[k - 1] == 0):
                    f.events.append((float(t[k]), name))
    deg = 180.0 / math.pi
    if {"q_w", "q_x", "q_y", "q_z"} <= set(log.header):
        f.tilt.append((t, tilt_from_quaternion(*(log.floats(c) for c in ("q_w", "q_x", "q_y",
                                                                          "q_z"))),
                       dict(color="k", lw=1.0),
                       "tilt of the logged fused attitude q (the IMU's fusion: it follows the "
                       "accelerometer's 'down', wrong in the coast)"))
    for axis in ("x", "y"):
        if f"gimbal_{axis}_rad" in log.header:
            f.gimbal[axis] = [(t, log.floats(f"gimbal_{axis}_rad") * deg,
                               dict(color="tab:blue", lw=1.0), f"gimbal {axis} commanded")]
    if "gyro_z_radps" in log.header:
        f.roll = [(t, log.floats("gyro_z_radps") / (2.0 * math.pi), dict(color="tab:brown", lw=1.0),
                   "gyro z")]
    f.thrust = [(t, log.floats("thrust_n"), dict(color="tab:purple", lw=1.0),
                 "thrust estimate")]
    f.altitude = [(t, log.floats("altitude_agl_m"), dict(color="tab:green", lw=1.2),
                   "altitude AGL (filtered)")]
    if "baro_altitude_m" in log.header:
        baro = log.floats("baro_altitude_m")
        f.altitude.append((t, baro - baro[0], dict(color="tab:gray", lw=0.8, ls="--"),
                           "barometer, from its first sample"))
    f.t_end = float(t[-1])
    f.time_label = "flight computer time [s]"
    top = max((v.max() for _, v, _, _ in f.altitude[:1]), default=float("nan"))
    f.summary = f"flight log, {len(log)} rows, highest altitude AGL {top:.1f} m"
    return f


def load_altos(path):
    import numpy as np

    f = Flight()
    log = read_altos(path)
    t = log.floats("time")
    states = log.strings("state_name")
    f.events = state_changes(t, states)
    height = log.floats("height")
    if "tilt" in log.header:
        f.tilt.append((t, log.floats("tilt"), dict(color="k", lw=1.0), "tilt (AltOS)"))
    if "acceleration" in log.header:
        f.thrust = [(t, log.floats("acceleration"), dict(color="tab:purple", lw=1.0),
                     "axial acceleration, 1 g removed")]
        f.thrust_label = "acceleration [m/s²]"
    f.altitude = [(t, height, dict(color="tab:green", lw=1.2), "height AGL (AltOS)")]
    f.t_end = float(t[-1])
    f.time_label = "time from launch [s]"
    f.summary = f"AltOS log, {len(log)} rows, highest height {np.nanmax(height):.1f} m"
    return f


def load(path):
    if os.path.isdir(path):
        if os.path.isfile(os.path.join(path, "truth.csv")):
            return load_sim_dir(path)
        log = os.path.join(path, "flight.csv")
        if os.path.isfile(log):
            return load_tvc_log(log)
        raise InputError(f"{path}: no truth.csv or flight.csv in this folder")
    if not os.path.isfile(path):
        raise InputError(f"{path}: no such file or folder")
    if is_altos(path):
        return load_altos(path)
    return load_tvc_log(path)


def group_events(events, tolerance_s):
    """Merge events closer than tolerance_s (a state change and its pyro fire in the same tick)."""
    groups = []
    for t, name in sorted(events):
        if groups and t - groups[-1][0] <= tolerance_s:
            groups[-1][1].append(name)
        else:
            groups.append((t, [name]))
    return groups


def window(f, args):
    """The time window of the stacked panels, and whether an overview panel is added."""
    starts = [te for te, s in f.events if s in PHASES]
    first = min(starts) if starts else 0.0
    t_lo = min(0.0, first - 1.0)
    if args.full:
        return t_lo, f.t_end, False
    if args.tmax is not None:
        return t_lo, args.tmax, False
    chute = [te for te, s in f.events if s in CHUTE_STATES]
    if chute:
        t_hi = chute[0] + 0.15 * (chute[0] - first) + 1.0
    else:  # no drogue in the log: the first 30 % of it
        t_hi = first + 0.3 * (f.t_end - first)
    t_hi = min(t_hi, f.t_end)
    return t_lo, t_hi, t_hi < f.t_end


def draw_series(ax, series):
    for t, v, style, label in series:
        ax.plot(t, v, label=label, **style)


def shade_phases(ax, phases, t_lo, t_hi, labels=False):
    for t0, t1, name, color in phases:
        if t1 < t_lo or t0 > t_hi:
            continue
        ax.axvspan(t0, t1, color=color, alpha=0.09, lw=0)
        if labels:
            mid = 0.5 * (max(t0, t_lo) + min(t1, t_hi))
            ax.text(mid, 0.97, name, transform=ax.get_xaxis_transform(), ha="center", va="top",
                    fontsize=7.5, color=color, alpha=0.9)


def main():
    args = parse_args()
    import numpy as np

    f = load(args.path)
    if os.path.isdir(args.path):
        output = args.output or os.path.join(args.path, "flight.png")
    else:
        output = args.output or os.path.splitext(args.path)[0] + ".png"
    check_output_path(output)
    if args.gimbal_limit_deg is not None:
        f.gimbal_limit, f.gimbal_limit_note = args.gimbal_limit_deg, "--gimbal-limit-deg"
    elif f.gimbal_limit is None and (f.gimbal["x"] or f.gimbal["y"]):
        header = args.gains or os.path.join(os.path.dirname(os.path.abspath(__file__)), "..",
                                            "firmware", "generated", "tvc_gains.h")
        limit = header_gimbal_limit(header)
        if limit is None and args.gains:
            raise InputError(f"{args.gains}: no kMaxGimbal_deg in it")
        if limit is not None:
            f.gimbal_limit = limit
            f.gimbal_limit_note = f"kMaxGimbal_deg of {os.path.basename(header)}"

    t_lo, t_hi, overview = window(f, args)
    phases = phases_from_events(f.events, f.t_end)

    panels = [("tilt", "tilt [deg]", f.tilt)]
    for axis in ("x", "y"):
        if f.gimbal[axis]:
            panels.append((f"gimbal_{axis}", f"gimbal {axis} [deg]", f.gimbal[axis]))
    if f.roll:
        panels.append(("roll", "roll rate [rev/s]", f.roll))
    if f.thrust:
        panels.append(("thrust", f.thrust_label, f.thrust))
    panels.append(("altitude", "altitude AGL [m]", f.altitude))
    # A channel the log left empty (AltOS writes NaN where a board has no such sensor) is not a
    # series.
    panels = [(name, ylabel, [x for x in series if np.isfinite(x[1]).any()])
              for name, ylabel, series in panels]
    panels = [p for p in panels if p[2]]

    plt = import_pyplot()
    ratios = [1.2 if name.startswith("gimbal") else 1.0 for name, _, _ in panels]
    if overview:
        ratios.append(0.9)
    n = len(ratios)
    fig = plt.figure(figsize=(11, 2.3 * n + 1.0))
    grid = fig.add_gridspec(n, 1, height_ratios=ratios, hspace=0.12 if not overview else 0.35)
    axes = []
    for k in range(len(panels)):
        axes.append(fig.add_subplot(grid[k], sharex=axes[0] if axes else None))
    for ax in axes[:-1]:
        ax.tick_params(labelbottom=False)

    for ax, (name, ylabel, series) in zip(axes, panels):
        shade_phases(ax, phases, t_lo, t_hi, labels=(ax is axes[0]))
        ax.grid(True, alpha=0.3)
        if name == "tilt" and f.frozen_attitude_from is not None:
            tf = f.frozen_attitude_from
            for t, v, style, label in series:
                live = t <= tf
                ax.plot(t[live], v[live], label=label, **style)
                frozen_style = dict(style, color="0.6", ls=":")
                ax.plot(t[~live], v[~live], label="_frozen", **frozen_style)
            ax.axvspan(tf, max(f.t_end, tf), facecolor="none", edgecolor="0.55", hatch="//",
                       lw=0, alpha=0.6)
            if tf < t_hi:
                # Inside the hatched part if it is wide enough, else just left of it.
                inside = (t_hi - tf) > 0.3 * (t_hi - t_lo)
                ax.text(tf + (0.01 if inside else -0.01) * (t_hi - t_lo), 0.55,
                        "attitude frozen under the parachute\n(descent modelled translational "
                        "only)" + ("" if inside else "  →"),
                        transform=ax.get_xaxis_transform(), fontsize=7.5, color="0.25",
                        va="center", ha="left" if inside else "right",
                        bbox=dict(facecolor="white", edgecolor="0.7", alpha=0.85))
        else:
            draw_series(ax, series)
        if name.startswith("gimbal") and f.gimbal_limit is not None:
            for sign in (1, -1):
                ax.axhline(sign * f.gimbal_limit, color="tab:red", lw=0.9, ls=(0, (6, 3)),
                           alpha=0.8, label=(f"limit ±{f.gimbal_limit:g} deg "
                                             f"({f.gimbal_limit_note})") if sign > 0 else "_lim")
        ax.set_ylabel(ylabel)
        ax.legend(loc="upper left", fontsize=7.5)

    shown = [(te, s) for te, s in f.events if t_lo <= te <= t_hi]
    label_rows = []  # right edge (axes fraction) of the last label in each row
    for te, names in group_events(shown, tolerance_s=0.005 * (t_hi - t_lo)):
        pyro = any(n.startswith("PYRO") for n in names)
        color = "tab:red" if pyro else "0.3"
        for ax in axes:
            ax.axvline(te, color=color, lw=0.9, ls="-." if pyro else ":", alpha=0.9)
        text = f"{', '.join(names)} {te:.2f} s"
        # Labels sit in rows above the top panel; a label goes into the lowest row where it does
        # not run into the previous one (width estimated from the character count).
        x = (te - t_lo) / (t_hi - t_lo)
        width = len(text) * LABEL_CHAR_WIDTH
        align = "left" if x + width <= 1.0 else "right"  # keep labels inside the figure
        left = x if align == "left" else x - width
        row = next((i for i, right in enumerate(label_rows) if left > right), len(label_rows))
        if row == len(label_rows):
            label_rows.append(-1.0)
        label_rows[row] = left + width
        axes[0].text(te, 1.03 + 0.17 * row, text, fontsize=7.5, color=color, ha=align,
                     va="bottom", transform=axes[0].get_xaxis_transform(), clip_on=False)

    axes[-1].set_xlim(t_lo, t_hi)
    axes[-1].set_xlabel(f.time_label)
    limits = [(-f.gimbal_limit, f.gimbal_limit)
              if name.startswith("gimbal") and f.gimbal_limit is not None else ()
              for name, _, _ in panels]
    visible_y_limits(axes, t_lo, t_hi, limits)

    if overview:
        ax = fig.add_subplot(grid[n - 1])
        shade_phases(ax, phases, t_lo, f.t_end, labels=True)
        draw_series(ax, f.altitude[:1])
        ax.axvspan(t_lo, t_hi, facecolor="none", edgecolor="k", lw=1.2)
        ax.text(t_hi, 0.5, "  ← window above", transform=ax.get_xaxis_transform(), fontsize=7.5,
                va="center")
        for te, s in f.events:
            if s.startswith("PYRO"):
                ax.axvline(te, color="tab:red", lw=0.8, ls="-.", alpha=0.8)
        ax.set_xlim(t_lo, f.t_end)
        ax.set_ylabel("altitude AGL [m]")
        ax.set_xlabel(f"{f.time_label}, whole flight")
        ax.grid(True, alpha=0.3)

    title = args.title or os.path.basename(os.path.abspath(args.path))
    fig.suptitle(f"{title}: {f.summary}\nshaded: flight phases from the state changes", fontsize=10)
    height = 2.3 * n + 1.0
    rows = 1 + sum(1 for _ in group_events(shown, 0.005 * (t_hi - t_lo))) // 4
    fig.subplots_adjust(left=0.08, right=0.98, bottom=0.6 / height,
                        top=1.0 - (0.75 + 0.25 * rows) / height)
    save_figure(fig, output)
    print(f"wrote {output}")


def visible_y_limits(axes, t_lo, t_hi, keep=()):
    """Autoscale each panel's y axis on the data inside the time window only; `keep` (per panel)
    are values the axis must show as well (the gimbal limits)."""
    import numpy as np

    for k, ax in enumerate(axes):
        lo, hi = np.inf, -np.inf
        for value in keep[k] if k < len(keep) else ():
            lo, hi = min(lo, value), max(hi, value)
        for line in ax.get_lines():
            label = line.get_label()
            if (label.startswith("_") and label != "_frozen") or label.startswith("limit"):
                continue  # event markers and limit lines, not data
            x, y = (np.asarray(v, dtype=float) for v in line.get_data())
            if x.size < 2 or y.size != x.size:
                continue
            m = (x >= t_lo) & (x <= t_hi) & np.isfinite(y)
            if m.any():
                lo, hi = min(lo, y[m].min()), max(hi, y[m].max())
        if np.isfinite(lo):
            pad = 0.06 * (hi - lo) if hi > lo else max(abs(hi), 1e-3) * 0.1
            ax.set_ylim(lo - pad, hi + pad)


if __name__ == "__main__":
    sys.exit(run(main))
