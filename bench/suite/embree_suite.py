"""Section 9: raystream against Embree's own path tracer (Debian embree-tools `pathtracer`), end to end,
on the same OBJ files, camera, image size, maximum depth and uniform sky, in the same run.

How Embree's tutorial path tracer works and counts (embree v3.13.5, tutorials/pathtracer/pathtracer_device.cpp,
tutorials/common/tutorial/benchmark_render.h, statistics.h):
- per pixel and frame one path (spp 1): up to --max-path-length (default 8) rtcIntersect1 calls, after each hit
  one rtcOccluded1 per light (the ambient light of --ambientlight: a cosine-sampled direction), no Russian
  roulette: a path ends when it escapes, its weight drops below 0.01 or the BSDF sample fails;
- every rtcIntersect1 and rtcOccluded1 counts one ray (RayStats_addRay / addShadowRay), like raystream's
  camera + extension + shadow rays;
- `--benchmark N M` renders N frames unmeasured, then M frames; per frame Mray/s = rays / frame time; it prints
  BENCHMARK_RENDER_AVG (frames/s) and BENCHMARK_RENDER_MRAYPS_AVG, both the mean over the frames left after
  dropping the slowest quarter (FilteredStatistics(0.5, 0)).
Scene loading and BVH build are outside the timings on both sides (raystream: render_seconds)."""
import json
import os
import re
import shutil

from common import log, pinned, run
from render_suite import meta_camera

INTERIORS = ["breakfast-room", "living-room-grey-white", "sponza-dabrovic", "modern-hall"]
SKY = (1.0, 1.0, 1.0)


def find_pathtracer():
    return shutil.which("pathtracer")


def find_objs(scenes_dir, names):
    """({name: obj path}, notes) for the named shared scenes that have <name>/<name>.obj and a meta.json camera."""
    found, notes = {}, []
    for n in names:
        p = os.path.join(scenes_dir or "", n, n + ".obj")
        if not os.path.isfile(p):
            notes.append(f"section 9: {n}: no {p}, skipped")
        elif not meta_camera(p):
            notes.append(f"section 9: {n}: no camera in meta.json, skipped")
        else:
            found[n] = p
    return found, notes


def embree_isa():
    """Embree's ISA to match raystream's: RS_FORCE_ISA=avx2 / avx512 forces both (else each picks its widest)."""
    isa = os.environ.get("RS_FORCE_ISA", "")
    return isa if isa in ("avx2", "avx512") else None


def spatial_splits():
    """RS_BENCH_BVH=spatial: both sides build with spatial splits (raystream `--bvh spatial`, Embree
    `tri_builder=sah_fast_spatial`, the builder of its high build quality); else each its default (object splits)."""
    v = os.environ.get("RS_BENCH_BVH", "object")
    if v not in ("object", "spatial"):
        raise SystemExit(f"RS_BENCH_BVH={v}: expected object or spatial")
    return v == "spatial"


def embree_rtcore():
    """Embree's device configuration: the ISA (embree_isa) and the builder (spatial_splits), or None."""
    parts = ([f"isa={embree_isa()}"] if embree_isa() else []) + (["tri_builder=sah_fast_spatial"] if spatial_splits() else [])
    return ",".join(parts) or None


def embree_command(pathtracer, obj, res, threads, max_depth, frames):
    """The pathtracer command line for obj at the meta.json camera (`--fov` is vertical, as raystream's vfov)."""
    cam = [float(x) for x in meta_camera(obj).split(",")]
    w, h = res.split("x")
    f = lambda v: [repr(x) for x in v]  # noqa: E731
    rtcore = embree_rtcore()
    isa = ["--rtcore", rtcore] if rtcore else []
    return pinned([pathtracer, "-i", obj, "--size", w, h, "--vp", *f(cam[0:3]), "--vi", *f(cam[3:6]), "--vu", *f(cam[6:9]),
             "--fov", repr(cam[9]), "--ambientlight", *f(SKY), "--max-path-length", str(max_depth),
             "--threads", str(threads), *isa, "--benchmark", str(frames[0]), str(frames[1])], threads)


def raystream_extra():
    return ("--sky", ",".join(repr(x) for x in SKY)) + (("--bvh", "spatial") if spatial_splits() else ())


