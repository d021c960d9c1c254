#!/usr/bin/env python3
"""Runs the benchmark suite and writes its figures as JSON and a Markdown table.

    /usr/bin/python3 scripts/bench_report.py [--bench build/tests/tvc_bench] [--tool build/tuner/tvc-tune]
        [--repetitions 5] [--filter REGEX] [--mpi [--flights 2000]] [--profile] [--tune] [--against OLD.json]
        [-o out/bench]

Writes OUT.json (the figures, machine readable; pass it as --against next time) and OUT.md (the
table; with --against, a column of the ratio new/old per figure). Each benchmark is run
--repetitions times and reported by the median of the repetitions (Google Benchmark's aggregates),
CPU and wall time. With --mpi it also measures Monte Carlo throughput (flights per second of
`tvc-tune evaluate --flights N`) in one process with 1 and 2 threads and under mpirun with 1 and
2 processes of 1 thread, --repetitions alternating rounds of the four (medians and ranges), and
checks that every run reports the same statistics. With --profile
it counts the instructions of one SIL flight to apogee (BM_SilFlightToApogee under callgrind,
valgrind needed) and splits them by part of the loop (physics, sensors, flight software, wind,
actuator, bookkeeping: inclusive costs of the functions that implement each). With --tune it times
the default tuning run (`tvc-tune --objective tilt_rms --out <temporary header>`, wall seconds).
"""
import argparse
import json
import os
import platform
import re
import subprocess
import sys
import tempfile


def run_benchmarks(bench, repetitions, regex):
    with tempfile.NamedTemporaryFile(suffix=".json") as out:
        cmd = [bench, f"--benchmark_repetitions={repetitions}",
               "--benchmark_report_aggregates_only=true", f"--benchmark_out={out.name}",
               "--benchmark_out_format=json"]
        if regex:
            cmd.append(f"--benchmark_filter={regex}")
        subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL)
        data = json.load(open(out.name))
    figures = {}
    for b in data["benchmarks"]:
        if b.get("aggregate_name") != "median":
            continue
        name = b["run_name"]
        figures[name] = {"real_time": b["real_time"], "cpu_time": b["cpu_time"],
                         "unit": b["time_unit"]}
    return figures, data.get("context", {})


