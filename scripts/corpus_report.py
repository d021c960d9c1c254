#!/usr/bin/env python3
"""Tunes every airframe of the tuning corpus (data/corpus.txt) with the plain tuning command and
measures the result, for docs/CORPUS.md.

    /usr/bin/python3 scripts/corpus_report.py [--tool build/tuner/tvc-tune] [--write]
        [--threads-check] [--flights 200] [--only NAME] [-o out/corpus]

For each airframe, as a team would run it on a clean clone: `tvc-tune --objective tilt_rms
--airframe A --out H` (the default airframe starts from firmware/reference/tvc_gains.h, the header
a clean clone carries; every other airframe from its own figures, as the plain command does when
the committed header was made for another rocket). It records the exit status, the wall time, the
start and tuned validation scores, the tuned margins at the three conditions, and the robustness
table (`tvc-tune robustness`, --flights per row, seed 77) of the tuned header against the start
header (the start gains with the airframe's figures: the same command with --max-evals 1
--force). --threads-check tunes again on one thread and compares the headers byte for byte.
--write copies each tuned header over the committed one named in data/corpus.txt.

Writes OUT.json (every figure) and OUT.md (the tables); exits 1 when a tuning did not exit 0, a
tuned header misses the margins, the 1- and 2-thread headers differ, or a robustness row of a
tuned header is more than 3 % worse than a start that meets the margins.
"""
import argparse
import json
import os
import shutil
import subprocess
import sys
import tempfile
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def read_corpus():
    entries = []
    with open(os.path.join(ROOT, "data", "corpus.txt")) as f:
        for line in f:
            line = line.split("#", 1)[0].strip()
            if line:
                airframe, header = line.split()
                entries.append((airframe, header))
    return entries


def run(cmd):
    t0 = time.monotonic()
    p = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    return p.returncode, time.monotonic() - t0, p.stdout


