#!/usr/bin/env python3
"""Builds data/realflights/<flight>/ from RocketPy's documented real flights.

Source: RocketPy-Team/RocketPy @ d41dd11efcae7234846b199d9d9b5cdcad17b933, docs/examples/
<flight>_flight_sim.ipynb with the data files they read (data/rockets/*, data/motors/cesaroni/*,
data/weather/*). Usage: scripts/realflights_import.py SOURCE_DIR [--out data/realflights], where
SOURCE_DIR holds one folder per flight (the notebook and its files) and weather/ (the ERA5 files).

Every figure below is the notebook's (its code cell, or the text output RocketPy printed from it,
where it computed the figure: the propellant masses of the grains, hedy's liquid-motor masses);
the conversion to tvc-tune's airframe is in code: RocketPy's "tail_to_nose" coordinates (metres
toward the nose from the rocket's origin) become stations from the nose tip, positive aft
(station = nose tip coordinate - coordinate). Nothing here is fitted to a flight's log.

The drag curves are RocketPy's CSV files as found, made into the table tvc-tune reads (Mach
strictly increasing): rows sorted by Mach (RocketPy's Function sorts its source the same way) and
the C_d of rows that repeat one Mach averaged. The originals are copied beside them (rocketpy_*).
Motors given as .eng (astra, cavour) are flown as RocketPy flew them: the .eng thrust points with
the notebook's masses (RocketPy's SolidMotor takes the curve from the file and the masses from the
grain geometry, with dry_mass=0), so their curve is written as a thrust-curve CSV as well.
"""
import argparse
import csv
import json
import math
import os
import shutil
import sys

