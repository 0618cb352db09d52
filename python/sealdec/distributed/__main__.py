"""python3 -m sealdec.distributed LIST_OR_DIR -o OUTDIR [--scheduler ADDRESS | --local N] [options]

``sealdec batch`` on a Dask cluster (see sealdec.distributed): the same options for each
mesh, the same output folders, the same table and OUTDIR/batch.json, and the same exit
statuses: 0 when every mesh succeeded, 1 when one failed, 20 when cancelled (Ctrl-C), and
the error's status when the batch could not start (2 for a bad option, 5 for an output
folder sealdec may not write, ...).
"""

from __future__ import annotations

import argparse
import os
import sys

import sealdec
from sealdec import distributed as sd


def _proxies(text: str):
    return text if text == "auto" else int(text) if text.isdigit() else text


def parser() -> argparse.ArgumentParser:
    defaults = sealdec.default_options()
    p = argparse.ArgumentParser(
        prog="python3 -m sealdec.distributed",
        description="Decompose many meshes on a Dask cluster: one output folder per mesh (OUTDIR/<stem>/), a "
                    "summary table and OUTDIR/batch.json, as `sealdec batch` writes them; exits 1 if any mesh failed.")
    p.add_argument("source", metavar="LIST_OR_DIR",
                   help="a folder of meshes (.off .obj .ply .stl) or a text file of mesh paths, one a line")
    p.add_argument("-o", "--output", required=True, metavar="OUTDIR",
                   help="output folder: new, empty or an earlier batch output of sealdec's (replaced as a whole)")
    where = p.add_mutually_exclusive_group()
    where.add_argument("--scheduler", metavar="ADDRESS",
                       help="a running Dask scheduler, e.g. tcp://host:8786 (start one with `dask scheduler`)")
    where.add_argument("--local", type=int, metavar="N",
                       help="a LocalCluster of N single-threaded worker processes on this machine "
                            "(default without --scheduler: one per core)")
    p.add_argument("--threads", type=int, default=0,
                   help="threads of each mesh's run (0 = the worker machine's cores shared among its task slots)")
    p.add_argument("--parts", type=int, default=defaults["parts"],
                   help="exactly N parts where the shape allows (0 = the default stopping rule)")
    p.add_argument("--max-parts", type=int, default=defaults["max_parts"], help="at most N parts (0 = no bound)")
    p.add_argument("--min-part", type=float, default=defaults["min_part"],
                   help="no cut leaves a part below this fraction of its solid's volume (default %(default)s)")
    p.add_argument("--min-score", type=float, default=defaults["min_score"],
                   help="the default stopping rule: cut while a candidate's score reaches this "
                        "(default %(default)s)")
    p.add_argument("--candidates", type=int, default=defaults["candidates"],
                   help="cut each part along this many of its most concave boundaries and keep the "
                        "best-scoring cut (default %(default)s)")
    p.add_argument("--neck-saliency", type=float, default=defaults["neck_saliency"],
                   help="also cut parts at necks whose cross-section is at most 1 - S of the widest on their "
                        "narrower side; 0 = region boundaries only (default %(default)s)")
    p.add_argument("--convexity", type=float, default=defaults["convexity"],
                   help="cut parts below this fraction of their convex hull's volume further; 0 = off "
                        "(default %(default)s)")
    p.add_argument("--proxies", type=_proxies, default=defaults["proxies"],
                   help="VSA proxies for the regions: a count or 'auto' (default %(default)s)")
    p.add_argument("--metric", choices=["l21", "l2"], default=defaults["metric"],
                   help="VSA metric: l21 (normals) or l2 (distances) (default %(default)s)")
    p.add_argument("--surface-boundary", choices=["free", "regions"], default=defaults["surface_boundary"],
                   help="where a cut may meet the surface (default %(default)s)")
    p.add_argument("--lambda", dest="lambda_", metavar="LAMBDA", type=float, default=defaults["lambda_"],
                   help="weight of the cut-area term (default %(default)s)")
    p.add_argument("--concavity", type=float, default=defaults["concavity"],
                   help="concave when alpha is below this, in units of pi, in (0, 2) (default %(default)s)")
    p.add_argument("--tet-quality", type=float, default=defaults["tet_quality"],
                   help="TetGen radius-edge bound (-q); 0 = none (default %(default)s)")
    p.add_argument("--max-tet-volume", type=float, default=defaults["max_tet_volume"],
                   help="TetGen maximum tet volume (-a); 0 = none (default %(default)s)")
    p.add_argument("--no-smooth", action="store_true", help="leave the cut surfaces as the tets make them")
    p.add_argument("--exact-cuts", action="store_true",
                   help="cut every sub-mesh by the exact min cut (by default one of more than a million tets "
                        "gets the multilevel banded cut)")
    p.add_argument("--repair", default=defaults["repair"], metavar="MODE",
                   help="repair a surface TetGen cannot take: never, auto, voxel, always, thicken or thicken=T "
                        "(default %(default)s; see `sealdec batch --help`)")
    p.add_argument("--max-memory", metavar="SIZE", default=defaults["max_memory"],
                   help="refuse a mesh whose estimated peak memory is above this: bytes or 512M, 8G; 0 or 'none' "
                        "= no limit; default: the worker machine's memory")
    p.add_argument("--force", action="store_true",
                   help="write into an output folder that holds files sealdec did not write (they are left alone)")
    p.add_argument("-q", "--quiet", action="store_true", help="no summary table on stdout")
    return p


