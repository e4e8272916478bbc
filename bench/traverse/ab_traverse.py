#!/usr/bin/env python3
"""A/B of two bench_traverse builds: runs BASE and NEW alternately (3 rounds), takes each kernel's
ratio to Embree from the same run ("x Embree 1"), and prints per kernel the medians and new/base.

    python3 bench/traverse/ab_traverse.py BASE_BIN NEW_BIN [bench_traverse arguments...]
"""
import collections
import statistics
import subprocess
import sys


def main():
    if len(sys.argv) < 3:
        sys.exit(__doc__)
    bins = {'base': sys.argv[1], 'new': sys.argv[2]}
    args = sys.argv[3:]
    res = collections.defaultdict(lambda: collections.defaultdict(list))
    for r in range(3):
        for name in (['base', 'new'] if r % 2 == 0 else ['new', 'base']):
            out = subprocess.run([bins[name]] + args, capture_output=True, text=True, check=True).stdout
            for line in out.splitlines():
                c = [x.strip() for x in line.split('|')]
                if len(c) > 6 and c[3] and not c[3].startswith(('embree', 'kernel', '---')):
                    try:
                        res[(c[1], c[2], c[3])][name].append(float(c[5]))
                    except ValueError:
                        pass
    print('| scene | set | kernel | x Embree base | x Embree new | new/base |')
    print('|---|---|---|---:|---:|---:|')
    ratios = []
    for k, v in sorted(res.items()):
        if not v['base'] or not v['new']:
            print('| %s | %s | %s | only in %s | | |' % (k[0], k[1], k[2], 'base' if v['base'] else 'new'))
            continue
        b, n = statistics.median(v['base']), statistics.median(v['new'])
        ratios.append(n / b)
        print('| %s | %s | %s | %.3f | %.3f | %.3f |' % (k[0], k[1], k[2], b, n, n / b))
    if ratios:
        print('geometric mean new/base over %d rows: %.3f (median %.3f, %.3f-%.3f)' %
              (len(ratios), statistics.geometric_mean(ratios), statistics.median(ratios), min(ratios), max(ratios)))


if __name__ == '__main__':
    main()
