#!/usr/bin/env python3
"""Seconds per stage and peak memory of `sealdec decompose` on large inputs, beside the
floor: TetGen alone on the same input with the same switches (sealdec_tetgen_floor).

    tools/bench/large_meshes.py [--build build] [--work DIR] [--threads N] [--runs R]
                                [--mesh PATH:LEVELS ...]

The inputs are shared benchmark meshes refined by 1-to-4 midpoint subdivision
(sealdec_subdivide), which keeps their surface exactly; the default is the Ant (Princeton
91) at 1, 2 and 3 levels: 69k, 276k and 1.1M faces (level 0 is the mesh itself). Each figure is the median of R runs
(default 1); every run is its own process, so its peak resident memory (/usr/bin/time -v)
is its own. Prints a markdown table for the README.
"""
import argparse
import json
import os
import re
import statistics
import subprocess
import sys

STAGES = ["read", "segment", "check", "tetrahedralize", "decompose", "repair", "smooth", "extract", "write"]


def timed(cmd):
    """Runs cmd under /usr/bin/time -v; returns (stdout, wall seconds, peak MB)."""
    proc = subprocess.run(["/usr/bin/time", "-v"] + cmd, capture_output=True, text=True)
    if proc.returncode != 0:
        sys.exit(f"failed ({proc.returncode}): {' '.join(cmd)}\n{proc.stderr[-2000:]}")
    wall = re.search(r"Elapsed \(wall clock\) time \(h:mm:ss or m:ss\): (\S+)", proc.stderr).group(1)
    parts = [float(x) for x in wall.split(":")]
    seconds = sum(p * 60 ** i for i, p in enumerate(reversed(parts)))
    peak_kb = int(re.search(r"Maximum resident set size \(kbytes\): (\d+)", proc.stderr).group(1))
    return proc.stdout, seconds, peak_kb / 1024.0


def seconds(s):
    """Two decimals for the figures near a second, one above ten."""
    return f"{s:.2f}" if s < 10 else f"{s:.1f}"


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    root = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
    ap.add_argument("--build", default=os.path.join(root, "build"))
    ap.add_argument("--work", default=os.path.join(os.environ.get("TMPDIR", "/tmp"), "sealdec-large"))
    ap.add_argument("--threads", type=int, default=0, help="decompose --threads (0 = all cores)")
    ap.add_argument("--runs", type=int, default=1)
    ap.add_argument("--mesh", action="append", help="PATH:LEVELS, e.g. ../shared/psb/off/91.off:3")
    args = ap.parse_args()
    shared = os.path.join(os.path.dirname(root), "shared", "psb", "off")
    meshes = args.mesh or [f"{shared}/91.off:{n}" for n in (1, 2, 3)]
    tools = os.path.join(args.build, "tools")
    os.makedirs(args.work, exist_ok=True)

    rows = []
    for spec in meshes:
        path, levels = spec.rsplit(":", 1)
        name = f"{os.path.splitext(os.path.basename(path))[0]}-x{levels}"
        big = os.path.join(args.work, name + ".off")
        if not os.path.exists(big):
            subprocess.run([os.path.join(tools, "sealdec_subdivide"), path, big, levels], check=True,
                           capture_output=True)
        floor_runs, runs = [], []
        for _ in range(args.runs):
            out, _, peak = timed([os.path.join(tools, "sealdec_tetgen_floor"), big, "--json"])
            floor = json.loads(out)
            floor_runs.append((floor["seconds"], peak, floor["tets"]))
            outdir = os.path.join(args.work, name + "-out")
            _, wall, peak = timed([os.path.join(tools, "sealdec"), "decompose", big, "-o", outdir, "-q",
                                   "--threads", str(args.threads)])
            report = json.load(open(os.path.join(outdir, "report.json")))
            runs.append((wall, peak, report))
        med = lambda xs: statistics.median(xs)
        report = runs[0][2]
        row = {
            "mesh": name,
            "faces": report["input"]["faces"],
            "tets": report["stats"]["tets"],
            "parts": len(report["parts"]),
            "floor_s": med([r[0] for r in floor_runs]),
            "floor_mb": med([r[1] for r in floor_runs]),
            "wall_s": med([r[0] for r in runs]),
            "peak_mb": med([r[1] for r in runs]),
            "stages": {s: med([r[2]["seconds"].get(s, 0.0) for r in runs]) for s in STAGES},
            "repair_rounds": report["stats"]["repair_rounds"],
        }
        rows.append(row)
        print(json.dumps(row), file=sys.stderr)

    print("| mesh | faces | tets | parts | " + " | ".join(f"{s} s" for s in STAGES) +
          " | total s | TetGen alone s | total / TetGen | peak MB | TetGen alone MB |")
    print("|---|" + "---:|" * (3 + len(STAGES) + 5))
    for r in rows:
        st = r["stages"]
        print(f"| {r['mesh']} | {r['faces']:,} | {r['tets']:,} | {r['parts']} | " +
              " | ".join(f"{st[s]:.2f}" for s in STAGES) +
              f" | {seconds(r['wall_s'])} | {seconds(r['floor_s'])} | {r['wall_s'] / r['floor_s']:.2f} |"
              f" {r['peak_mb']:,.0f} | {r['floor_mb']:,.0f} |")


if __name__ == "__main__":
    main()
