#!/usr/bin/env python3
"""A/B of render variants: each repeat renders every variant back to back (in alternating order),
and the report gives per-variant medians and the median of the per-repeat ratios to the first
variant (the reference), for Mray/s, the render's CPU time (less disturbed by other processes on a
shared machine than wall time) and the shading and accumulation stage times.

    python3 bench/suite/ab_render.py --scenes builtin:materials-100,sponza-dabrovic \\
        --variant merge= --variant "no-merge=--no-tail-merge" [--raystream build/raystream] [--mode stream]
    python3 bench/suite/ab_render.py --scenes sponza-dabrovic --mode single \\
        --variant timers@build/raystream= --variant no-timers@build-notimers/raystream=

A variant is NAME[@RAYSTREAM]=EXTRA ARGS for `render --mode MODE` (split on spaces; the first is the
reference; @RAYSTREAM renders it with another binary, e.g. a build with other CMake options).
Shared scenes are named by folder, found as the suite finds them, and rendered from their meta.json
camera.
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
    ap.add_argument("--scenes-dir", default=os.path.join(here, "..", "..", "..", "shared", "scenes"))
    ap.add_argument("--res", default="480x270")
    ap.add_argument("--spp", type=int, default=8)
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--repeats", type=int, default=5)
    ap.add_argument("--mode", default="stream", choices=["single", "packet", "stream"])
    a = ap.parse_args()
    tmp = tempfile.mkdtemp(prefix="rs-ab-")
    variants, renderers = [], {}
    for v in a.variant:
        name, _, extra = v.partition("=")
        name, _, binary = name.partition("@")
        renderers[name] = Renderer(os.path.abspath(binary) if binary else a.raystream, tmp)
        variants.append((name, extra.split()))
    names = a.scenes.split(",")
    shared = [n for n in names if not n.startswith("builtin:") and not os.path.exists(n)]
    specs, notes = find_scenes(a.scenes_dir, shared)
    for n in notes:
        print(f"note: {n}")
    files = {os.path.basename(os.path.dirname(f)): f for f in specs}
    print(f"--mode {a.mode}, {a.res}, {a.spp} spp, {a.threads} threads, {a.repeats} repeats; ratios to "
          f"'{variants[0][0]}'")
    print("| scene | variant | Mray/s | × ref (min–max) | CPU s | × ref (min–max) | shading s | × ref | "
          "accumulation s | SIMD util % |")
    print("|---|---|---:|---:|---:|---:|---:|---:|---:|---:|")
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
                runs[name].append({"mrays": j["mrays_per_second"], "cpu": j.get("render_cpu_seconds", 0.0), "shading": t["shading"],
                                   "accumulation": t["accumulation"], "util": j["shading"]["simd_utilization"]})
        ref = runs[variants[0][0]]
        for name, _ in variants:
            v = runs[name]
            med = {k: statistics.median(x[k] for x in v) for k in ("mrays", "cpu", "shading", "accumulation")}
            # (a build without stage timers reports 0 s per stage: no ratio there)
            ratio = {k: [x[k] / y[k] for x, y in zip(v, ref) if x[k] > 0 and y[k] > 0]
                     for k in ("mrays", "cpu", "shading")}
            txt = {k: f"{statistics.median(r):.3f}" + (f" ({min(r):.3f}–{max(r):.3f})" if k != "shading" else "")
                   if r else "–" for k, r in ratio.items()}
            print(f"| {sc} | {name} | {med['mrays']:.2f} | {txt['mrays']} | {med['cpu']:.3f} | {txt['cpu']} | "
                  f"{med['shading']:.4f} | {txt['shading']} | {med['accumulation']:.4f} | {100 * v[0]['util']:.1f} |")


if __name__ == "__main__":
    main()
