#!/usr/bin/env python3
"""Summarizes bench_traverse tables: geometric mean over scenes of each kernel's ratio to Embree.

usage: summarize.py RAW.md [RAW2.md ...] [--ref default|robust] [--per-scene KERNEL]

Each RAW.md is bench_traverse's stdout (one markdown row per scene, ray set and kernel, with the
columns "x Embree default" and "x Embree robust" measured in the same run). Prints one markdown
table: kernel rows, ray-set columns, "geomean (min-max)" over the scenes. With --per-scene, one row
per scene for that kernel instead. Several files are read as one table (e.g. two halves of a run).
"""
import argparse
import collections
import math
import sys


def rows(paths):
    for p in paths:
        header = None
        for line in open(p):
            if not line.startswith('| '):
                continue
            cols = [c.strip() for c in line.strip().strip('|').split('|')]
            if cols[0] == 'scene':
                header = cols
                continue
            if header is None or len(cols) != len(header):
                continue
            yield dict(zip(header, cols))


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument('raw', nargs='+')
    ap.add_argument('--ref', choices=['default', 'robust'], default='default')
    ap.add_argument('--per-scene')
    ap.add_argument('--embree', action='store_true', help='include Embree rows')
    a = ap.parse_args()
    col = f'x Embree {a.ref}'
    ratio = collections.defaultdict(dict)  # (kernel, set) -> scene -> ratio
    sets = []
    for r in rows(a.raw):
        if r['rays'] not in sets:
            sets.append(r['rays'])
        try:
            v = float(r[col])
        except (KeyError, ValueError):
            continue
        if v > 0:
            ratio[(r['kernel'], r['rays'])][r['scene']] = v
    kernels = list(dict.fromkeys(k for k, _ in ratio if a.embree or not k.startswith('embree')))
    if a.per_scene:
        scenes = sorted({s for (k, _), d in ratio.items() if k == a.per_scene for s in d})
        print(f'| scene | ' + ' | '.join(sets) + ' |')
        print('|---|' + '---:|' * len(sets))
        for s in scenes:
            cells = [f"{ratio[(a.per_scene, st)][s]:.2f}" if s in ratio.get((a.per_scene, st), {}) else '' for st in sets]
            print(f'| {s} | ' + ' | '.join(cells) + ' |')
        return
    print(f'| kernel (x Embree {a.ref}) | ' + ' | '.join(sets) + ' |')
    print('|---|' + '---:|' * len(sets))
    for k in kernels:
        cells = []
        for st in sets:
            d = ratio.get((k, st))
            if not d:
                cells.append('')
                continue
            g = math.exp(sum(math.log(v) for v in d.values()) / len(d))
            cells.append(f'{g:.2f}x ({min(d.values()):.2f}–{max(d.values()):.2f}, n={len(d)})')
        print(f'| {k} | ' + ' | '.join(cells) + ' |')


if __name__ == '__main__':
    sys.exit(main())
