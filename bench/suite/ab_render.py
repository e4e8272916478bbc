#!/usr/bin/env python3
"""A/B of render variants: each repeat renders every variant back to back (in alternating order),
and the report gives per-variant medians and the median of the per-repeat ratios to the first
variant (the reference), for Mray/s, the render's CPU time (less disturbed by other processes on a
shared machine than wall time), the shading and accumulation stage times and the wall time.

    python3 bench/suite/ab_render.py --scenes builtin:materials-100,sponza-dabrovic \\
        --variant merge= --variant "no-merge=--no-tail-merge" [--raystream build/raystream] [--mode stream]
    python3 bench/suite/ab_render.py --scenes sponza-dabrovic --variant portable= --variant native= \\
        --binary native=build-native/raystream
    python3 bench/suite/ab_render.py --scenes sponza-dabrovic --mode single \\
        --variant timers= --variant no-timers= --binary no-timers=build-notimers/raystream

A variant is NAME=EXTRA ARGS for `render --mode MODE` (split on spaces; the first is the
reference), run by --raystream unless --binary NAME=PATH gives it another build (e.g. one with
other CMake options). Shared scenes are named by folder, found as the suite finds them, and
rendered from their meta.json camera.
"""
import argparse
import os
import statistics
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from render_suite import Renderer  # noqa: E402
from suite import find_scenes  # noqa: E402


def main():
    here = os.path.dirname(os.path.abspath(__file__))
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--scenes", required=True, help="comma-separated scene names or files")
    ap.add_argument("--variant", action="append", required=True, help="NAME=EXTRA ARGS; the first is the reference")
    ap.add_argument("--raystream", default=os.path.join(here, "..", "..", "build", "raystream"))
    ap.add_argument("--binary", action="append", default=[], help="NAME=PATH: the raystream of variant NAME")
    ap.add_argument("--mode", default="stream", choices=["single", "packet", "stream"])
    ap.add_argument("--scenes-dir", default=os.path.join(here, "..", "..", "..", "shared", "scenes"))
    ap.add_argument("--res", default="480x270")
    ap.add_argument("--spp", type=int, default=8)
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--repeats", type=int, default=5)
    a = ap.parse_args()
    variants = []
    for v in a.variant:
        name, _, extra = v.partition("=")
        variants.append((name, extra.split()))
    names = a.scenes.split(",")
    shared = [n for n in names if not n.startswith("builtin:") and not os.path.exists(n)]
    specs, notes = find_scenes(a.scenes_dir, shared)
    for n in notes:
        print(f"note: {n}")
    files = {os.path.basename(os.path.dirname(f)): f for f in specs}
    binaries = dict(b.partition("=")[::2] for b in a.binary)
    renderers = {name: Renderer(binaries.get(name, a.raystream), tempfile.mkdtemp(prefix="rs-ab-")) for name, _ in variants}
    print(f"--mode {a.mode}, {a.res}, {a.spp} spp, {a.threads} threads, {a.repeats} repeats; ratios to '{variants[0][0]}'")
    for name, _ in variants:
        print(f"  {name}: {renderers[name].raystream}")
    print("| scene | variant | Mray/s | × ref (min–max) | CPU s | × ref (min–max) | shading s | × ref | "
          "accumulation s | wall s (load + BVH + render) | × ref | SIMD util % |")
    print("|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|")
    keys = ("mrays", "cpu", "shading", "accumulation", "wall")
    for sc in names:
        f = files.get(sc, sc)
        runs = {n: [] for n, _ in variants}
        for r in range(a.repeats):
            order = variants if r % 2 == 0 else variants[::-1]
            for name, extra in order:
                rd = renderers[name]
                j = rd.render(f, a.mode, a.res, a.spp, a.threads, extra=extra)
                if j is None:
                    sys.exit(f"ab_render: {rd.errors[-1]}")
                t = j["time_breakdown_seconds"]
                runs[name].append({"mrays": j["mrays_per_second"], "cpu": j.get("render_cpu_seconds", 0.0),
                                   "shading": t["shading"], "accumulation": t["accumulation"],
                                   "wall": j["wall_seconds"], "util": j["shading"]["simd_utilization"]})
        ref = runs[variants[0][0]]
        for name, _ in variants:
            v = runs[name]
            med = {k: statistics.median(x[k] for x in v) for k in keys}
            # (a build without stage timers reports 0 s per stage, an older one no CPU time: no ratio there)
            ratio = {k: [x[k] / y[k] for x, y in zip(v, ref) if x[k] > 0 and y[k] > 0]
                     for k in ("mrays", "cpu", "shading", "wall")}
            txt = {k: f"{statistics.median(r):.3f}" + (f" ({min(r):.3f}–{max(r):.3f})" if k in ("mrays", "cpu") else "")
                   if r else "–" for k, r in ratio.items()}
            print(f"| {sc} | {name} | {med['mrays']:.2f} | {txt['mrays']} | {med['cpu']:.3f} | {txt['cpu']} | "
                  f"{med['shading']:.4f} | {txt['shading']} | {med['accumulation']:.4f} | {med['wall']:.2f} | "
                  f"{txt['wall']} | {100 * v[0]['util']:.1f} |")


if __name__ == "__main__":
    main()