# RocketPy's printed ERA5 surface wind (Environment.info(), "Surface Wind Speed/Direction") at the
# launch time: the ISA scenario's steady wind; the ERA5 scenario reads the file itself.
FLIGHTS = {
    "andromeda": dict(
        team="Aristotle Space and Aeronautics Team (EuRoC 2022, team 4)",
        date_utc="2022-10-14T13:00:00Z",  # date=(2022, 10, 14, 14), timezone Portugal (UTC+1)
        lat=39.388692, lon=-8.287814, elevation=160.0,
        weather="euroc_2022_all_windows.nc",
        surface_wind=(1.55, 309.52),
        rail=12.0, inclination=84.0, heading=133.0,
        radius=0.07535, mass=20.9767, inertia=(11.249, 0.12377), cg=1.3998,
        nose=dict(kind="von_karman", length=0.3, tip=2.4996),
        fins=dict(n=3, span=0.185, root=0.23, tip=0.11, position=0.3546),
        tail=None,
        nozzle=0.0,  # add_motor(position=0), nozzle_position=0
        drag_off="drag_coefficient.csv", drag_on="drag_coefficient.csv",
        motor=dict(csv="thrust_curve.csv", burn_time=3.76,
                   # grain_density 1468.9079 * pi (0.0375^2 - 0.01875^2) * 0.893
                   propellant=1468.9079097925262 * math.pi * (0.0375**2 - 0.01875**2) * 0.893,
                   cg=0.5613903872259161,  # grains_center_of_mass_position, nozzle at 0
                   length=0.5613903872259161 + 0.893 / 2,  # nozzle to the grain's fore end
                   radius=0.0375),  # grain_outer_radius
        drogue=0.84665922014, main=8.362919643856031, main_altitude=500.0,
        logs=["flight_data.csv"],
        log_columns="time=t(s):s,altitude=alt(m):m",
        measured=3415.0, rocketpy=3614.95, rocketpy_agl=3614.946,
        note="flight card: recorded apogee 3443 m; the README's table 3415 m"),
    "astra": dict(
        team="Faraday Rocketry UPV (EuRoC 2022, team 13)",
        date_utc="2022-10-13T15:00:00Z",
        lat=39.3897, lon=-8.2889639, elevation=160.0,
        weather="euroc_2022_all_windows.nc",
        surface_wind=(3.43, 316.09),
        rail=12.0, inclination=84.0, heading=133.0,
        radius=0.047, mass=10.6462, inertia=(6.6986, 0.040824), cg=1.3957,
        nose=dict(kind="von_karman", length=0.27, tip=2.5214),
        fins=dict(n=4, span=0.117, root=0.2, tip=0.118, position=0.9134),
        tail=None,
        nozzle=0.7146163949,
        drag_off="drag_coefficient.csv", drag_on="drag_coefficient.csv",
        motor=dict(eng="Cesaroni_4263L1350-P.eng", burn_time=3.284,
                   propellant=1256.7753406541794 * math.pi * (0.0375**2 - 0.01875**2) * 0.486,
                   cg=0.243, length=0.486, radius=0.0375),
        drogue=None, main=None, main_altitude=None,
        logs=["flight_data.csv"],
        log_columns="time=t:s,altitude=alt:m",
        measured=3250.0, rocketpy=3043.07, rocketpy_agl=3043.066,
        note="ballistic descent (no recovery)"),
    "erebus": dict(
        team="BME Suborbitals Rocket Team, EREBUS-11 (EuRoC 2022, team 7)",
        date_utc="2022-10-15T15:00:00Z",
        lat=39.3897, lon=-8.2889639, elevation=160.0,
        weather="euroc_2022_all_windows.nc",
        surface_wind=(3.46, 276.74),
        rail=12.0, inclination=84.0, heading=133.0,
        radius=0.04575, mass=5.82, inertia=(2.571, 0.0056233), cg=1.192,
        nose=dict(kind="von_karman", length=0.391113, tip=2.3841),
        fins=dict(n=4, span=0.08, root=0.12, tip=0.05, position=0.395787),
        tail=dict(top_radius=0.04575, bottom_radius=0.03575, length=0.079119, position=0.290787),
        nozzle=0.211668,
        drag_off="drag_curve.csv", drag_on="drag_curve.csv",
        motor=dict(csv="thrust_source.csv", burn_time=3.657,
                   propellant=1196.6353410211093 * math.pi * (0.027**2 - 0.0135**2) * 0.572,
                   cg=0.3, length=0.3 + 0.572 / 2, radius=0.027),
        drogue=None, main=None, main_altitude=None,
        logs=["flight_data_filtered.csv"],
        log_columns="time=t:s,altitude=alt:m",
        measured=3020.0, rocketpy=2750.90, rocketpy_agl=2750.904,
        note="ballistic descent"),
    "camoes": dict(
        team="Rocket Experiment Division, Camões (EuRoC 2023, team 20)",
        date_utc="2023-10-14T13:00:00Z",
        lat=39.3900032043457, lon=-8.2895383834838, elevation=107.0,
        weather="euroc_2023_all_windows.nc",
        surface_wind=(0.90, 207.00),
        rail=12.0, inclination=84.0, heading=133.0,
        radius=0.0715, mass=22.8, inertia=(16.2, 0.066), cg=0.0,
        nose=dict(kind="von_karman", length=0.455, tip=1.1884),
        fins=dict(n=4, span=0.155, root=0.185, tip=0.15, position=-1.0866),
        tail=dict(top_radius=0.0715, bottom_radius=0.037, length=0.048, position=-1.2866),
        nozzle=-1.3346,
        drag_off="drag_coefficient_power_off.csv", drag_on="drag_coefficient_power_on.csv",
        motor=dict(csv="thrust_source.csv", burn_time=3.72,
                   propellant=6 * 1637 * math.pi * (0.045**2 - 0.015**2) * 0.15,
                   # grains' centre -0.7566, nozzle -1.3346 (motor coordinates)
                   cg=-0.7566 - (-1.3346),
                   length=(-0.7566 - (-1.3346)) + (6 * 0.15 + 5 * 0.005) / 2, radius=0.045),
        drogue=0.33, main=None, main_altitude=None,
        logs=["flight_data.csv"],
        log_columns="time=ts:s,altitude=filtered_altitude_AGL:m",
        measured=3015.0, rocketpy=3003.28, rocketpy_agl=3003.284,
        air_brakes=True,
        note="air brakes deployed from 3.8 s to 19.6 s, flown here as the notebook schedules them"),
    "cavour": dict(
        team="PoliTo Rocket Team, Cavour (EuRoC 2023, team 17)",
        date_utc="2023-10-13T12:00:00Z",
        lat=39.388692, lon=-8.287814, elevation=150.0,
        weather="euroc_2023_all_windows.nc",
        surface_wind=(3.06, 168.81),
        rail=12.0, inclination=84.0, heading=133.0,
        radius=0.052, mass=8.219, inertia=(4.449, 0.014634), cg=1.1994,
        nose=dict(kind="von_karman", length=0.52, tip=2.7224),
        fins=dict(n=4, span=0.1, root=0.2, tip=0.07, position=0.2104),
        tail=None,
        nozzle=0.0,
        drag_off="drag_coefficient_power_off.csv", drag_on="drag_coefficient_power_on.csv",
        motor=dict(eng="Cesaroni_3618L995-P.eng", burn_time=3.8,
                   propellant=3 * 1653.53 * math.pi * (0.0325**2 - 0.011375**2) * 0.13244,
                   cg=0.19966000000000006, length=0.486, radius=0.0325),
        drogue=None, main=None, main_altitude=None,
        logs=["altimeter_cavour.csv"],
        log_columns="time=ts:s,altitude=altitude[m]:m",
        measured=2789.0, rocketpy=2818.90, rocketpy_agl=2817.405,
        note="ballistic descent; the README's RocketPy figure 2818.90 m, the notebook's output "
             "2817.405 m AGL"),
    "hedy": dict(
        team="TU Stuttgart (TUST), Hedy (EuRoC 2025)",
        date_utc="2025-10-12T16:00:00Z",  # 17:00 Europe/Lisbon
        lat=39.39046096801758, lon=-8.288534164428711, elevation=160.0,  # Open-Elevation
        weather="hedy_euroc_2025_weather_data.nc",
        surface_wind=(2.23, 67.67),
        rail=11.0, inclination=84.0, heading=184.0,
        radius=0.1328 / 2, mass=17.2, inertia=(16.8, 0.0255), cg=1.813,
        nose=dict(kind="haack", parameter=1.0 / 3.0, length=(561 - 100) / 1000, tip=3.707),
        # FreeFormFins shape (0,0),(0.25,-0.012),(0.25,0.108),(0.195,0.108): root chord 0.25,
        # tip chord 0.055, span 0.108 above the root, sweep 0.195 (the 12 mm notch below the root
        # line on the tail cone left out)
        fins=dict(n=4, span=0.108, root=0.25, tip=0.055, sweep=0.195, position=0.25),
        tail=dict(top_radius=0.1328 / 2, bottom_radius=0.054, length=0.245, position=0.245),
        nozzle=-0.040,
        drag_off="hedy_power_off_drag.csv", drag_on="hedy_power_on_drag.csv",
        # LiquidMotor (ethanol/LOX, N2 pressurant): burn 9.2253 s - 1.4 s hold-down; propellant
        # mdot t_burn + 1e-4 per tank (LOX 0.56, ethanol 0.45, N2 0.03 kg/s twice): RocketPy's
        # printed 8.373 kg; its centre of mass at ignition 1.853 - 0.421 = 1.432 m forward of the
        # nozzle (RocketPy's printed "Center of Dry Mass - Nozzle Exit" less "- Center of
        # Propellant Mass"); the tanks span the motor from the nozzle to the LOX pressurant tank's
        # top, 2.653 + 0.235 / 2 m.
        motor=dict(csv="hedy_thrust_euroc_launch.csv", burn_time=9.225280880958138 - 1.4,
                   propellant=sum(m * (9.225280880958138 - 1.4) + 0.0001
                                  for m in (0.56, 0.45, 0.03, 0.03)),
                   cg=1.853 - 0.421, length=2.653 + 0.235 / 2, radius=0.115 / 2, liquid=True),
        drogue=0.5336875, main=0.5336875, main_altitude=450.0,
        logs=["cats_tust/filteredDataInfo.csv"],
        log_columns="time=ts:s,altitude=filteredAltitudeAGL:m",
        measured=5231.53, rocketpy=5406.92, rocketpy_agl=5246.918,
        note="RocketPy's published 5406.92 m is above sea level (its output: 5406.918 m ASL, "
             "5246.918 m AGL) against the CATS log's 5231.53 m AGL"),
}


