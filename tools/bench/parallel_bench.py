#!/usr/bin/env python3
"""What a second core buys: the stages after TetGen with 1 and 2 threads on single
meshes (outputs compared byte for byte), and `sealdec batch` throughput over the shared
meshes with --jobs 1 and --jobs 2.

    tools/bench/parallel_bench.py [--build build] [--work DIR] [--runs R]
                                  [--meshes PATH ...] [--no-batch]

Every figure is the median of R runs (default 3), the two variants alternating so that
a change in the machine's load hits both alike. Prints markdown tables for the README.
"""
import argparse
import filecmp
import json
import os
import statistics
import subprocess
import sys
import time

AFTER_TETGEN = ["decompose", "repair", "smooth", "extract"]


def run(cmd):
    start = time.monotonic()
    proc = subprocess.run(cmd, capture_output=True, text=True)
    if proc.returncode != 0:
        sys.exit(f"failed ({proc.returncode}): {' '.join(cmd)}\n{proc.stderr[-2000:]}")
    return time.monotonic() - start


def same_outputs(a, b):
    names = sorted(n for n in os.listdir(a) if n.endswith(".obj") or n == "faces.seg")
    return names == sorted(n for n in os.listdir(b) if n.endswith(".obj") or n == "faces.seg") and all(
        filecmp.cmp(os.path.join(a, n), os.path.join(b, n), shallow=False) for n in names)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    root = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
    shared = os.path.join(os.path.dirname(root), "shared", "psb", "off")
    ap.add_argument("--build", default=os.path.join(root, "build"))
    ap.add_argument("--work", default=os.path.join(os.environ.get("TMPDIR", "/tmp"), "sealdec-parallel"))
    ap.add_argument("--runs", type=int, default=3)
    ap.add_argument("--meshes", nargs="*", default=[f"{shared}/{m}.off" for m in ("189", "338", "22", "302")])
    ap.add_argument("--no-batch", action="store_true")
    args = ap.parse_args()
    sealdec = os.path.join(args.build, "tools", "sealdec")
    os.makedirs(args.work, exist_ok=True)

    print("| mesh | faces | parts | after TetGen, 1 thread s | 2 threads s | speedup | TetGen s | outputs identical |")
    print("|---|---:|---:|---:|---:|---:|---:|:---:|")
    for mesh in args.meshes:
        name = os.path.splitext(os.path.basename(mesh))[0]
        after = {1: [], 2: []}
        tetgen = []
        for _ in range(args.runs):
            for threads in (1, 2):
                out = os.path.join(args.work, f"{name}-t{threads}")
                run([sealdec, "decompose", mesh, "-o", out, "-q", "--threads", str(threads)])
                report = json.load(open(os.path.join(out, "report.json")))
                after[threads].append(sum(report["seconds"][s] for s in AFTER_TETGEN))
                tetgen.append(report["seconds"]["tetrahedralize"])
        identical = same_outputs(os.path.join(args.work, f"{name}-t1"), os.path.join(args.work, f"{name}-t2"))
        one, two = statistics.median(after[1]), statistics.median(after[2])
        print(f"| {name} | {report['input']['faces']:,} | {len(report['parts'])} | {one:.2f} | {two:.2f} |"
              f" {one / two:.2f} | {statistics.median(tetgen):.2f} | {'yes' if identical else 'NO'} |")

    if args.no_batch:
        return
    walls = {1: [], 2: []}
    for _ in range(args.runs):
        for jobs in (1, 2):
            walls[jobs].append(run([sealdec, "batch", shared, "-o", os.path.join(args.work, f"batch-j{jobs}"), "-q",
                                    "--jobs", str(jobs), "--threads", "2"]))
    identical = all(same_outputs(os.path.join(args.work, "batch-j1", d), os.path.join(args.work, "batch-j2", d))
                    for d in os.listdir(os.path.join(args.work, "batch-j1"))
                    if os.path.isdir(os.path.join(args.work, "batch-j1", d)))
    one, two = statistics.median(walls[1]), statistics.median(walls[2])
    print()
    print("| batch over the shared meshes | --jobs 1 s | --jobs 2 s | throughput ratio | outputs identical |")
    print("|---|---:|---:|---:|:---:|")
    meshes = sum(1 for n in os.listdir(shared) if n.endswith(".off"))
    print(f"| {meshes} meshes of {shared} | {one:.1f} | {two:.1f} | {one / two:.2f} |"
          f" {'yes' if identical else 'NO'} |")


if __name__ == "__main__":
    main()
