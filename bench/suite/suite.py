#!/usr/bin/env python3
"""The raystream benchmark suite (called by bench/run.sh): runs the sections of issue 8 (and 9, against
Embree's pathtracer) and writes RESULTS.md, CSV files and gnuplot PNGs. Python standard library only."""
import argparse
import os
import shutil
import sys
import tempfile
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

import embree_suite  # noqa: E402
import goals  # noqa: E402
import machine  # noqa: E402
import micro_suite  # noqa: E402
import report_embree  # noqa: E402
import report_micro  # noqa: E402
import report_render  # noqa: E402
import render_suite  # noqa: E402
from common import log, save_json  # noqa: E402
from render_suite import scene_name  # noqa: E402

MODES = ["single", "packet", "stream"]
# Section 9 adds single mode with the Moller test, the triangle test of Embree's pathtracer (its default,
# non-robust kernels): the like-for-like row of the single-ray baseline (MODE:TRAVERSAL:TRIANGLE, embree_suite.engine).
MODES9 = ["single", "single::moller", "packet", "stream"]
TRAVERSALS = ["orst", "single", "drst"]  # the first is the renderer's default (--traversal auto)
# Stream mode at other SIMD widths / stream sizes for section 2: (label, --simd, --stream-size,
# extra flags). The default merges the remainders of one shader kind and defers each partial
# batch to the next stage; "paper" turns both off: one masked last call per material and stage.
PAPER = ("--no-tail-merge", "--no-tail-defer")
WIDTHS = [("16-wide, 2K, no defer", 16, 2048, ("--no-tail-defer",)), ("16-wide, 2K, paper", 16, 2048, PAPER),
          ("8-wide, 2K", 8, 2048, ()), ("8-wide, 2K, paper", 8, 2048, PAPER), ("16-wide, 4K", 16, 4096, ())]

# Presets. Full: about 20 minutes on 2 busy cores, 5 on 2 idle ones. Quick: under 3 minutes (CI smoke run).
# A stream holds the paths of one 16x16 tile at the pass's spp (stream size / 256), so renders that
# measure streams use spp >= size / 256: 8 spp fills the default 2K stream, 64 the sweep's 16K.
FULL = dict(builtins=["builtin:cornell", "builtin:default", "builtin:materials-100"], shared=True, res="480x270",
            spp=8, repeats=3, mat_counts=[1, 2, 4, 8, 16, 32, 64, 128, 256], mat_res="192x108", mat_spp=8,
            mat_repeats=2, sweep_scene="sponza-dabrovic", sweep_sizes=[256, 1024, 2048, 4096, 8192, 16384],
            sweep_res="128x72", sweep_spp=64, sweep_repeats=2,
            thread_scenes=["builtin:materials-100", "sponza-dabrovic"], thread_res="640x360",
            thread_spp=8, thread_repeats=3, trav_rays=131072, trav_runs=1, trav_repeats=5,
            trav_scenes=["builtin:materials-100", "cornell-box", "sponza-dabrovic", "stanford-bunny", "breakfast-room"],
            bvh_runs=1, bvh_repeats=3, shade_repeats=3, shade_min_time=0.1,
            embree_scenes=embree_suite.INTERIORS, embree_res="640x360", embree_spp=4, embree_depth=8,
            embree_frames=(2, 5), embree_repeats=3)
QUICK = dict(builtins=["builtin:cornell"], shared=["cornell-box"], res="96x64", spp=2, repeats=2,
             mat_counts=[1, 256], mat_res="64x48", mat_spp=1, mat_repeats=1, sweep_scene="builtin:cornell",
             sweep_sizes=[256, 2048, 16384], sweep_res="64x48", sweep_spp=2, sweep_repeats=2,
             thread_scenes=["builtin:cornell"], thread_res="96x64", thread_spp=2, thread_repeats=2, trav_rays=16384,
             trav_runs=2, trav_repeats=1, trav_scenes=["builtin:cornell"], bvh_runs=2, bvh_repeats=1,
             shade_repeats=1, shade_min_time=0.01, embree_scenes=["cornell-box"], embree_res="96x64", embree_spp=2,
             embree_depth=8, embree_frames=(0, 1), embree_repeats=1)


def find_scenes(scenes_dir, only):
    """(specs, notes): <dir>/<name>/<name>.glb (else .obj) for every sub-folder; only: names to keep or True."""
    specs, notes = [], []
    if not scenes_dir or not os.path.isdir(scenes_dir):
        notes.append(f"shared scenes folder {scenes_dir!r} not found: only builtin scenes were run")
        return specs, notes
    for d in sorted(os.listdir(scenes_dir)):
        p = os.path.join(scenes_dir, d)
        if not os.path.isdir(p) or (only is not True and d not in only):
            continue
        for ext in (".glb", ".gltf", ".obj"):
            f = os.path.join(p, d + ext)
            if os.path.isfile(f):
                specs.append(f)
                break
        else:
            notes.append(f"{d}: no {d}.glb/.gltf/.obj, skipped")
    if only is not True:
        for d in only:
            if not any(scene_name(s) == d for s in specs):
                notes.append(f"{d}: not in {scenes_dir}, skipped")
    return specs, notes


