#!/usr/bin/env python3
"""Mean hull count and summed hull volume over the input's, for several --convexity values.

For each value C and each mesh: `sealdec decompose MESH -o DIR --hulls --convexity C -q`,
read from DIR/report.json. This is how `--hulls` chose its convexity (docs/benchmarks.md).

Usage: tools/bench/hulls_sweep.py SEALDEC --psb DIR --meshes "2 22 ..." --values "0 0.7 0.8"
"""
import argparse, json, os, shutil, subprocess, tempfile


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument('sealdec')
    ap.add_argument('--psb', default=os.path.join(os.path.dirname(__file__), '../../../shared/psb'))
    ap.add_argument('--meshes', required=True, help='mesh ids, space-separated')
    ap.add_argument('--values', required=True, help='--convexity values, space-separated')
    args = ap.parse_args()
    meshes, out = args.meshes.split(), os.path.join(tempfile.mkdtemp(prefix='sealdec-sweep-'), 'out')
    print('| C | hulls | vol ratio (64 vertices) |\n|---|---:|---:|')
    for c in args.values.split():
        hulls = volume = 0
        for m in meshes:
            shutil.rmtree(out, ignore_errors=True)
            subprocess.run([args.sealdec, 'decompose', os.path.join(args.psb, 'off', m + '.off'), '-o', out, '--hulls',
                            '-q', '--convexity', c], check=True, stderr=subprocess.DEVNULL)
            with open(os.path.join(out, 'report.json')) as f:
                h = json.load(f)['hulls']
            hulls += h['count']
            volume += h['volume_over_input']
        print('| %s | %.1f | %.3f |' % (c, hulls / len(meshes), volume / len(meshes)), flush=True)
    shutil.rmtree(os.path.dirname(out), ignore_errors=True)


if __name__ == '__main__':
    main()
