#!/usr/bin/env python3
"""A/B of raystream builds against Embree's pathtracer, end to end as in section 9: each repeat runs,
per scene, Embree's `pathtracer` and then every (build, mode) back to back, at the meta.json camera,
640x360, raystream 4 spp, Embree 2 + 5 frames, max depth 8, a uniform white sky. The report gives per
(build, mode) the median Mray/s, the median of the per-repeat ratios to Embree (min-max) and the time
per path sample.

    python3 bench/suite/ab_embree.py --binary base=/tmp/raystream.base --binary new=build/raystream \\
        --scenes breakfast-room,modern-hall --modes single,stream:orst --threads 1 --repeats 3

Embree renders a copy of each scene with its map_Kd textures as PPM (embree_suite.textured_copy, made with
bench_to_ppm: --to-ppm), so that it shades textured as raystream does; --untextured gives it the original files.

A mode is MODE[:TRAVERSAL[:TRIANGLE]] (stream:single, stream:orst, single::moller, ...). With RS_FORCE_ISA=avx2 in the
environment both sides run AVX2 (raystream by the variable, Embree by --rtcore isa=avx2).
"""
import argparse
import os
import statistics
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import embree_suite  # noqa: E402
from render_suite import Renderer  # noqa: E402


def main():
    here = os.path.dirname(os.path.abspath(__file__))
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--binary", action="append", required=True, help="NAME=PATH of a raystream build")
    ap.add_argument("--scenes", default=",".join(embree_suite.INTERIORS))
    ap.add_argument("--modes", default="single,stream")
    ap.add_argument("--threads", type=int, default=1)
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--scenes-dir", default=os.path.join(here, "..", "..", "..", "shared", "scenes"))
    ap.add_argument("--to-ppm", default=os.path.join(here, "..", "..", "build", "bench", "tools", "bench_to_ppm"),
                    help="bench_to_ppm executable (textured copies of the scenes for Embree)")
    ap.add_argument("--untextured", action="store_true", help="Embree renders the original files (no textures)")
    a = ap.parse_args()
    res, spp, depth, frames = "640x360", 4, 8, (2, 5)
    w, h = (int(x) for x in res.split("x"))
    pt = embree_suite.find_pathtracer()
    if not pt:
        sys.exit("ab_embree: no `pathtracer` (apt-get install embree-tools)")
    objs, notes = embree_suite.find_objs(a.scenes_dir, a.scenes.split(","))
    for n in notes:
        print(n)
    builds = [b.split("=", 1) for b in a.binary]
    modes = a.modes.split(",")
    errors, out = [], {}
    with tempfile.TemporaryDirectory() as tmp:
        renderers = {b: Renderer(path, tmp) for b, path in builds}
        if a.untextured:
            scene_of = dict(objs)
        elif os.access(a.to_ppm, os.X_OK):
            scene_of = {n: embree_suite.textured_copy(o, a.to_ppm, tmp)[0] for n, o in objs.items()}
        else:
            sys.exit(f"ab_embree: no {a.to_ppm} (build the target bench_to_ppm, or pass --untextured)")
        for r in range(a.repeats):
            for name, obj in objs.items():
                cmd = embree_suite.embree_command(pt, scene_of[name], res, a.threads, depth, frames)
                e = embree_suite.run_embree(cmd, w * h, errors)
                for b, _ in builds:
                    rd = renderers[b]
                    for m in modes:
                        mode, args = embree_suite.engine(m)
                        d = rd.render(obj, mode, res, spp, a.threads, max_depth=depth,
                                      extra=list(embree_suite.raystream_extra()) + args)
                        if d and e:
                            out.setdefault((name, b, m), []).append(
                                (d["mrays_per_second"], d["mrays_per_second"] / e["mrays_per_second"],
                                 d["render_seconds"] * 1e9 / (w * h * spp)))
                out.setdefault((name, "embree", ""), []).append((e["mrays_per_second"],) if e else (0.0,))
        for rd in renderers.values():
            errors += rd.errors
    for name in objs:
        emb = out.get((name, "embree", ""), [(0.0,)])
        print(f"{name}: Embree pathtracer {statistics.median(x[0] for x in emb):.3f} Mray/s")
        for b, _ in builds:
            for m in modes:
                v = out.get((name, b, m))
                if not v:
                    continue
                q = [x[1] for x in v]
                print(f"  {b} {m}: {statistics.median(x[0] for x in v):.3f} Mray/s, x Embree "
                      f"{statistics.median(q):.3f} ({min(q):.2f}-{max(q):.2f}), "
                      f"{statistics.median(x[2] for x in v):.0f} ns per path sample (wall, all threads)")
    for err in errors:
        print("error:", err)
    return 1 if errors else 0


if __name__ == "__main__":
    sys.exit(main())