def _progress_line(done: int, total: int, outcome: dict) -> None:
    """What `sealdec batch` shows a person watching."""
    print(f"\rsealdec: {done} of {total} meshes done", end="", file=sys.stderr, flush=True)


def _named_once(mesh: str, message: str) -> str:
    return message if message.startswith(mesh) else f"{mesh}: {message}"


def print_table(summary: dict) -> None:
    """The table `sealdec batch` prints."""
    results = summary["results"]
    names = [os.path.basename(r["mesh"]) for r in results]
    width = max([4] + [len(n) for n in names])
    print(f"{'mesh':<{width}} {'faces':>9} {'parts':>6} {'seconds':>9}  status")
    for name, r in zip(names, results):
        status = r["status"] if r["status"] != "failed" else f"failed: {r['error']}"
        print(f"{name:<{width}} {r['faces']:>9} {r['parts']:>6} {r['seconds']:>9.3f}  {status}")
    print(f"{summary['meshes']} meshes, {summary['succeeded']} ok, {summary['failed']} failed, "
          f"{summary['cancelled']} cancelled, {summary['seconds']:.3f} s -> "
          f"{os.path.join(summary['output'], 'batch.json')}")


def report(summary: dict) -> None:
    """Warnings and errors on stderr, as `sealdec batch` prints them."""
    for r in summary["results"]:
        for w in r["warnings"]:
            print(f"sealdec: warning: {w}", file=sys.stderr)
        if r["status"] == "failed":
            print(f"sealdec: error: {_named_once(r['mesh'], r['message'])}", file=sys.stderr)


def main(argv=None) -> int:
    args = parser().parse_args(argv)
    options = {k: getattr(args, k) for k in ("parts", "max_parts", "min_part", "min_score", "candidates",
                                             "neck_saliency", "convexity", "proxies", "metric", "surface_boundary", "lambda_",
                                             "concavity", "tet_quality", "max_tet_volume", "no_smooth",
                                             "exact_cuts", "repair", "max_memory")}
    try:
        if args.scheduler:
            client = sd.distributed.Client(args.scheduler, set_as_default=False)
        else:
            client = sd.local_client(args.local if args.local is not None else max(1, len(os.sched_getaffinity(0))))
    except sealdec.Error as e:
        print(f"sealdec: error: {e}", file=sys.stderr)
        return e.exit_status
    except OSError as e:  # no scheduler at that address: the option names nothing usable
        print(f"sealdec: error: --scheduler {args.scheduler}: {e}", file=sys.stderr)
        return sealdec.InvalidArgumentError.exit_status
    cluster = client.cluster if args.scheduler is None else None
    try:
        summary = sd.decompose_many(args.source, args.output, client, force=args.force, threads=args.threads,
                                    progress=_progress_line if not args.quiet and sys.stderr.isatty() else None,
                                    **options)
        if not args.quiet and sys.stderr.isatty():
            print(file=sys.stderr)
    except sealdec.CancelledError as e:
        print(f"sealdec: cancelled: {e}", file=sys.stderr)
        return e.exit_status
    except sealdec.Error as e:
        print(f"sealdec: error: {e}", file=sys.stderr)
        return e.exit_status
    finally:
        client.close()
        if cluster is not None:
            cluster.close()
    report(summary)
    if not args.quiet:
        print_table(summary)
    return 1 if summary["failed"] else 0


if __name__ == "__main__":
    sys.exit(main())