def tune(tool, airframe, out, extra):
    cmd = [tool, "--objective", "tilt_rms", "--airframe", airframe, "--out", out,
           "--report", out + ".json"] + extra
    if os.path.basename(airframe) == "default.toml":
        cmd += ["--gains", os.path.join(ROOT, "firmware", "reference", "tvc_gains.h")]
    rc, seconds, text = run(cmd)
    report = json.load(open(out + ".json")) if os.path.exists(out + ".json") else None
    return rc, seconds, text, report


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--tool", default=os.path.join(ROOT, "build", "tuner", "tvc-tune"))
    ap.add_argument("--write", action="store_true")
    ap.add_argument("--threads-check", action="store_true")
    ap.add_argument("--flights", type=int, default=200)
    ap.add_argument("--only")
    ap.add_argument("-o", "--out", default=os.path.join(ROOT, "out", "corpus"))
    args = ap.parse_args()
    os.makedirs(os.path.dirname(os.path.abspath(args.out)), exist_ok=True)
    work = tempfile.mkdtemp(prefix="corpus-")
    results = []
    ok = True
    for airframe_rel, header_rel in read_corpus():
        name = os.path.splitext(os.path.basename(airframe_rel))[0]
        if args.only and args.only != name:
            continue
        airframe = os.path.join(ROOT, "data", airframe_rel)
        tuned = os.path.join(work, name + "_gains.h")
        start = os.path.join(work, name + "_start.h")
        rc, seconds, text, rep = tune(args.tool, airframe, tuned, [])
        r = {"airframe": airframe_rel, "exit": rc, "seconds": round(seconds, 2), "output": text}
        print(f"{name}: exit {rc} in {seconds:.1f} s", flush=True)
        if rep:
            r["evaluations"] = rep["evaluations"]
            r["start_from"] = rep.get("start_from")
            r["start_meets_margins"] = rep.get("start_meets_margins")
            r["start"] = rep["start"]
            r["best"] = rep["best"]
            if "validation" in rep:
                r["validation_start"] = rep["validation"]["start"]
                r["validation_best"] = rep["validation"]["best"]
                r["failures_best"] = rep["validation"]["best_evaluation"]["failures"]
            r["margins"] = rep["margins"]["best"]
            r["diagnosis"] = rep.get("diagnosis", [])
        if rc != 0 or not rep or not rep["margins"]["best"]["meets_limits"]:
            ok = False
            results.append(r)
            continue
        if args.threads_check:
            one = os.path.join(work, name + "_1thread.h")
            rc1, _, _, _ = tune(args.tool, airframe, one, ["--threads", "1"])
            r["same_bytes_1_and_2_threads"] = rc1 == 0 and open(one, "rb").read() == open(
                tuned, "rb").read()
            ok = ok and r["same_bytes_1_and_2_threads"]
        rc_s, _, _, _ = tune(args.tool, airframe, start, ["--max-evals", "1", "--force"])
        rob = os.path.join(work, name + "_robustness.json")
        rc_r, rob_s, _ = run([args.tool, "robustness", "--airframe", airframe, "--gains", tuned,
                              "--against", start, "--flights", str(args.flights), "--seed", "77",
                              "--report", rob])
        if rc_r == 0:
            j = json.load(open(rob))
            rows = []
            for row in j["rows"]:
                a, b = row["gains"], row["against"]
                diff = 100.0 * (a["tilt_rms_deg"]["mean"] / b["tilt_rms_deg"]["mean"] - 1.0)
                rows.append({"group": row["group"], "change": row["change"],
                             "tuned_mean": a["tilt_rms_deg"]["mean"],
                             "tuned_p95": a["tilt_rms_deg"]["p95"], "tuned_failures": a["failures"],
                             "start_mean": b["tilt_rms_deg"]["mean"],
                             "start_p95": b["tilt_rms_deg"]["p95"], "start_failures": b["failures"],
                             "difference_percent": diff})
            worst = max(rows, key=lambda x: x["difference_percent"])
            r["robustness"] = rows
            r["robustness_seconds"] = round(rob_s, 1)
            r["worst_row"] = worst
            if r.get("start_meets_margins") and (
                    worst["difference_percent"] > 3.0 or
                    any(x["tuned_failures"] > x["start_failures"] for x in rows)):
                ok = False
        else:
            ok = False
            r["robustness_error"] = True
        if args.write:
            shutil.copyfile(tuned, os.path.join(ROOT, "data", header_rel))
        results.append(r)
    json.dump(results, open(args.out + ".json", "w"), indent=1)
    with open(args.out + ".md", "w") as md:
        md.write("| airframe | exit | wall s | evals | start val. deg | tuned val. deg | "
                 "rail exit PM / DM / GM | max q PM / DM / GM | burnout PM / DM / GM | "
                 "worst robustness row (tuned vs start) | 1 and 2 threads |\n")
        md.write("|---|---|---|---|---|---|---|---|---|---|---|\n")
        for r in results:
            cells = [r["airframe"], str(r["exit"]), f"{r['seconds']:.1f}",
                     str(r.get("evaluations", ""))]
            cells.append(f"{r['validation_start']:.3f}" + ("" if r.get("start_meets_margins")
                                                           else " (misses margins)")
                         if "validation_start" in r else "")
            cells.append(f"{r['validation_best']:.3f}" if "validation_best" in r else "")
            for c in r.get("margins", {}).get("conditions", []):
                cells.append(f"{c['phase_margin_deg']:.1f} deg / {c['delay_margin_ms']:.1f} ms / "
                             f"+{c['gain_margin_db']:.1f} -{c['gain_margin_low_db']:.1f} dB")
            while len(cells) < 9:
                cells.append("")
            w = r.get("worst_row")
            cells.append(f"{w['group']} {w['change']}: {w['tuned_mean']:.3f} vs "
                         f"{w['start_mean']:.3f} ({w['difference_percent']:+.1f} %)" if w else "")
            same = r.get("same_bytes_1_and_2_threads")
            cells.append("" if same is None else ("same bytes" if same else "DIFFER"))
            md.write("| " + " | ".join(cells) + " |\n")
        for r in results:
            if r.get("robustness"):
                md.write(f"\n{r['airframe']} (tilt RMS mean / p95, deg, {args.flights} flights "
                         "per row, seed 77):\n\n| change | start | tuned | tuned vs start |\n"
                         "|---|---|---|---|\n")
                for x in r["robustness"]:
                    md.write(f"| {x['group']} {x['change']} | {x['start_mean']:.3f} / "
                             f"{x['start_p95']:.3f} ({x['start_failures']} failures) | "
                             f"{x['tuned_mean']:.3f} / {x['tuned_p95']:.3f} "
                             f"({x['tuned_failures']} failures) | "
                             f"{x['difference_percent']:+.1f} % |\n")
    print(open(args.out + ".md").read())
    shutil.rmtree(work, ignore_errors=True)
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