def read_pairs(path):
    rows = []
    with open(path) as f:
        for line in f:
            cells = line.strip().split(",")
            try:
                rows.append((float(cells[0]), float(cells[1])))
            except (ValueError, IndexError):
                continue  # a header line
    return rows


def monotone_curve(rows):
    """Sorted by Mach, repeated Mach values averaged."""
    out = []
    for mach, cd in sorted(rows):
        if out and out[-1][0] == mach:
            out[-1][1].append(cd)
        else:
            out.append((mach, [cd]))
    return [(m, sum(c) / len(c)) for m, c in out]


def write_curve(path, rows, header):
    with open(path, "w") as f:
        f.write(header)
        for a, b in rows:
            f.write(f"{a!r},{b!r}\n")


def eng_points(path):
    pts, header_seen = [], False
    for line in open(path):
        s = line.strip()
        if not s or s.startswith(";"):
            continue
        if not header_seen:
            header_seen = True
            continue
        t, f = s.split()[:2]
        pts.append((float(t), float(f)))
    return pts


def fmt(x):
    return f"{x:.10g}"


def camoes_deployment(t):
    """The notebook's controller_function: the deployment level at flight time t."""
    level = 1.0 if t <= 11.4 else -0.002906 * t**3 + 0.1497 * t**2 - 2.563 * t + 14.96
    if t > 19.6 or t < 3.8:
        level = 0.0
    return min(max(level, 0.0), 1.0)  # clamp=True