def parse_embree(out, pixels):
    """Figures of one `--benchmark` run from its stdout."""
    vals = dict(re.findall(r"^(BENCHMARK_RENDER_\w+) ([-+0-9.eE]+)\s*$", out, re.M))
    fps, mrays = float(vals["BENCHMARK_RENDER_AVG"]), float(vals["BENCHMARK_RENDER_MRAYPS_AVG"])
    return {"mrays_per_second": mrays, "fps": fps, "seconds_per_frame": 1.0 / fps,
            # both averages come from the same frames; rays per frame barely vary from frame to frame
            "rays_per_sample": mrays * 1e6 / fps / pixels, "ns_per_sample": 1e9 / fps / pixels}


def run_embree(cmd, pixels, errors):
    try:
        out, _ = run(cmd, timeout=1800)
        d = parse_embree(out, pixels)
        d["command"] = " ".join(cmd)
        return d
    except Exception as e:  # the report shows – for it
        errors.append(f"embree pathtracer {os.path.basename(cmd[2])}: {str(e)[-300:]}")
        log(f"embree pathtracer failed: {e}")
        return None


def with_sample_figures(d, pixels_spp):
    """raystream stats plus the per-sample figures the table compares."""
    if d is None:
        return None
    d = dict(d)
    d["rays_per_sample"] = d["rays"]["total"] / pixels_spp
    d["ns_per_sample"] = d["render_seconds"] * 1e9 / pixels_spp
    return d


def engine(spec):
    """(mode, extra arguments) of a section-9 engine MODE[:TRAVERSAL[:TRIANGLE]], e.g. single::moller (the
    syntax of ab_embree.py's --modes)."""
    mode, trav, tri = (spec.split(":") + ["", ""])[:3]
    return mode, (["--traversal", trav] if trav else []) + (["--triangle", tri] if tri else [])


def run_comparison(rd, pathtracer, objs, modes, thread_counts, repeats, res, spp, max_depth, frames, errors):
    """{(scene, threads, engine): [figures per repeat]}, engine 'embree' or a raystream mode; inside each
    repeat all engines of one scene and thread count run back to back, in alternating order."""
    w, h = (int(x) for x in res.split("x"))
    engines = ["embree"] + list(modes)
    out = {(n, t, e): [] for n in objs for t in thread_counts for e in engines}
    for r in range(repeats):
        for n, obj in objs.items():
            for t in thread_counts:
                log(f"vs embree: repeat {r + 1}/{repeats}, {n}, {t} thread(s)")
                for e in (engines if r % 2 == 0 else list(reversed(engines))):
                    if e == "embree":
                        d = run_embree(embree_command(pathtracer, obj, res, t, max_depth, frames), w * h, errors)
                    else:
                        mode, args = engine(e)
                        d = with_sample_figures(rd.render(obj, mode, res, spp, t, max_depth=max_depth,
                                                          extra=list(raystream_extra()) + args), w * h * spp)
                    out[(n, t, e)].append(d)
    return out


def raystream_command(obj, mode, res, spp, threads, max_depth):
    """The raystream command line the suite runs (as Renderer.render builds it, output paths shortened)."""
    mode, args = engine(mode)
    cmd = ["raystream", "render", obj, "--mode", mode, *args, "--res", res, "--spp", str(spp), "--threads", str(threads),
           "--camera", meta_camera(obj), "--max-depth", str(max_depth), *raystream_extra(), "--stats", "stats.json",
           "-o", "out.exr", "-q"]
    return " ".join(cmd)


def embree_scene_check(pathtracer, obj):
    """Triangle count of the BVH Embree builds for obj (its rtcore verbose output), or None."""
    try:
        out, err = run([pathtracer, "-i", obj, "--size", "8", "8", "--rtcore", "verbose=2", "--benchmark", "0", "1"],
                       timeout=600)
    except Exception:
        return None
    m = re.findall(r"#prims\s*=\s*(\d+)|primitives\s*=\s*(\d+)", out + err)
    counts = [int(a or b) for a, b in m]
    return max(counts) if counts else None


def triangles_of(raystream, obj):
    try:
        out, _ = run([raystream, "info", obj, "--json"], timeout=600)
        return json.loads(out).get("triangles")
    except Exception:
        return None
