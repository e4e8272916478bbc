"""Whole-render benchmarks (sections 1-5 and 8): `raystream render --stats` per configuration,
repeated with the order of the compared configurations alternating between repeats, so that ratios
are taken between runs made side by side."""
import json
import os
import time

from common import log, pinned, run

STAGES = ["ray_generation", "intersection", "sorting", "shading", "shadow_intersection", "accumulation"]


def scene_name(spec):
    if spec.startswith("builtin:"):
        return spec
    return os.path.splitext(os.path.basename(spec))[0]


def meta_camera(scene):
    """`--camera` value from meta.json beside a shared scene file (the author's camera, else the
    bounding-box one), or None. The files themselves mostly have no camera, and the renderer's
    default looks at the bounds from outside: interiors would be rendered from behind a wall."""
    if scene.startswith("builtin:"):
        return None
    meta = os.path.join(os.path.dirname(scene), "meta.json")
    try:
        with open(meta) as f:
            m = json.load(f)
    except (OSError, ValueError):
        return None
    c = m.get("camera_authored") or m.get("camera_bbox")
    if not c:
        return None
    return ",".join(repr(float(v)) for v in [*c["eye"], *c["target"], *c["up"], c["vfov"]])


class Renderer:
    """Runs `raystream render` and keeps every stats JSON (raw results) in memory."""

    def __init__(self, raystream, tmpdir):
        self.raystream = raystream
        self.tmp = tmpdir
        self.errors = []
        self.count = 0

    def render(self, scene, mode, res, spp, threads, traversal=None, stream_size=None, regenerate=None,
               simd=None, max_depth=None, extra=()):
        self.count += 1
        stats = os.path.join(self.tmp, f"r{self.count}.json")
        cmd = [self.raystream, "render", scene, "--mode", mode, "--res", res, "--spp", str(spp),
               "--threads", str(threads), "--stats", stats, "-o", os.path.join(self.tmp, "out.exr"), "-q"]
        cam = meta_camera(scene)
        if cam:
            cmd += ["--camera", cam]
        if traversal:
            cmd += ["--traversal", traversal]
        if stream_size:
            cmd += ["--stream-size", str(stream_size)]
        if regenerate is not None:  # None: raystream's default (stream mode regenerates)
            cmd.append("--regenerate" if regenerate else "--no-regenerate")
        if simd:
            cmd += ["--simd", str(simd)]
        if max_depth:
            cmd += ["--max-depth", str(max_depth)]
        cmd += list(extra)
        t0 = time.time()
        try:
            run(pinned(cmd, threads), timeout=900)
            with open(stats) as f:
                d = json.load(f)
            os.remove(stats)
        except Exception as e:
            self.errors.append(f"{scene} {mode}: {e}")
            log(f"render failed: {e}")
            return None
        d["wall_seconds"] = time.time() - t0
        return d


def alternating(items, r):
    """The items in order on even repeats, reversed on odd ones."""
    return list(items) if r % 2 == 0 else list(reversed(items))


def run_modes(rd, scenes, modes, repeats, res, spp, threads, label):
    """{(scene, mode): [stats per repeat]}: all modes of one scene side by side in each repeat."""
    out = {(s, m): [] for s in scenes for m in modes}
    for r in range(repeats):
        for i, s in enumerate(scenes):
            log(f"{label}: repeat {r + 1}/{repeats}, {scene_name(s)} ({i + 1}/{len(scenes)})")
            for m in alternating(modes, r):
                out[(s, m)].append(rd.render(s, m, res, spp, threads))
    return out


def run_sweep(rd, scene, sizes, traversals, repeats, res, spp, threads):
    """Stream-size sweep: {(size, regenerate, traversal): [stats]} plus the single-mode baseline
    under the key ('single', False, 'single'), all interleaved within each repeat."""
    cfgs = [("single", False, "single")]
    # regeneration on/off with the default traversal; the other traversals with regeneration (the default)
    cfgs += [(n, g, traversals[0]) for n in sizes for g in (False, True)]
    cfgs += [(n, True, t) for n in sizes for t in traversals[1:]]
    out = {c: [] for c in cfgs}
    for r in range(repeats):
        log(f"stream sweep: repeat {r + 1}/{repeats} ({len(cfgs)} renders)")
        for c in alternating(cfgs, r):
            n, g, t = c
            if n == "single":
                out[c].append(rd.render(scene, "single", res, spp, threads))
            else:
                out[c].append(rd.render(scene, "stream", res, spp, threads, traversal=t, stream_size=n, regenerate=g))
    return out


def run_widths(rd, scenes, widths, res, spp, threads):
    """{(scene, label): [stats]} of stream mode per (label, simd width, stream size, extra flags) in `widths`, one
    repeat: shading utilization is deterministic (same random decisions), and only it is reported."""
    out = {}
    for i, s in enumerate(scenes):
        log(f"simd widths: {scene_name(s)} ({i + 1}/{len(scenes)})")
        for label, w, n, flags in widths:
            out[(s, label)] = [rd.render(s, "stream", res, spp, threads, simd=w, stream_size=n, extra=flags)]
    return out


def run_threads(rd, scenes, thread_counts, repeats, res, spp, mode="stream"):
    """{(scene, threads): [stats]}, thread counts alternating within each repeat."""
    out = {(s, t): [] for s in scenes for t in thread_counts}
    for r in range(repeats):
        for s in scenes:
            log(f"thread scaling: repeat {r + 1}/{repeats}, {scene_name(s)}")
            for t in alternating(thread_counts, r):
                out[(s, t)].append(rd.render(s, mode, res, spp, t))
    return out


def field(stats, *path):
    """stats[path...] or None."""
    v = stats
    for p in path:
        if v is None or p not in v:
            return None
        v = v[p]
    return v


def series(runs, *path):
    return [field(s, *path) for s in runs]


def stage_ns_per_ray(stats, stage):
    """Wall-time share of a stage in ns per ray (all ray kinds)."""
    t = field(stats, "time_breakdown_seconds", stage)
    n = field(stats, "rays", "total")
    return None if t is None or not n else t / n * 1e9
