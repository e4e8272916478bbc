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
Scene loading and BVH build are outside the timings on both sides (raystream: render_seconds).

Textures: the Debian build of Embree's tutorial image loader reads PPM, PFM and TGA but not PNG or JPEG, so on the
shared scenes' own files its pathtracer shades untextured (it prints "image format jpg not supported" and goes on)
while raystream samples every map_Kd. The reference engine "embree" therefore renders a copy of each scene whose MTL
names PPM copies of the map_Kd textures (textured_copy; the OBJ itself is a link to the original), so both sides
shade the same textured materials; "embree-untextured" renders the original files, as before. Embree samples the
nearest texel of an RGBA8 copy and uses its bytes as linear values (tutorials/common/texture: getTextureTexel3f);
raystream filters bilinearly after an sRGB decode."""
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


MAP_KD = re.compile(r"^(\s*map_Kd\s+(?:.*\s)?)(\S+)\s*$")


def mtl_files(obj):
    """The MTL files an OBJ names in its mtllib lines, relative to its folder."""
    names = []
    with open(obj, errors="replace") as f:
        for line in f:
            if line.startswith("mtllib"):
                names += line.split()[1:]
    return names


def textured_copy(obj, to_ppm, work):
    """A copy of obj's scene under work/embree-ppm/ for Embree's pathtracer: links to the OBJ and its meta.json, its
    MTL files with every map_Kd texture converted to PPM (bench_to_ppm) and renamed to it. Returns (copy's OBJ path,
    number of textures converted); raises RuntimeError if a texture does not convert."""
    src = os.path.dirname(os.path.abspath(obj))
    dst = os.path.join(work, "embree-ppm", os.path.basename(src))
    os.makedirs(dst, exist_ok=True)
    for f in (os.path.basename(obj), "meta.json"):
        if not os.path.lexists(os.path.join(dst, f)) and os.path.exists(os.path.join(src, f)):
            os.symlink(os.path.join(src, f), os.path.join(dst, f))
    converted = set()
    for mtl in mtl_files(obj):
        lines = []
        with open(os.path.join(src, mtl), errors="replace") as f:
            for line in f:
                m = MAP_KD.match(line)
                if m:
                    ppm = os.path.splitext(m.group(2))[0] + ".ppm"
                    if ppm not in converted:
                        os.makedirs(os.path.dirname(os.path.join(dst, ppm)), exist_ok=True)
                        run([to_ppm, os.path.join(src, m.group(2)), os.path.join(dst, ppm)], timeout=600)
                        converted.add(ppm)
                    line = m.group(1) + ppm + "\n"
                lines.append(line)
        os.makedirs(os.path.dirname(os.path.join(dst, mtl)), exist_ok=True)
        with open(os.path.join(dst, mtl), "w") as f:
            f.writelines(lines)
    return os.path.join(dst, os.path.basename(obj)), len(converted)


def textured_copies(objs, to_ppm, work, notes, errors):
    """{scene: copy's OBJ or None} (textured_copy) for every scene; None where it failed (its Embree row shows –)."""
    out = dict.fromkeys(objs)
    if not to_ppm:
        errors.append("section 9: bench_to_ppm not built: no textured Embree row")
        return out
    for n, obj in objs.items():
        try:
            out[n], count = textured_copy(obj, to_ppm, work)
            notes.append(f"section 9: {n}: {count} map_Kd texture(s) converted to PPM for Embree's pathtracer")
        except (OSError, RuntimeError) as e:
            errors.append(f"section 9: {n}: PPM copy of the textures failed: {str(e)[-300:]}")
    return out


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
        errors.append(f"embree pathtracer {cmd[cmd.index('-i') + 1]}: {str(e)[-300:]}")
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


EMBREE = ["embree", "embree-untextured"]  # textured copy (the reference of every ratio), original files


def run_comparison(rd, pathtracer, objs, copies, modes, thread_counts, repeats, res, spp, max_depth, frames, errors):
    """{(scene, threads, engine): [figures per repeat]}, engine one of EMBREE or a raystream mode; inside each
    repeat all engines of one scene and thread count run back to back, in alternating order. copies: the textured
    copy of each scene for "embree" (textured_copies; None: no figures)."""
    w, h = (int(x) for x in res.split("x"))
    engines = EMBREE + list(modes)
    out = {(n, t, e): [] for n in objs for t in thread_counts for e in engines}
    for r in range(repeats):
        for n, obj in objs.items():
            for t in thread_counts:
                log(f"vs embree: repeat {r + 1}/{repeats}, {n}, {t} thread(s)")
                for e in (engines if r % 2 == 0 else list(reversed(engines))):
                    if e in EMBREE:
                        scene = copies.get(n) if e == "embree" else obj
                        d = run_embree(embree_command(pathtracer, scene, res, t, max_depth, frames), w * h,
                                       errors) if scene else None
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
