#!/usr/bin/env python3
"""What a second core buys: the stages after TetGen with 1 and 2 threads on single
meshes (outputs compared byte for byte), and `sealdec batch` throughput over the shared
meshes with --jobs 1 and with --jobs 2 in worker processes and in threads.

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
    # One mesh at a time with both threads, then two at a time in worker processes (the
    # default) and in threads of one process.
    variants = {"j1": ["--jobs", "1", "--threads", "2", "--workers", "threads"],
                "j2-processes": ["--jobs", "2", "--workers", "processes"],
                "j2-threads": ["--jobs", "2", "--workers", "threads"]}
    walls = {name: [] for name in variants}
    for _ in range(args.runs):
        for name, options in variants.items():
            walls[name].append(run([sealdec, "batch", shared, "-o", os.path.join(args.work, f"batch-{name}"), "-q"]
                                   + options))
    base = os.path.join(args.work, "batch-j1")
    meshes = sum(1 for n in os.listdir(shared) if n.endswith(".off"))
    one = statistics.median(walls["j1"])
    print()
    print(f"| batch over the {meshes} meshes of {shared} | s | throughput over --jobs 1 | outputs identical |")
    print("|---|---:|---:|:---:|")
    for name, options in variants.items():
        identical = all(same_outputs(os.path.join(base, d), os.path.join(args.work, f"batch-{name}", d))
                        for d in os.listdir(base) if os.path.isdir(os.path.join(base, d)))
        wall = statistics.median(walls[name])
        print(f"| `{' '.join(options)}` | {wall:.1f} | {one / wall:.2f} | {'yes' if identical else 'NO'} |")

if __name__ == "__main__":
    main()
