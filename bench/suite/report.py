"""Assembles RESULTS.md from the section bodies."""
import os
import time

from common import md_table
from render_suite import scene_name

TITLES = {
    1: "1. Path tracing performance (Mray/s) per scene and mode",
    2: "2. Shading SIMD utilization per scene and mode",
    3: "3. Render time breakdown per stage and mode",
    4: "4. SIMD utilization and Mray/s versus the number of materials",
    5: "5. Stream size sweep (256 … 16K), path regeneration, traversal kernel inside the stream integrator",
    6: "6. Traversal alone: kernels vs Embree on the same rays",
    7: "7. BVH build: ours vs Embree MEDIUM / HIGH",
    8: "8. Thread scaling of stream mode",
    9: "9. End to end: raystream against Embree's own path tracer",
}

INTRO = {
    1: ("`raystream render --stats` per scene in each mode: single = one ray at a time with scalar shading, "
        "packet = ray packets with SIMD shading of each packet, stream = local ray streams sorted by material "
        "(the paper's method). Mray/s counts every ray traced (camera, extension, shadow). Median of the repeats "
        "(min–max); the × single ratios are taken inside each repeat, where the three modes ran back to back "
        "(in alternating order), then the median of those ratios is shown."),
    2: ("Active lanes ÷ executed lanes over all shading calls (`shading.simd_utilization`) of the SIMD modes. "
        "Single mode is left out: it shades one point per call with the scalar (1-lane) shader."),
    3: ("Wall-time share of each stage (`time_breakdown_seconds`) divided by the rays traced, in ns per ray, "
        "median of the repeats. Stacked bars: one per scene and mode."),
    4: ("`builtin:materials-N`: the same geometry with N materials; the paper's last figure. Utilization falls with N "
        "for packet shading and should stay high for stream shading."),
    5: ("Stream mode with `--stream-size` 256 … 16K, with and without path regeneration (`--regenerate`, the "
        "default: refilling the stream with new camera paths as paths end; `--no-regenerate`; with the default "
        "ORST traversal), and with each other extension-ray traversal (`--traversal single|drst`, with "
        "regeneration). The single-"
        "mode baseline ran inside every repeat. `stream KiB/thread` is `stream_bytes_per_thread`. A stream holds "
        "the paths of one 16x16 tile at the pass's spp, so the sweep renders at least size / 256 spp (64 for "
        "16K) and every stream starts full."),
    6: ("`bench/traverse` executables (`bench_traverse`: single AVX2 / AVX-512, packet8 / packet16, Embree "
        "rtcIntersect1 / 8 / 16; `bench_stream`: drst / orst and Embree rtcIntersect1M at stream sizes 256 … 16K). "
        "Each executable interleaves all its variants on the same rays within every repeat and reports the median "
        "over its repeats; ratios are taken inside one run (and, with several runs, the median over runs is shown). "
        "`6_traversal_raw.csv` also has the best-of-repeats figures, which are the least disturbed by other "
        "processes. Camera rays: one per pixel; diffuse: cosine bounces from the first hits (incoherent); shadow: "
        "first hits to the lights (occlusion queries, ratios to rtcOccluded1). Embree 3.13 (Debian), BVH8 + Möller, "
        "build quality MEDIUM, coherent / incoherent context flags."),
    7: ("`bench_bvh_build` (bench/bvh): our binned-SAH BVH8 build, and with spatial splits (SBVH), against Embree "
        "`rtcCommitScene` at RTC_BUILD_QUALITY_MEDIUM / HIGH on the same triangles, per thread count; the executable reports the median "
        "of its repeats, shown as median (min–max) over the runs; ratios inside each run (> 1: ours is faster). SAH cost of our BVH (without / with spatial "
        "splits) and its memory (nodes + triangle blocks). Embree's memory is not reported by the benchmark. Embree runs its "
        "widest ISA; with `RS_FORCE_ISA=avx2` in the environment the suite passes `--embree-isa avx2` (our builder has "
        "one code path, x86-64-v3)."),
    9: ("The shared interiors as OBJ (the files Embree's tutorials read) with their meta.json camera, rendered by "
        "raystream's three modes and by Embree's tutorial path tracer (Debian embree-tools `pathtracer`: single rays, "
        "scalar shading) at the same image size, maximum depth and uniform white sky (`--sky 1,1,1` / "
        "`--ambientlight 1 1 1`), alternating inside each repeat. raystream renders with its default watertight "
        "triangle test; \"single (Moller)\" is single mode with `--triangle moller`, the non-watertight test of "
        "Embree's default kernels that its pathtracer uses (`--rtcore verbose=3` names its "
        "`BVH8Triangle4Intersector1Moeller`): the like-for-like row of the single-ray baseline. Both count every "
        "ray query (camera or extension rays and shadow rays). Path lengths differ: raystream uses Russian "
        "roulette from bounce 3 and next-event "
        "estimation of the sky and of the scene's emitters (Embree's OBJ loader reads no emission, so its "
        "sponza-dabrovic and modern-hall have none), with max depth D up to D + 1 closest-hit rays and D shadow "
        "rays per path; Embree's `--max-path-length D` traces at most D closest-hit rays and D shadow rays, no "
        "roulette, and ends paths whose weight falls below 0.01. Textures: the Debian build of Embree's image "
        "loader reads PPM but not PNG or JPEG, so on the original files it shades untextured (\"Embree "
        "untextured\"); the reference \"Embree pathtracer\" renders a copy of each scene whose MTL names PPM "
        "copies of its map_Kd textures (bench/tools/bench_to_ppm; the OBJ is the same file), so both sides shade "
        "the same textured materials, Embree with the nearest texel and no sRGB decode, raystream bilinear after "
        "an sRGB decode. Every ratio is to the textured run. Embree's figure is its own "
        "BENCHMARK_RENDER_MRAYPS_AVG: the mean of per-frame Mray/s over the frames left after dropping the slowest "
        "quarter (1 of 5), which favours it a little; raystream's is all rays ÷ `render_seconds` of one render. "
        "Each side runs its widest ISA; with `RS_FORCE_ISA=avx2` in the environment the suite also passes "
        "`--rtcore isa=avx2` to Embree. Both build their BVH with object splits (binned SAH, Embree's default); "
        "with `RS_BENCH_BVH=spatial` both use spatial splits (raystream `--bvh spatial`, Embree "
        "`--rtcore tri_builder=sah_fast_spatial`, the builder of its high quality)."),
    8: ("Stream mode on the given thread counts (`--threads`); speed-up over the first count inside each repeat "
        "(thread counts alternate between repeats). Efficiency = speed-up ÷ thread ratio."),
}


