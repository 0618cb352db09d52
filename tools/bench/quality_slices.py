#!/usr/bin/env python3
"""Quality on the shared Princeton meshes, by slice and by category, beside humans.

    tools/bench/quality_slices.py [--build build] [--psb ../shared/psb] [--work DIR]
                                  [--jobs 2] [--sweep OPTION=V1,V2,...] [-- OPTIONS...]

Decomposes every mesh of PSB/off with `sealdec batch` (OPTIONS passed on; none = the
shipped defaults), scores each with `sealdec eval` (1 − Rand Index against every human
segmentation, averaged) and prints markdown: mean 1−RI per slice ("first 19", "added",
all 95) and per category (five meshes each), humans on the same meshes beside it, the
part count and how many parts fall below --min-part's default.

With --sweep, every value of one option is run, and a value is chosen on each slice and
reported on the other, so that no figure is reported on the meshes its choice was made
on. The slices and the human agreement come from PSB/README.md's table.
"""
import argparse
import json
import os
import re
import statistics
import subprocess
import sys

SLICES = ["first 19", "added"]


def psb_table(psb):
    rows = {}
    pattern = re.compile(r"\|\s*(\d+)\s*\|\s*(\w+)\s*\|\s*[\d,]+\s*\|\s*\d+\s*\|\s*([\d.]+)\s*\|\s*(first 19|added)")
    with open(os.path.join(psb, "README.md")) as f:
        for line in f:
            m = pattern.match(line)
            if m:
                rows[m.group(1)] = {"category": m.group(2), "human": float(m.group(3)), "slice": m.group(4)}
    if not rows:
        sys.exit(f"no mesh table in {psb}/README.md")
    return rows


def run_batch(sealdec, psb, out, jobs, options):
    cmd = [sealdec, "batch", os.path.join(psb, "off"), "-o", out, "--jobs", str(jobs), "--quiet"] + options
    subprocess.run(cmd, check=False, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    summary = json.load(open(os.path.join(out, "batch.json")))
    if summary["failed"]:
        sys.exit(f"{summary['failed']} meshes failed: see {out}/batch.json")
    scores = json.loads(subprocess.run([sealdec, "eval", "--batch", out, "--psb", psb, "--json"], check=True,
                                       capture_output=True, text=True).stdout)
    result = {}
    for entry in scores["meshes"]:
        mesh = os.path.basename(os.path.dirname(entry["candidate"]))
        report = json.load(open(os.path.join(out, mesh, "report.json")))
        volumes = [p["volume"] for p in report["parts"]]
        min_part = report["options"]["min_part"]
        small = sum(v < min_part * sum(volumes) for v in volumes)
        result[mesh] = {"ri": entry["rand_index"], "parts": len(volumes), "small": small}
    return result


def mean(values):
    return statistics.fmean(values) if values else float("nan")


def slice_means(result, table):
    means = {s: mean([r["ri"] for m, r in result.items() if table[m]["slice"] == s]) for s in SLICES}
    means["all"] = mean([r["ri"] for r in result.values()])
    return means


def print_tables(result, table):
    print("| slice | meshes | sealdec 1−RI | humans 1−RI | parts (mean) | parts below --min-part |")
    print("|---|---:|---:|---:|---:|---:|")
    for s in SLICES + ["all"]:
        ms = [m for m in result if s == "all" or table[m]["slice"] == s]
        print(f"| {s} | {len(ms)} | {mean([result[m]['ri'] for m in ms]):.3f} | "
              f"{mean([table[m]['human'] for m in ms]):.3f} | {mean([result[m]['parts'] for m in ms]):.1f} | "
              f"{sum(result[m]['small'] for m in ms)} |")
    print()
    print("| category | sealdec 1−RI | humans 1−RI | meshes (1−RI, parts) |")
    print("|---|---:|---:|---|")
    cats = sorted({t["category"] for t in table.values()})
    rows = []
    for c in cats:
        ms = sorted([m for m in result if table[m]["category"] == c], key=int)
        rows.append((mean([result[m]["ri"] for m in ms]), c, ms))
    for ri, c, ms in sorted(rows, reverse=True):
        detail = ", ".join(f"{m}: {result[m]['ri']:.2f}/{result[m]['parts']}" for m in ms)
        print(f"| {c} | {ri:.3f} | {mean([table[m]['human'] for m in ms]):.3f} | {detail} |")


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--build", default="build")
    ap.add_argument("--psb", default=os.path.join(os.path.dirname(__file__), "..", "..", "..", "shared", "psb"))
    ap.add_argument("--work", default="quality-work")
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--sweep", help="OPTION=V1,V2,...: run each value, choose on one slice, report on the other")
    ap.add_argument("options", nargs="*", help="sealdec options (after --)")
    args = ap.parse_args()
    sealdec = os.path.join(args.build, "tools", "sealdec")
    psb = os.path.normpath(args.psb)
    table = psb_table(psb)
    os.makedirs(args.work, exist_ok=True)
    if not args.sweep:
        result = run_batch(sealdec, psb, os.path.join(args.work, "defaults"), args.jobs, args.options)
        print_tables(result, table)
        return
    option, values = args.sweep.split("=", 1)
    runs = {}
    for v in values.split(","):
        out = os.path.join(args.work, f"{option.strip('-')}-{v}")
        runs[v] = slice_means(run_batch(sealdec, psb, out, args.jobs, args.options + [option, v]), table)
    print(f"| {option} | " + " | ".join(SLICES) + " | all |")
    print("|---:|" + "---:|" * (len(SLICES) + 1))
    for v, means in runs.items():
        print(f"| {v} | " + " | ".join(f"{means[s]:.3f}" for s in SLICES + ["all"]) + " |")
    print()
    for chosen_on, reported_on in [("first 19", "added"), ("added", "first 19")]:
        v = min(runs, key=lambda k: runs[k][chosen_on])
        print(f"chosen on {chosen_on}: {option} {v} ({runs[v][chosen_on]:.3f} there); "
              f"on {reported_on}: {runs[v][reported_on]:.3f}")


if __name__ == "__main__":
    main()
