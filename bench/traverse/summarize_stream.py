#!/usr/bin/env python3
"""Geometric means of bench_stream's "x single" column per kernel and ray set, over the scenes of one or
more raw outputs:  python3 summarize_stream.py RAW.md [RAW2.md ...]"""
import collections
import math
import re
import sys


def main():
    for f in sys.argv[1:]:
        r = collections.defaultdict(list)
        rays = None
        for line in open(f):
            m = re.match(r"### (\S+), (\w+) rays", line)
            if m:
                rays = m.group(2)
                continue
            if line.startswith(("| orst", "| drst", "| embree")):
                c = [x.strip() for x in line.strip().strip("|").split("|")]
                try:
                    r[(c[0], rays)].append(float(c[3]))
                except (ValueError, IndexError):
                    pass
        print(f)
        for (kernel, kind), xs in sorted(r.items()):
            g = math.exp(sum(map(math.log, xs)) / len(xs))
            print(f"  {kernel:22s} {kind:8s} geomean x single {g:.2f} ({min(xs):.2f}-{max(xs):.2f}, n={len(xs)})")


if __name__ == "__main__":
    main()