def air_brakes_lines(notebook_path):
    """[air_brakes] from the notebook's add_air_brakes call and its controller, sampled as
    RocketPy samples it (sampling_rate=10): the level at k / 10 s, piecewise linear between the
    samples and a step where the controller jumps (3.8 s, 11.5 s, 19.7 s), which RocketPy holds
    from one sample to the next."""
    nb = json.load(open(notebook_path))
    code = "\n".join("".join(c["source"]) for c in nb["cells"] if c["cell_type"] == "code")
    call = code[code.index("add_air_brakes("):]
    start = call.index("drag_coefficient_curve=") + len("drag_coefficient_curve=")
    depth, end = 0, start
    for end, ch in enumerate(call[start:], start):
        depth += {"[": 1, "]": -1}.get(ch, 0)
        if depth == 0:
            break
    grid = eval(call[start:end + 1], {"__builtins__": {}})  # numbers and "10 / 100" only
    assert "override_rocket_drag=True" in call and "reference_area=None" in call
    assert "sampling_rate=10," in call and "clamp=True" in call
    points, prev = [], 0.0
    for k in range(38, 198):
        t = k / 10
        level = camoes_deployment(t)
        if abs(level - prev) > 0.05:
            points.append((t, prev))
        points.append((t, level))
        prev = level
    rows = ", ".join(f"[{fmt(d)}, {fmt(m)}, {fmt(c)}]" for d, m, c in grid)
    sched = ", ".join(f"[{fmt(t)}, {fmt(round(v, 6))}]" for t, v in points)
    return [
        "[air_brakes]      # the notebook's add_air_brakes and controller_function (sampled at 10 Hz)",
        "override_rocket_drag = true",
        f"cd = [{rows}]",
        f"schedule = [{sched}]",
        "",
    ]


