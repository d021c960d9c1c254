#!/usr/bin/env python3
"""Flies the six real flights of data/realflights and prints the apogee table.

Each flight is flown passive (`tvc-tune sim --control off --stop apogee`) from its pre-flight
inputs only (data/realflights/<flight>/airframe.toml, built from RocketPy's notebook; nothing is
fitted to the log), on its launch day's weather (scenario.toml: the ERA5 file) and on ISA with
the ERA5 surface wind (scenario_isa.toml). Then each log's altitude is fitted (`tvc-tune fit`,
the same weather): the altitude residual RMS and the fitted C_d scale (fitted C_d over the
airframe's). Usage:

    scripts/realflights_report.py [--tvc-tune build/tuner/tvc-tune] [--no-fit] [--markdown]

Measured apogees and RocketPy's published simulations are those of the flights' README
(data/realflights/<flight>/README.md); RocketPy's hedy figure as published (5406.92 m) is above
sea level, its AGL value (5246.92 m, the same notebook's output) is the like-for-like one and is
what the mean absolute error uses.
"""
import argparse
import json
import os
import subprocess
import sys
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
FLIGHTS_DIR = os.path.join(ROOT, "data", "realflights")

# flight: measured apogee AGL (the flight's README), RocketPy published, RocketPy AGL (its
# notebook's output), the log and its column map, a note.
FLIGHTS = [
    ("andromeda", 3415.0, 3614.95, 3614.946, "flight_data.csv", "time=t(s):s,altitude=alt(m):m"),
    ("astra", 3250.0, 3043.07, 3043.066, "flight_data.csv", "time=t:s,altitude=alt:m"),
    ("erebus", 3020.0, 2750.90, 2750.904, "flight_data_filtered.csv", "time=t:s,altitude=alt:m"),
    ("camoes", 3015.0, 3003.28, 3003.284, "flight_data.csv",
     "time=ts:s,altitude=filtered_altitude_AGL:m"),
    ("cavour", 2789.0, 2818.90, 2817.405, "altimeter_cavour.csv",
     "time=ts:s,altitude=altitude[m]:m"),
    ("hedy", 5231.53, 5406.92, 5246.918, "cats_tust/filteredDataInfo.csv",
     "time=ts:s,altitude=filteredAltitudeAGL:m"),
]
# Flown with air brakes (their airframe's [air_brakes], the notebook's schedule), as RocketPy
# flies them.
AIR_BRAKES = {"camoes"}
# Logs the fit cannot take as they are.
NO_FIT = {"astra": "its telemetry's times are whole seconds (three rows at t = 0, the third "
                   "already 47 m up): no time base to fit"}


def run(cmd, ok=(0,)):
    p = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    if p.returncode not in ok:
        raise RuntimeError(" ".join(cmd) + " failed:\n" + p.stderr + p.stdout)
    return p.stdout


def fly(tool, name, scenario, out):
    d = os.path.join(FLIGHTS_DIR, name)
    run([tool, "sim", "--airframe", os.path.join(d, "airframe.toml"), "--scenario",
         os.path.join(d, scenario), "--control", "off", "--stop", "apogee", "--quiet",
         "--out", out], ok=(0, 1))  # 1: the flight "failed" (the flight computer's deployment,
    # judged on its header's figures, not this rocket's): the passive apogee is still the flight's
    with open(os.path.join(out, "report.json")) as f:
        return json.load(f)


def fit(tool, name, log, columns, scenario, out, with_scenario):
    d = os.path.join(FLIGHTS_DIR, name)
    os.makedirs(out, exist_ok=True)
    report = os.path.join(out, "fit.json")
    cmd = [tool, "fit", "--log", os.path.join(d, log), "--format", "csv", "--columns", columns,
           "--airframe", os.path.join(d, "airframe.toml"), "--no-axial-accel",
           "--rail-tilt-deg", "6", "--report", report]
    if with_scenario:
        cmd += ["--scenario", os.path.join(d, scenario)]
    run(cmd)
    with open(report) as f:
        return json.load(f)


def tool_has(tool, command, option):
    p = subprocess.run([tool, command, "--help"], stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                       text=True)
    return option in p.stdout


