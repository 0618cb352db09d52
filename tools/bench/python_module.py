#!/usr/bin/env python3
"""The Python module's costs: two Python threads decomposing two meshes at once against one
after the other, and the module's overhead around the library's decompose() call.

    PYTHONPATH=build/python /usr/bin/python3 tools/bench/python_module.py [--runs R]
        [--threads T] [--meshes A.off B.off] [--cli build/tools/sealdec]

Meshes: the two given, else the built-in ant and table at resolution 100. Each mesh runs
with --threads T (default 1: one core each, so that two Python threads can use two cores
only if the GIL is free while the library works). Every figure is the median of R runs
(default 3), the variants alternating so that a change in the machine's load hits both
alike; outputs are compared part for part. The overhead is the call's wall time less the
library's own (Decomposition.seconds), for small and large meshes. With --cli, the same
two meshes also run as two `sealdec decompose` processes, one after the other and at once:
the speed-up two processes get on the machine as loaded at that moment, which is what two
threads can be held to on a machine shared with other work. Prints markdown.
"""
import argparse
import os
import statistics
import subprocess
import tempfile
import threading
import time

import numpy as np

import sealdec


def meshes(paths):
    if paths:
        return [(p, *sealdec.read_mesh(p)) for p in paths]
    return [(f"{n} (resolution 100)", *sealdec.shape(n, resolution=100)[1:3]) for n in ("ant", "table")]


def parts_of(d):
    return [(p.vertices.copy(), p.faces.copy()) for p in d.parts]


def same(a, b):
    return len(a) == len(b) and all(np.array_equal(x[0], y[0]) and np.array_equal(x[1], y[1]) for x, y in zip(a, b))


def sequential(work, threads):
    start = time.monotonic()
    results = [parts_of(sealdec.decompose(v, f, threads=threads)) for _, v, f in work]
    return time.monotonic() - start, results


def concurrent(work, threads):
    results = [None] * len(work)

    def run(i):
        results[i] = parts_of(sealdec.decompose(work[i][1], work[i][2], threads=threads))

    start = time.monotonic()
    pool = [threading.Thread(target=run, args=(i,)) for i in range(len(work))]
    for t in pool:
        t.start()
    for t in pool:
        t.join()
    return time.monotonic() - start, results


def cli_runs(cli, files, threads, together):
    commands = [[cli, "decompose", f, "-o", f + f".out{i}", "-q", "--threads", str(threads)]
                for i, f in enumerate(files)]
    start = time.monotonic()
    if together:
        for p in [subprocess.Popen(c) for c in commands]:
            if p.wait() != 0:
                raise SystemExit("sealdec decompose failed")
    else:
        for c in commands:
            subprocess.run(c, check=True)
    return time.monotonic() - start


def overhead(v, f, runs):
    walls, library, reads = [], [], []
    for _ in range(runs):
        start = time.monotonic()
        d = sealdec.decompose(v, f)
        walls.append(time.monotonic() - start)
        library.append(d.seconds)
        reads.append(d.report["seconds"]["read"])
    wall, lib = statistics.median(walls), statistics.median(library)
    return wall, lib, statistics.median(reads)


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--runs", type=int, default=3)
    parser.add_argument("--threads", type=int, default=1)
    parser.add_argument("--meshes", nargs=2)
    parser.add_argument("--cli", help="the sealdec executable, for the two-process baseline")
    args = parser.parse_args()
    work = meshes(args.meshes)
    scratch = tempfile.mkdtemp(prefix="sealdec-bench-")
    files = []
    for i, (_, v, f) in enumerate(work):
        files.append(os.path.join(scratch, f"mesh{i}.off"))
        sealdec.write_mesh(files[-1], v, f)
    times = {"threads, one after the other": [], "two Python threads": [], "processes, one after the other": [],
             "two processes": []}
    for _ in range(args.runs):
        t, a = sequential(work, args.threads)
        times["threads, one after the other"].append(t)
        t, b = concurrent(work, args.threads)
        times["two Python threads"].append(t)
        assert all(same(x, y) for x, y in zip(a, b)), "two threads gave other parts than one after the other"
        if args.cli:
            times["processes, one after the other"].append(cli_runs(args.cli, files, args.threads, False))
            times["two processes"].append(cli_runs(args.cli, files, args.threads, True))
    names = " + ".join(f"{n} ({len(f):,} faces)" for n, _, f in work)
    m = {k: statistics.median(v) for k, v in times.items() if v}
    print(f"{names}, {args.threads} thread(s) each, medians of {args.runs}, load average "
          f"{os.getloadavg()[0]:.1f} on {os.cpu_count()} cores\n")
    print("| | one after the other | at once | speed-up |\n|---|---:|---:|---:|")
    print(f"| Python threads (sealdec.decompose) | {m['threads, one after the other']:.2f} s | "
          f"{m['two Python threads']:.2f} s | {m['threads, one after the other'] / m['two Python threads']:.2f}x |")
    if args.cli:
        print(f"| processes (sealdec decompose, read and write included) | "
              f"{m['processes, one after the other']:.2f} s | {m['two processes']:.2f} s | "
              f"{m['processes, one after the other'] / m['two processes']:.2f}x |")
    print()
    print("| mesh | faces | call (wall) | library's decompose() | overhead | of which arrays in |")
    print("|---|---:|---:|---:|---:|---:|")
    small = sealdec.shape("dumbbell", resolution=24)
    for name, v, f in [("dumbbell (resolution 24)", small.vertices, small.faces)] + work:
        wall, lib, read = overhead(v, f, args.runs)
        print(f"| {name} | {len(f):,} | {wall * 1000:.1f} ms | {lib * 1000:.1f} ms | {(wall - lib) * 1000:.1f} ms "
              f"({(wall - lib) / wall:.1%}) | {read * 1000:.2f} ms |")


if __name__ == "__main__":
    main()
