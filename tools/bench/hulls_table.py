#!/usr/bin/env python3
"""Collision hulls on the paper's eight models against CoACD and V-HACD (docs/benchmarks.md).

For each model: `sealdec decompose N.off -o DIR --hulls [--convexity C] [--hull-vertices V] -q`
and the hull figures read from DIR/report.json: hull count, summed hull volume over the
input's, the least convex part, the parts left below the convexity target. The volumes at
64 vertices (the default), 256 (CoACD's max_ch_vertex) and exact hulls come from the same
parts. Wall time: median of --runs, the runs with and without convexity cuts alternating.

Usage: tools/bench/hulls_table.py SEALDEC [--psb DIR] [--runs 3] [--convexity C]
"""
import argparse, json, math, os, shutil, statistics, subprocess, tempfile, time

# ../shared/peers/README.md: CoACD 1.0.13 at its defaults on this machine class.
COACD = {91: (25, 1.069, 15.37), 120: (14, 1.150, 10.23), 131: (35, 1.062, 19.32), 153: (7, 1.060, 4.77),
         189: (30, 1.038, 24.45), 338: (18, 1.011, 29.47), 360: (2, 1.067, 1.61), 367: (8, 1.016, 10.66)}


def decompose(binary, mesh, out, extra):
    shutil.rmtree(out, ignore_errors=True)
    start = time.time()
    subprocess.run([binary, 'decompose', mesh, '-o', out, '--hulls', '-q'] + extra, check=True)
    seconds = time.time() - start
    with open(os.path.join(out, 'report.json')) as f:
        return seconds, json.load(f)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument('sealdec')
    ap.add_argument('--psb', default=os.path.join(os.path.dirname(__file__), '../../../shared/psb'))
    ap.add_argument('--runs', type=int, default=3)
    ap.add_argument('--convexity', default=None, help='--convexity for the sealdec runs (default: --hulls alone)')
    args = ap.parse_args()
    extra = ['--convexity', args.convexity] if args.convexity else []
    tmp = tempfile.mkdtemp(prefix='sealdec-hulls-')
    print('| mesh | hulls (CoACD) | vol ratio, 64 vertices | 256 | exact | CoACD | least convex part | '
          'parts below | s, plain parts | s, with convexity cuts | CoACD s |')
    print('|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|')
    rows = []
    for m, (coacd_hulls, coacd_volume, coacd_seconds) in COACD.items():
        mesh = os.path.join(args.psb, 'off', '%d.off' % m)
        plain, cut = [], []
        for _ in range(args.runs):
            plain.append(decompose(args.sealdec, mesh, os.path.join(tmp, 'a'), ['--convexity', '0'])[0])
            seconds, report = decompose(args.sealdec, mesh, os.path.join(tmp, 'b'), extra)
            cut.append(seconds)
        h = report['hulls']
        below = len(report.get('convexity', {}).get('parts_below', []))
        v256 = decompose(args.sealdec, mesh, os.path.join(tmp, 'c'), extra + ['--hull-vertices', '256'])[1]
        exact = decompose(args.sealdec, mesh, os.path.join(tmp, 'c'), extra + ['--hull-vertices', '0'])[1]
        row = dict(mesh=m, hulls=h['count'], v64=h['volume_over_input'],
                   v256=v256['hulls']['volume_over_input'], vexact=exact['hulls']['volume_over_input'],
                   least=h['least_convexity'], below=below, plain=statistics.median(plain),
                   cut=statistics.median(cut), coacd=(coacd_hulls, coacd_volume, coacd_seconds))
        rows.append(row)
        print('| %d | %d (%d) | %.3f | %.3f | %.3f | %.3f | %.2f | %d | %.2f | %.2f | %.2f |' % (
            m, row['hulls'], coacd_hulls, row['v64'], row['v256'], row['vexact'], coacd_volume, row['least'],
            below, row['plain'], row['cut'], coacd_seconds), flush=True)
    n = len(rows)
    mean = lambda key: sum(r[key] for r in rows) / n
    geo = lambda xs: math.exp(sum(math.log(x) for x in xs) / len(xs))
    print('| mean | %.1f (17.4) | %.3f | %.3f | %.3f | 1.059 | | | %.2f | %.2f | 14.48 |' % (
        mean('hulls'), mean('v64'), mean('v256'), mean('vexact'), mean('plain'), mean('cut')))
    print()
    print('models with no more hulls than CoACD: %d of %d; with a summed volume no larger (64 vertices): %d, '
          '(exact): %d' % (sum(r['hulls'] <= r['coacd'][0] for r in rows), n,
                           sum(r['v64'] <= r['coacd'][1] for r in rows), sum(r['vexact'] <= r['coacd'][1] for r in rows)))
    print('faster than CoACD, geometric mean: %.1fx with convexity cuts, %.1fx without' % (
        geo([r['coacd'][2] / r['cut'] for r in rows]), geo([r['coacd'][2] / r['plain'] for r in rows])))
    shutil.rmtree(tmp, ignore_errors=True)


if __name__ == '__main__':
    main()