def main():
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--quick", action="store_true")
    ap.add_argument("--build", required=True)
    ap.add_argument("--scenes", default="")
    ap.add_argument("--threads", default="1,2")
    ap.add_argument("--out", required=True, help="folder for RESULTS.md; CSVs and plots go to OUT/results")
    ap.add_argument("--sections", default="1,2,3,4,5,6,7,8,9", help="subset to run, e.g. 1,6")
    ap.add_argument("--repo", default=os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))))
    a = ap.parse_args()
    P = QUICK if a.quick else FULL
    sections = {int(x) for x in a.sections.split(",") if x}
    thread_counts = [int(x) for x in a.threads.split(",") if x]
    tmax = max(thread_counts)
    raystream = os.path.join(a.build, "raystream")
    res_dir = os.path.join(a.out, "results")
    os.makedirs(res_dir, exist_ok=True)
    t_start = time.time()
    # (before the stale figures go: their deletion would mark the working tree as changed)
    mach = machine.collect(a.repo, a.build, raystream, thread_counts)
    for f in os.listdir(res_dir):  # stale figures of an earlier run would be misread as this run's
        if f.split(".")[-1] in ("png", "csv", "dat", "gp"):
            os.remove(os.path.join(res_dir, f))
    log(f"machine: {mach['cpu']}, ISA {mach['isa']}, load {mach['load_start']}")

    notes = []
    shared, n2 = find_scenes(a.scenes, P["shared"])
    notes += n2
    scenes = P["builtins"] + shared
    by_name = {scene_name(s): s for s in scenes}
    tmp = tempfile.mkdtemp(prefix="rs-bench-")
    rd = render_suite.Renderer(raystream, tmp)
    errors = rd.errors
    cfg = lambda res, spp, th: f"{res}, {spp} spp, {th} thr"  # noqa: E731
    body, raw, timings = {}, {}, {}

    def timed(key, fn):
        t0 = time.time()
        r = fn()
        timings[key] = time.time() - t0
        return r

    main_data = mat_data = sweep_data = thr_data = width_data = None
    widths = []
    if sections & {1, 2, 3}:
        main_data = timed("1-3", lambda: render_suite.run_modes(rd, scenes, MODES, P["repeats"], P["res"], P["spp"], tmax,
                                                               "modes"))
        raw["modes"] = {f"{scene_name(s)}|{m}": v for (s, m), v in main_data.items()}
        c = cfg(P["res"], P["spp"], tmax)
        body[1] = report_render.perf(main_data, scenes, MODES, res_dir, c)
        widths = [w for w in WIDTHS if w[1] <= (16 if mach["isa"] == "avx512" else 8)]
        width_data = timed("2b", lambda: render_suite.run_widths(rd, scenes, widths, P["res"], 2 * P["spp"], tmax))
        raw["widths"] = {f"{scene_name(s)}|{w}": v for (s, w), v in width_data.items()}
        simd_modes = [m for m in MODES if m != "single"]  # single mode shades with the 1-lane scalar shader
        body[2] = (report_render.utilization(main_data, scenes, simd_modes, res_dir) +
                   report_render.utilization_widths(main_data, width_data, scenes, widths, res_dir,
                                                    cfg(P["res"], 2 * P["spp"], tmax)))
        body[3] = report_render.breakdown(main_data, scenes, MODES, res_dir)
    if 4 in sections:
        ms = [f"builtin:materials-{n}" for n in P["mat_counts"]]
        mat_data = timed("4", lambda: render_suite.run_modes(rd, ms, MODES, P["mat_repeats"], P["mat_res"], P["mat_spp"],
                                                            tmax, "materials"))
        raw["materials"] = {f"{s}|{m}": v for (s, m), v in mat_data.items()}
        body[4] = report_render.materials(mat_data, P["mat_counts"], MODES, res_dir, cfg(P["mat_res"], P["mat_spp"], tmax))
    if 5 in sections:
        sw = by_name.get(P["sweep_scene"], P["sweep_scene"] if P["sweep_scene"].startswith("builtin:") else None)
        sw = sw or next((s for s in scenes if s == "builtin:materials-100"), "builtin:materials-100")
        sweep_data = timed("5", lambda: render_suite.run_sweep(rd, sw, P["sweep_sizes"], TRAVERSALS, P["sweep_repeats"],
                                                              P["sweep_res"], P["sweep_spp"], tmax))
        raw["sweep"] = {f"{n}|{g}|{t}": v for (n, g, t), v in sweep_data.items()}
        body[5] = report_render.sweep(sweep_data, sw, P["sweep_sizes"], TRAVERSALS, res_dir,
                                      cfg(P["sweep_res"], P["sweep_spp"], tmax))
        if P["sweep_spp"] * 256 < max(P["sweep_sizes"]):
            notes.append(f"section 5: at {P['sweep_spp']} spp a 16x16 tile has only {P['sweep_spp'] * 256} paths, so "
                         f"streams larger than that are not filled (quick preset)")
    if 8 in sections:
        ts = [by_name[n] if n in by_name else n for n in P["thread_scenes"] if n in by_name or n.startswith("builtin:")]
        thr_data = timed("8", lambda: render_suite.run_threads(rd, ts, thread_counts, P["thread_repeats"], P["thread_res"],
                                                              P["thread_spp"]))
        raw["threads"] = {f"{scene_name(s)}|{t}": v for (s, t), v in thr_data.items()}
        body[8] = report_render.threads(thr_data, ts, thread_counts, res_dir, cfg(P["thread_res"], P["thread_spp"], "T"))
    if 6 in sections:
        tsc = scenes if P["trav_scenes"] is None else [s for s in scenes if scene_name(s) in P["trav_scenes"]]
        if len(tsc) < len(scenes):
            notes.append("section 6 (traversal alone) ran on " + ", ".join(scene_name(s) for s in tsc) +
                         " only, to fit the time budget (more rays and repeats per scene instead of more scenes)")
        rows = timed("6", lambda: micro_suite.traversal(a.build, tsc, P["trav_rays"], P["trav_runs"], P["trav_repeats"],
                                                                tmax, errors))
        raw["traversal"] = rows
        body[6], _ = report_micro.traversal(rows, [scene_name(s) for s in tsc], res_dir,
                                            f"{P['trav_rays']} rays/set, {tmax} thr")
        shade_rows = timed("6b", lambda: micro_suite.shading(a.build, P["shade_repeats"], P["shade_min_time"], errors))
        raw["shade"] = shade_rows
        body["6b"] = report_micro.shading(shade_rows, res_dir)
    if 7 in sections:
        bsc = scenes if not a.quick else [s for s in scenes if s.startswith("builtin:")]
        rows = timed("7", lambda: micro_suite.bvh_build(a.build, bsc, P["bvh_runs"], P["bvh_repeats"], thread_counts,
                                                               errors))
        raw["bvh"] = rows
        body[7] = report_micro.bvh(rows, res_dir, f"{P['bvh_runs']} run(s) × {P['bvh_repeats']} repeats")
    if 9 in sections:
        pt = embree_suite.find_pathtracer()
        objs, n9 = embree_suite.find_objs(a.scenes, P["embree_scenes"])
        notes += n9
        if not pt:
            notes.append("section 9: Embree's `pathtracer` (Debian embree-tools) not found: not run")
        elif objs:
            res9, spp9, d9, fr9 = P["embree_res"], P["embree_spp"], P["embree_depth"], P["embree_frames"]
            copies = embree_suite.textured_copies(objs, micro_suite._exe(a.build, "bench_to_ppm"), tmp, notes, errors)
            emb_data = timed("9", lambda: embree_suite.run_comparison(rd, pt, objs, copies, MODES9, thread_counts,
                                                                      P["embree_repeats"], res9, spp9, d9, fr9, errors))
            raw["vs_embree"] = {f"{n}|{t}|{e}": v for (n, t, e), v in emb_data.items()}
            checks = {n: (embree_suite.triangles_of(raystream, o), embree_suite.embree_scene_check(pt, o))
                      for n, o in objs.items()}
            cmds = report_embree.commands_for(
                objs, copies, lambda o, t: embree_suite.embree_command("pathtracer", o, res9, t, d9, fr9), MODES9,
                res9, spp9, thread_counts, d9)
            body[9] = report_embree.comparison(emb_data, objs, MODES9, thread_counts, res_dir,
                                               f"{res9}, raystream {spp9} spp, Embree {fr9[0]} + {fr9[1]} frames of "
                                               f"1 spp, max depth {d9}", cmds, checks)
    mach["load_end"] = machine.load_now()
    shutil.rmtree(tmp, ignore_errors=True)
    save_json(os.path.join(res_dir, "raw.json"), {"machine": mach, "preset": P, "data": raw, "errors": errors,
                                                  "notes": notes})

    goal_md, goal_notes = "", []
    if main_data:
        cheap = set(goals.CHEAP_SCENES)
        paper = [s for s in scenes if scene_name(s) not in cheap]
        goal_md, goal_notes = goals.check(main_data, scenes, mat_data or {}, P["mat_counts"], sweep_data or {},
                                          thr_data or {}, thread_counts, paper, width_data or {}, widths)
    import report
    text = report.assemble(mach, P, a, scenes, notes, errors, body, goal_md, goal_notes, timings, time.time() - t_start,
                           thread_counts)
    with open(os.path.join(a.out, "RESULTS.md"), "w") as f:
        f.write(text)
    log(f"wrote {os.path.join(a.out, 'RESULTS.md')} in {time.time() - t_start:.0f} s; {len(errors)} errors")
    return 1 if not body else 0


if __name__ == "__main__":
    sys.exit(main())