def assemble(m, P, a, scenes, notes, errors, body, goal_md, goal_notes, timings, total_s, thread_counts):
    out = ["# raystream benchmark results\n\n",
           f"Generated by `bash bench/run.sh{' --quick' if a.quick else ''}` on {time.strftime('%Y-%m-%d %H:%M UTC', time.gmtime())} "
           f"in {total_s / 60:.1f} minutes. CSV files, gnuplot scripts (`.gp` + `.dat`) and PNG plots are in "
           "[`results/`](results/); `results/raw.json` holds every stats JSON of the run.\n\n",
           "## Machine and build\n\n",
           md_table(["", ""], [
               ["CPU", f"{m['cpu']} ({m['cores']} logical CPUs; flags: {m['cpu_flags']})"],
               ["ISA in use (`raystream info --json`)", m["isa"]],
               ["threads", f"{max(thread_counts)} for sections 1–7; {', '.join(map(str, thread_counts))} in section 8"],
               ["compiler", m["compiler"]],
               ["build", f"{m['build_type']}, {m['flags']}"],
               ["git commit", m["commit"]],
               ["load average (1/5/15 min) at start / end", f"{m['load_start']} / {m['load_end']}"],
           ], "ll"),
           ("\nThe machine is shared and may have run other jobs during this run (compare the load averages with "
            "the CPU count above), so absolute figures can be lower and noisier than on an idle machine. Compare "
            "ratios, which are always taken inside one run between configurations run back to back, in alternating "
            "order across repeats.\n"),
           f"\nPreset: {'quick' if a.quick else 'full'} — renders {P['res']} at {P['spp']} spp × {P['repeats']} repeats; "
           f"materials sweep {P['mat_res']} at {P['mat_spp']} spp × {P['mat_repeats']}; stream sweep on "
           f"`{P['sweep_scene']}` {P['sweep_res']} at {P['sweep_spp']} spp × {P['sweep_repeats']}; traversal "
           f"{P['trav_rays']} rays per set, {P['trav_runs']} run(s) of {P['trav_repeats']} interleaved repeats; BVH build {P['bvh_runs']} run(s) × {P['bvh_repeats']} repeats.\n",
           f"\nScenes ({len(scenes)}): " + ", ".join(f"`{scene_name(s)}`" for s in scenes) + ".\n"]
    if notes:
        out.append("\nSkipped / notes:\n\n" + "".join(f"- {n}\n" for n in notes))
    if errors:
        out.append("\nErrors during the run (figures affected are shown as –):\n\n" + "".join(f"- {e}\n" for e in errors[:40]))
    if goal_md:
        out.append("\n## The paper's claims on this machine (goals of issue 7)\n\n")
        out.append("Claims 1–3 are judged on the scenes with more than five materials (`builtin:materials-100` and the "
                   "multi-material shared scenes), as in the paper, which reports them for complex scenes.\n\n")
        out.append(goal_md)
        out += [f"\n- {n}" for n in goal_notes] + ["\n"]
        discussion = os.path.join(a.out, "results", "discussion.md")
        if os.path.isfile(discussion):
            with open(discussion) as f:
                out.append("\n" + f.read())
    for k in (1, 2, 3, 4, 5, 6, 7, 8, 9):
        if k not in body:
            continue
        out.append(f"\n## {TITLES[k]}\n\n{INTRO[k]}\n\n{body[k]}")
        if k == 6 and "6b" in body:
            out.append("\n### Shading micro-benchmark (Google Benchmark, bench/shade)\n\n"
                       "Million shading points per second on 4K-ray batches, scalar / AVX2 / AVX-512, cheap and expensive "
                       "shaders, material-sorted vs random order; and the counting sort vs std::sort in ns per ray. "
                       "Median aggregate of the repetitions.\n\n" + body["6b"])
    # hand-written parts, kept across runs: issue 17's build A/B, issue 20's timers A/B and profile
    for part in ("portable_build.md", "stage_timers_ab.md", "packet_profile.md"):
        path = os.path.join(a.out, "results", part)
        if os.path.isfile(path):
            with open(path) as f:
                out.append("\n" + f.read())
    out.append("\n## Time per section\n\n" + md_table(["section", "seconds"], [[k, f"{v:.0f}"] for k, v in timings.items()]))
    return "".join(out)