def build(name, fl, src, out):
    d = os.path.join(out, name)
    os.makedirs(d, exist_ok=True)
    s = os.path.join(src, name)
    tip = fl["nose"]["tip"]
    station = lambda x: tip - x
    files = []

    def copy(rel, dst=None):
        dst = dst or rel
        os.makedirs(os.path.dirname(os.path.join(d, dst)) or d, exist_ok=True)
        shutil.copyfile(os.path.join(s, rel), os.path.join(d, dst))
        files.append(dst)

    # Drag: the cleaned tables the airframe reads, the originals beside them.
    header = ("# Mach,C_d: RocketPy's {} sorted by Mach, the C_d of repeated Mach values averaged "
              "(scripts/realflights_import.py)\n")
    for key in ("drag_off", "drag_on"):
        copy(fl[key], "rocketpy_" + os.path.basename(fl[key]))
    off = monotone_curve(read_pairs(os.path.join(s, fl["drag_off"])))
    write_curve(os.path.join(d, "cd_power_off.csv"), off, header.format(fl["drag_off"]))
    two_curves = fl["drag_on"] != fl["drag_off"]
    if two_curves:
        on = monotone_curve(read_pairs(os.path.join(s, fl["drag_on"])))
        write_curve(os.path.join(d, "cd_power_on.csv"), on, header.format(fl["drag_on"]))

    m = fl["motor"]
    if "eng" in m:
        copy(m["eng"])
        pts = eng_points(os.path.join(s, m["eng"]))
        with open(os.path.join(d, "thrust.csv"), "w") as f:
            f.write(f"# time_s,thrust_N: the thrust points of {m['eng']}, unchanged\n")
            for t, F in pts:
                f.write(f"{t!r},{F!r}\n")
        thrust_file = "thrust.csv"
        last = pts[-1][0]
    else:
        copy(m["csv"])
        thrust_file = os.path.basename(m["csv"])
        last = read_pairs(os.path.join(s, m["csv"]))[-1][0]
    burn = m["burn_time"]
    for log in fl["logs"]:
        copy(log)
    copy(f"{name}_flight_sim.ipynb")

    nozzle_station = station(fl["nozzle"])
    fins = fl["fins"]
    fin_le = station(fins["position"])
    sweep = fins.get("sweep", fins["root"] - fins["tip"])
    aft = max(nozzle_station, fin_le + fins["root"])
    tail = fl["tail"]
    if tail:
        aft = max(aft, station(tail["position"]) + tail["length"])
    body_length = aft
    diameter = 2 * fl["radius"]
    transverse, axial = fl["inertia"]
    lines = [
        f"# {name}: {fl['team']}. Built by scripts/realflights_import.py from RocketPy's",
        f"# docs/examples/{name}_flight_sim.ipynb (RocketPy-Team/RocketPy @",
        "# d41dd11efcae7234846b199d9d9b5cdcad17b933; README.md here): the notebook's rocket, motor and",
        "# drag curves, stations from the nose tip (RocketPy's tail_to_nose coordinate x is station",
        f"# {fmt(tip)} - x). No TVC: fly it passive (tvc-tune sim --control off).",
        f'name = "{name}"',
        "",
        "[body]",
        f"diameter_m = {fmt(diameter)}",
        f"length_m = {fmt(body_length)}",
        "",
        "[mass]            # RocketPy's mass, inertia and center_of_mass_without_motor",
        f"mass_kg = {fmt(fl['mass'])}",
        f"cg_m = {fmt(station(fl['cg']))}",
        f"inertia_transverse_kgm2 = {fmt(transverse)}",
        f"inertia_axial_kgm2 = {fmt(axial)}",
        "",
        "[nose]",
        f'shape = "{fl["nose"]["kind"]}"',
        f"length_m = {fmt(fl['nose']['length'])}",
    ]
    if "parameter" in fl["nose"]:
        lines.append(f"shape_parameter = {fmt(fl['nose']['parameter'])}   # LV-Haack")
    if tail:
        lines += [
            "",
            "[[transitions]]   # RocketPy's tail",
            f"position_m = {fmt(station(tail['position']))}",
            f"length_m = {fmt(tail['length'])}",
            f"aft_diameter_m = {fmt(2 * tail['bottom_radius'])}",
        ]
    lines += [
        "",
        "[fins]            # RocketPy's trapezoidal fins (sweep: root minus tip chord, its default)",
        f"count = {fins['n']}",
        f"root_chord_m = {fmt(fins['root'])}",
        f"tip_chord_m = {fmt(fins['tip'])}",
        f"span_m = {fmt(fins['span'])}",
        f"sweep_m = {fmt(sweep)}",
        f"position_m = {fmt(fin_le)}",
        "",
        "[aero]            # RocketPy's power_off_drag" + (" and power_on_drag" if two_curves else
                                                             " (= its power_on_drag)"),
        'cd_mach_file = "cd_power_off.csv"',
    ]
    if two_curves:
        lines.append('cd_mach_power_on_file = "cd_power_on.csv"')
    lines += [
        "",
        "[motor]",
        f'file = "{thrust_file}"' + (f"   # the points of {m['eng']}" if "eng" in m else ""),
        f"position_m = {fmt(nozzle_station)}",
        f"propellant_mass_kg = {fmt(m['propellant'])}",
        "dry_mass_kg = 0.0          # RocketPy's dry_mass=0",
        f"burn_time_s = {fmt(burn)}" + ("" if burn < last else "   # the curve's end"),
        f"cg_from_nozzle_m = {fmt(m['cg'])}",
        f"length_m = {fmt(m['length'])}",
        f"casing_radius_m = {fmt(m['radius'])}",
    ] + (["constant_mass_flow = true   # LiquidMotor: tanks emptying at constant flows"]
         if m.get("liquid") else []) + [
        "",
        "[gimbal]          # none on this rocket: flown with --control off (held centred)",
        f"pivot_m = {fmt(nozzle_station - 0.05)}",
        "max_angle_deg = 1.0",
        "",
        "[rail]",
        f"length_m = {fmt(fl['rail'])}",
        "",
        "# The flights are compared at apogee. No drogue: the flight computer flown in the loop",
        "# judges apogee with the estimator figures of its header (made for another rocket) and",
        "# would open a drogue early; the notebook's parachutes: "
        + (f"drogue C_d S {fmt(fl['drogue'])} m^2" if fl["drogue"] else "none")
        + (f", main {fmt(fl['main'])} m^2 at {fmt(fl['main_altitude'])} m" if fl["main"] else "")
        + ".",
        "[recovery]",
        "drogue_cds_m2 = 0.0",
        f"main_cds_m2 = {fmt(fl['main'] or 1.0)}",
        f"main_altitude_m = {fmt(fl['main_altitude'] or 0.0)}",
        "",
        "[site]",
        f"elevation_m = {fmt(fl['elevation'])}",
        "",
    ]
    if fl.get("air_brakes"):
        lines += air_brakes_lines(os.path.join(s, f"{name}_flight_sim.ipynb"))
    with open(os.path.join(d, "airframe.toml"), "w") as f:
        f.write("\n".join(lines))
    return files, two_curves