def pct(x, ref):
    return 100.0 * (x - ref) / ref


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--tvc-tune", default=os.path.join(ROOT, "build", "tuner", "tvc-tune"))
    ap.add_argument("--no-fit", action="store_true")
    a = ap.parse_args()
    tool = a.tvc_tune
    era5 = True
    with tempfile.TemporaryDirectory() as tmp:
        try:
            fly(tool, "cavour", "scenario.toml", os.path.join(tmp, "probe"))
        except RuntimeError as e:
            era5 = False
            print("note: the ERA5 scenarios do not load here (flying ISA only):",
                  str(e).strip().splitlines()[-1], file=sys.stderr)
        rows = []
        for name, measured, rp, rp_agl, log, columns in FLIGHTS:
            r = {"name": name, "measured": measured, "rp": rp, "rp_agl": rp_agl}
            r["isa"] = fly(tool, name, "scenario_isa.toml", os.path.join(tmp, name + "_isa"))
            if era5:
                r["era5"] = fly(tool, name, "scenario.toml", os.path.join(tmp, name + "_era5"))
            if not a.no_fit and name not in NO_FIT:
                scen = "scenario.toml" if era5 else "scenario_isa.toml"
                r["fit"] = fit(tool, name, log, columns, scen, os.path.join(tmp, name + "_fit"),
                               era5 and tool_has(tool, "fit", "--scenario"))
            rows.append(r)

    main_case = "era5" if era5 else "isa"
    print(f"| flight | measured (m) | here, {'ERA5' if era5 else 'ISA'} (m) | error | "
          f"here, ISA (m) | error | RocketPy (m) | error | RocketPy AGL (m) | error |")
    print("|---|---|---|---|---|---|---|---|---|---|")
    errs = {"here": [], "isa": [], "rp": [], "rp_agl": []}
    errs_without = {k: [] for k in errs}
    for r in rows:
        here = r[main_case]["apogee_m"]
        isa = r["isa"]["apogee_m"]
        m = r["measured"]
        cells = [r["name"] + (" (air brakes)" if r["name"] in AIR_BRAKES else ""), f"{m:.1f}",
                 f"{here:.1f}", f"{pct(here, m):+.1f} %", f"{isa:.1f}", f"{pct(isa, m):+.1f} %",
                 f"{r['rp']:.1f}", f"{pct(r['rp'], m):+.1f} %", f"{r['rp_agl']:.1f}",
                 f"{pct(r['rp_agl'], m):+.1f} %"]
        print("| " + " | ".join(cells) + " |")
        for e in [errs] + ([] if r["name"] in AIR_BRAKES else [errs_without]):
            e["here"].append(abs(pct(here, m)))
            e["isa"].append(abs(pct(isa, m)))
            e["rp"].append(abs(pct(r["rp"], m)))
            e["rp_agl"].append(abs(pct(r["rp_agl"], m)))
    mean = lambda v: sum(v) / len(v)
    print()
    for e, what in ((errs, "flights"), (errs_without, "flights without air brakes")):
        print(f"mean absolute error over the {len(e['here'])} {what}: here "
              f"{mean(e['here']):.2f} % ({'ERA5' if era5 else 'ISA'}), here on ISA "
              f"{mean(e['isa']):.2f} %, RocketPy {mean(e['rp_agl']):.2f} % (AGL; "
              f"{mean(e['rp']):.2f} % as published)")
    if not a.no_fit:
        print()
        print("| flight | log | fitted C_d scale | altitude residual RMS (m) | fitted apogee (m) |")
        print("|---|---|---|---|---|")
        for r, (_, _, _, _, log, _) in zip(rows, FLIGHTS):
            if r["name"] in NO_FIT:
                print(f"| {r['name']} | {log} | not fitted: {NO_FIT[r['name']]} | | |")
                continue
            f = r["fit"]
            cd = next(p for p in f["parameters"] if p["name"] == "cd")
            scale = cd["value"] / cd["prior"]
            alt = next(c for c in f["channels"] if c["name"] == "altitude")
            print(f"| {r['name']} | {log} | {scale:.3f} +- {cd['sigma'] / cd['prior']:.3f} | "
                  f"{alt['residual_rms']:.1f} | {f['apogee']['predicted_m']:.1f} |")
    return 0


if __name__ == "__main__":
    sys.exit(main())