def evaluate_throughput(tool, flights, repetitions):
    """flights/s of evaluate in one process (1, 2 threads) and under mpirun (1, 2 processes).

    The four runs alternate, `repetitions` rounds of them, so that a slow spell of a shared machine
    falls on all of them alike; each run is reported by its median and its range over the rounds.
    """
    runs = {"1 process x 1 thread": ([], 1), "1 process x 2 threads": ([], 2)}
    mpiexec = subprocess.run(["sh", "-c", "command -v mpiexec"], capture_output=True, text=True).stdout.strip()
    if mpiexec:
        base = [mpiexec, "--oversubscribe"] + (["--allow-run-as-root"] if os.geteuid() == 0 else [])
        runs["mpirun -np 1 x 1 thread"] = (base + ["-np", "1"], 1)
        runs["mpirun -np 2 x 1 thread"] = (base + ["-np", "2"], 1)
    env = dict(os.environ, OMPI_MCA_btl_vader_single_copy_mechanism="none")
    seconds, stats = {label: [] for label in runs}, {}
    with tempfile.TemporaryDirectory() as d:
        for _ in range(repetitions):
            for label, (prefix, threads) in runs.items():
                report = os.path.join(d, "r.json")
                subprocess.run(prefix + [tool, "evaluate", "--flights", str(flights), "--stop", "apogee",
                                         "--threads", str(threads), "--report", report],
                               check=True, stdout=subprocess.DEVNULL, env=env)
                r = json.load(open(report))
                seconds[label].append(r["seconds"])
                stats.setdefault(label, set()).add(json.dumps(r["evaluation"], sort_keys=True))
    if len(set().union(*stats.values())) != 1:
        sys.exit("bench_report: the evaluation statistics differ between the runs")
    def median(v):
        v = sorted(v)
        return 0.5 * (v[(len(v) - 1) // 2] + v[len(v) // 2])

    # Speed-ups from the runs of the same round (a slow spell of the machine hits both), their
    # median over the rounds.
    base = seconds["1 process x 1 thread"]
    results = {}
    for label, s in seconds.items():
        over = seconds["mpirun -np 1 x 1 thread"] if label.startswith("mpirun") else base
        results[label] = {"real_time": median(s), "min_s": min(s), "max_s": max(s),
                          "flights_per_s": flights / median(s), "flights": flights, "unit": "s",
                          "speedup": median([b / x for b, x in zip(base, s)]),
                          "speedup_within": median([b / x for b, x in zip(over, s)])}
    return results


# The parts of a SIL flight (FlySil) by the functions that implement them; the rest is the loop's own
# bookkeeping (FlightLoop::Run, the fault hooks, the judging, the conversions, the set-up).
PARTS = [
    ("physics", r"^tvc::RocketSim::(Step|specific_force_B|thrust|tilt)\("),
    ("sensors", r"^tvc::(ImuModel::Sample|Barometer::Sample)\("),
    ("flight software", r"^tvc::fw::FlightComputer::Update\("),
    ("wind and turbulence", r"^tvc::WindField::Step\("),
    ("actuator", r"^tvc::GimbalActuator::(Step|Command)\("),
]


def profile_sil(bench):
    """Instructions per SIL flight to apogee and their split by part (callgrind inclusive costs)."""
    with tempfile.TemporaryDirectory() as d:
        out = os.path.join(d, "callgrind.out")
        subprocess.run(["valgrind", "--tool=callgrind", f"--callgrind-out-file={out}",
                        "--toggle-collect=tvc::FlySil*", bench,
                        "--benchmark_filter=^BM_SilFlightToApogee$", "--benchmark_min_time=0.3"],
                       check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
                       env=dict(os.environ, OMP_NUM_THREADS="1"))
        text = subprocess.run(["callgrind_annotate", "--threshold=100", "--inclusive=yes", out],
                              check=True, capture_output=True, text=True).stdout
        tree = subprocess.run(["callgrind_annotate", "--threshold=100", "--inclusive=yes",
                               "--tree=caller", out], check=True, capture_output=True, text=True).stdout
    inclusive = {}
    for line in text.splitlines():
        m = re.match(r"\s*([\d,]+) \([^)]*\)\s+\S*?:(.*?)(\s\[.*)?$", line)
        if m:
            inclusive.setdefault(m.group(2).strip(), int(m.group(1).replace(",", "")))
    calls = re.search(r"< .*BM_SilFlightToApogee.*\(([\d,]+)x\)", tree)
    flights = int(calls.group(1).replace(",", "")) if calls else 1

    def cost(pattern):
        return sum(v for k, v in inclusive.items() if re.search(pattern, k))

    total = cost(r"^tvc::FlySil\(")
    parts = {name: cost(pattern) / flights for name, pattern in PARTS}
    parts["bookkeeping"] = total / flights - sum(parts.values())
    return {"instructions_per_flight": total / flights, "flights": flights, "parts": parts}


def time_tuning(tool):
    """Wall seconds of the default tuning run."""
    import time
    with tempfile.TemporaryDirectory() as d:
        start = time.monotonic()
        r = subprocess.run([tool, "--objective", "tilt_rms", "--out", os.path.join(d, "tvc_gains.h")],
                           stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        seconds = time.monotonic() - start
    if r.returncode not in (0, 3):
        sys.exit(f"bench_report: the tuning run exited {r.returncode}")
    return {"wall_s": seconds, "exit": r.returncode}


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--bench", default="build/tests/tvc_bench")
    ap.add_argument("--tool", default="build/tuner/tvc-tune")
    ap.add_argument("--repetitions", type=int, default=5)
    ap.add_argument("--filter", default="")
    ap.add_argument("--mpi", action="store_true", help="also Monte Carlo throughput, 1/2 threads and processes")
    ap.add_argument("--flights", type=int, default=2000, help="flights per throughput run (--mpi)")
    ap.add_argument("--profile", action="store_true", help="also the SIL flight's instructions by part (valgrind)")
    ap.add_argument("--tune", action="store_true", help="also the default tuning run's wall time")
    ap.add_argument("--against", help="a previous OUT.json to compare with")
    ap.add_argument("-o", "--out", default="out/bench")
    a = ap.parse_args()

    figures, context = run_benchmarks(a.bench, a.repetitions, a.filter)
    throughput = evaluate_throughput(a.tool, a.flights, a.repetitions) if a.mpi else {}
    profile = profile_sil(a.bench) if a.profile else {}
    tuning = time_tuning(a.tool) if a.tune else {}
    report = {"machine": {"host": platform.node(), "cpus": context.get("num_cpus"),
                          "mhz": context.get("mhz_per_cpu"), "build": context.get("library_build_type")},
              "repetitions": a.repetitions, "benchmarks": figures, "throughput": throughput,
              "profile": profile, "tuning": tuning}
    old = json.load(open(a.against)) if a.against else None

    lines = [f"Benchmarks, median of {a.repetitions} repetitions ({report['machine']['cpus']} CPUs):", ""]
    head = "| benchmark | CPU time | wall time |" + (" new/old (CPU) |" if old else "")
    lines += [head, "|---|---|---|" + ("---|" if old else "")]
    for name, f in figures.items():
        row = f"| `{name}` | {f['cpu_time']:.4g} {f['unit']} | {f['real_time']:.4g} {f['unit']} |"
        if old:
            prev = old["benchmarks"].get(name)
            row += f" {f['cpu_time'] / prev['cpu_time']:.3f} |" if prev else " new |"
        lines.append(row)
    if throughput:
        lines += ["", f"Monte Carlo throughput (`tvc-tune evaluate --flights {a.flights} --stop apogee`, median of"
                  f" {a.repetitions} alternating rounds; identical statistics; "
                  "speed-ups are medians of the ratios within a round, against 1 process x 1 thread and, for"
                  " mpirun, against mpirun -np 1):", "",
                  "| run | flights/s | seconds (median, range) | speed-up | speed-up (mpirun -np 1) |",
                  "|---|---|---|---|---|"]
        for label, t in throughput.items():
            within = f"{t['speedup_within']:.2f}x" if label.startswith("mpirun") else ""
            lines.append(f"| {label} | {t['flights_per_s']:.0f} | {t['real_time']:.2f} ({t['min_s']:.2f}-{t['max_s']:.2f})"
                         f" | {t['speedup']:.2f}x | {within} |")
    if profile:
        n = profile["instructions_per_flight"]
        lines += ["", f"One SIL flight to apogee (`BM_SilFlightToApogee`, callgrind): {n / 1e6:.2f} M instructions", "",
                  "| part | M instructions | share |", "|---|---|---|"]
        for name, v in profile["parts"].items():
            lines.append(f"| {name} | {v / 1e6:.2f} | {100 * v / n:.1f} % |")
    if tuning:
        lines += ["", f"Default tuning run (`tvc-tune --objective tilt_rms`): {tuning['wall_s']:.1f} s wall"
                  f" (exit {tuning['exit']})"]
    os.makedirs(os.path.dirname(os.path.abspath(a.out)), exist_ok=True)
    with open(a.out + ".json", "w") as f:
        json.dump(report, f, indent=1)
    with open(a.out + ".md", "w") as f:
        f.write("\n".join(lines) + "\n")
    print("\n".join(lines))


if __name__ == "__main__":
    main()