SCENARIO_COMMON = """
[thrust]
misalignment_deg_sigma = 0.0
offset_m_sigma = 0.0
scale_sigma = 0.0
ignition_delay_s = 0.0

[gimbal]
zero_offset_deg_sigma = 0.0

[imu]
mounting_error_deg_sigma = 0.0

[rail]            # RocketPy's inclination (from horizontal) and heading
tilt_deg = {tilt}
tilt_direction_deg = {heading}

[airframe]
mass_sigma = 0.0
inertia_sigma = 0.0
cd_sigma = 0.0
cg_m_sigma = 0.0
"""


def scenarios(name, fl, out, weather_dir):
    d = os.path.join(out, name)
    tilt = fmt(90.0 - fl["inclination"])
    common = SCENARIO_COMMON.format(tilt=tilt, heading=fmt(fl["heading"]))
    speed, direction = fl["surface_wind"]
    isa = (f"# {name} on ISA with RocketPy's printed ERA5 surface wind, steady at every height\n"
           f'name = "{name}, ISA"\n\n[wind]\nspeed_mps = {fmt(speed)}\n'
           f"direction_deg = {fmt(direction)}\nshear_exponent = 0.0\nturbulence = false\n"
           + common)
    with open(os.path.join(d, "scenario_isa.toml"), "w") as f:
        f.write(isa)
    rel = os.path.relpath(os.path.join(weather_dir, fl["weather"]), d)
    era5 = (f"# {name} on its launch day: the ERA5 reanalysis RocketPy's notebook reads\n"
            f'name = "{name}, ERA5 {fl["date_utc"]}"\n\n[atmosphere]\nfile = "{rel}"\n'
            f'time_utc = "{fl["date_utc"]}"\nlatitude_deg = {fmt(fl["lat"])}\n'
            f"longitude_deg = {fmt(fl['lon'])}\n\n[wind]\nturbulence = false\n" + common)
    with open(os.path.join(d, "scenario.toml"), "w") as f:
        f.write(era5)


