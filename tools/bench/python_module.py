#!/usr/bin/env python3
"""The Python module's costs: two Python threads decomposing two meshes at once against one
after the other, and the module's overhead around the library's decompose() call.

    PYTHONPATH=build/python /usr/bin/python3 tools/bench/python_module.py [--runs R]
        [--threads T] [--meshes A.off B.off]

Meshes: the two given, else the built-in ant and table at resolution 100. Each mesh runs
with --threads T (default 1: one core each, so that two Python threads can use two cores
only if the GIL is free while the library works). Every figure is the median of R runs
(default 3), the variants alternating so that a change in the machine's load hits both
alike; outputs are compared part for part. The overhead is the call's wall time less the
library's own (Decomposition.seconds), for small and large meshes. Prints markdown.
"""
import argparse
import statistics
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
    args = parser.parse_args()
    work = meshes(args.meshes)
    seq, con = [], []
    for _ in range(args.runs):
        t, a = sequential(work, args.threads)
        seq.append(t)
        t, b = concurrent(work, args.threads)
        con.append(t)
        assert all(same(x, y) for x, y in zip(a, b)), "two threads gave other parts than one after the other"
    names = " + ".join(f"{n} ({len(f):,} faces)" for n, _, f in work)
    s, c = statistics.median(seq), statistics.median(con)
    print(f"| meshes | threads each | one after the other | two Python threads | speed-up |\n|---|---:|---:|---:|---:|")
    print(f"| {names} | {args.threads} | {s:.2f} s | {c:.2f} s | {s / c:.2f}x |")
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