AIR_BRAKES_NOTE = """- `[air_brakes]` in `airframe.toml`: the notebook's air brakes, `add_air_brakes` with its
  C_d grid (deployment 0-1 by 0.1, Mach 0.1-1.1), `override_rocket_drag=True` (deployed, their
  C_d replaces the rocket's), the rocket's reference area, and its `controller_function` (0
  before 3.8 s, 1 to 11.4 s, a cubic to 19.6 s, 0 after) tabulated at RocketPy's 10 Hz samples:
  piecewise linear between them, with steps where the controller jumps.
"""


def readme(name, fl, out, files, two_curves):
    m = fl["motor"]
    text = f"""# {name}

{fl['team']}. Launch {fl['date_utc']} at {fl['lat']}, {fl['lon']}, {fl['elevation']} m; rail
{fl['rail']} m at {fl['inclination']} deg from horizontal, heading {fl['heading']} deg.

Provenance: RocketPy-Team/RocketPy @ d41dd11efcae7234846b199d9d9b5cdcad17b933,
`docs/examples/{name}_flight_sim.ipynb` (copied here, image outputs removed) and the data files it
reads, published by RocketPy with the team's permission (the notebook's first cell names who gave
it). Files here, built by `scripts/realflights_import.py`:

- `airframe.toml`: the notebook's rocket (radius, mass, inertia, centre of mass, nose, fins,
  tail), motor and drag curves; stations from the nose tip.
- `cd_power_off.csv`{' and `cd_power_on.csv`' if two_curves else ''}: RocketPy's drag curve{'s' if two_curves else ''} sorted by Mach with repeated Mach
  values averaged; the originals as `rocketpy_*.csv`.
- the motor: {'`thrust.csv`, the thrust points of `' + m['eng'] + '` (copied too)' if 'eng' in m else '`' + os.path.basename(m['csv']) + '`, as found'},
  with the notebook's propellant mass {m['propellant']:.4f} kg, dry mass 0, burn time {m['burn_time']:.4g} s.
- `scenario.toml`: the launch day's ERA5 file (`../weather/{fl['weather']}`, as found) at the
  launch time and site; `scenario_isa.toml`: ISA with the ERA5 surface wind RocketPy printed.
{AIR_BRAKES_NOTE if fl.get('air_brakes') else ''}- the recorded flight: {', '.join('`' + l + '`' for l in fl['logs'])} (altitude against time; `tvc-tune fit --format csv
  --columns "{fl['log_columns']}"`).

Measured apogee {fl['measured']} m (AGL); RocketPy's published simulation {fl['rocketpy']} m. {fl['note'][0].upper() + fl['note'][1:]}.
"""
    with open(os.path.join(out, name, "README.md"), "w") as f:
        f.write(text)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("source")
    ap.add_argument("--out", default="data/realflights")
    ap.add_argument("--isa-only", action="store_true")
    a = ap.parse_args()
    weather_dir = os.path.join(a.out, "weather")
    os.makedirs(weather_dir, exist_ok=True)
    for fl in FLIGHTS.values():
        shutil.copyfile(os.path.join(a.source, "weather", fl["weather"]),
                        os.path.join(weather_dir, fl["weather"]))
    for name, fl in FLIGHTS.items():
        files, two = build(name, fl, a.source, a.out)
        scenarios(name, fl, a.out, weather_dir)
        readme(name, fl, a.out, files, two)
    return 0


if __name__ == "__main__":
    sys.exit(main())
