"""Sections 6 (traversal alone) and 7 (BVH build) of RESULTS.md and the shading micro-benchmark."""
import os

import plots
from common import fmt, fmt_range, md_table, summary, write_csv

STREAM = 2048  # stream size of the drst / orst / rtcIntersect1M columns

# (column, source executable, kernel for camera/diffuse rays, kernel for shadow rays, stream size)
COLUMNS = [
    ("single AVX2", "bench_traverse", "single avx2", "single avx2 occl", 1),
    ("single AVX-512", "bench_traverse", "single avx512", "single avx512 occl", 1),
    ("packet8", "bench_traverse", "packet8 avx2", "packet8 avx2 occl", 1),
    ("packet16", "bench_traverse", "packet16 avx512", "packet16 avx512 occl", 1),
    ("drst 2K", "bench_stream", "drst", "drst", STREAM),
    ("orst 2K", "bench_stream", "orst", "orst", STREAM),
    ("Embree 8 coh", "bench_traverse", "embree Intersect8 coherent", None, 1),
    ("Embree 8 incoh", "bench_traverse", "embree Intersect8 incoherent", None, 1),
    ("Embree 16 coh", "bench_traverse", "embree Intersect16 coherent", None, 1),
    ("Embree 16 incoh", "bench_traverse", "embree Intersect16 incoherent", "embree Occluded16 incoherent", 1),
    ("Embree 1M coh 2K", "bench_stream", "embree Intersect1M coh", "embree Occluded1M coh", STREAM),
    ("Embree 1M incoh 2K", "bench_stream", "embree Intersect1M incoh", "embree Occluded1M incoh", STREAM),
]
SETS = ["camera", "diffuse", "shadow"]


def _pick(rows, scene, set_name, source, kernel, stream):
    return [r for r in rows if r["scene"] == scene and r["set"] == set_name and r["source"] == source
            and r["kernel"] == kernel and r["stream"] == stream]


def traversal(rows, scenes, res_dir, cfg):
    """Per ray set: one table (rows: scenes; columns: kernels as × Embree rtcIntersect1 / rtcOccluded1)."""
    csv_rows = []
    for r in rows:
        csv_rows.append([r["scene"], r["set"], r["kernel"], r["stream"], r["source"], r["run"], r["mrays"],
                         r.get("best"), r["x_embree1"], r.get("x_embree1_best"), r.get("x_single"), r.get("util"), r.get("nodes"), r.get("tris")])
    write_csv(os.path.join(res_dir, "6_traversal_raw.csv"),
              ["scene", "set", "kernel", "stream", "source", "run", "mrays", "mrays_best", "x_embree1", "x_embree1_best", "x_single",
               "rays_per_node_visit", "nodes_per_ray", "tris_per_ray"], csv_rows)
    out, summ = "", []
    for set_name in SETS:
        table, vals = [], {}
        shadow = set_name == "shadow"
        for sc in scenes:
            ref = _pick(rows, sc, set_name, "bench_traverse", "embree Occluded1" if shadow else "embree Intersect1", 1)
            if not ref:
                continue
            e1 = summary([r["mrays"] for r in ref])
            line = [sc, fmt_range(*e1)]
            for col, src, k, ks, st in COLUMNS:
                kern = ks if shadow else k
                sel = _pick(rows, sc, set_name, src, kern, st) if kern else []
                m = summary([r["mrays"] for r in sel])
                x = summary([r["x_embree1"] for r in sel])
                vals[(sc, col)] = x
                line.append(f"{fmt(x[0])} ({fmt(m[0], 1)})" if sel else "–")
                summ.append([sc, set_name, col, *m, *x])
            table.append(line)
        if not table:
            continue
        ref_name = "rtcOccluded1" if shadow else "rtcIntersect1"
        out += f"\n**{set_name} rays** ({'occlusion' if shadow else 'closest hit'}): Embree {ref_name} Mrays/s, " \
               f"then each kernel as × Embree {ref_name} (its Mrays/s in brackets), medians of the runs.\n\n"
        out += md_table(["scene", f"Embree {ref_name} Mrays/s"] + [c[0] for c in COLUMNS], table)
        cols = [c[0] for c in COLUMNS if c[3] or not shadow]
        png = plots.grouped_bars(res_dir, f"6_traversal_{set_name}", f"{set_name} rays: × Embree {ref_name} ({cfg})",
                                 f"× Embree {ref_name} (median, min-max)", [r[0] for r in table], cols, vals,
                                 w=max(1100, 110 * len(table)))
        out += f"\n![{set_name} rays](results/{png})\n" if png else "\n(plot not drawn)\n"
    write_csv(os.path.join(res_dir, "6_traversal_summary.csv"),
              ["scene", "set", "kernel", "mrays_median", "mrays_min", "mrays_max", "x_embree1_median", "x_embree1_min",
               "x_embree1_max"], summ)
    # stream sizes for drst / orst
    ss_rows = []
    sizes = sorted({r["stream"] for r in rows if r["source"] == "bench_stream" and r["stream"] > 1})
    for sc in scenes:
        for set_name in SETS:
            for k in ("drst", "orst"):
                cells = []
                for n in sizes:
                    sel = _pick(rows, sc, set_name, "bench_stream", k, n)
                    cells.append(summary([r["x_single"] for r in sel])[0])
                util = summary([r["util"] for r in _pick(rows, sc, set_name, "bench_stream", k, STREAM)])[0]
                if any(c is not None for c in cells):
                    ss_rows.append([sc, set_name, k] + [fmt(c) for c in cells] + [fmt(util, 1)])
    if ss_rows:
        out += ("\nStream kernels against our single-ray kernel (bench_stream, × single inside each run) by stream size, "
                "and average active rays per node visit at 2K:\n\n")
        out += md_table(["scene", "rays", "kernel"] + [str(n) for n in sizes] + ["rays/node visit @2K"], ss_rows,
                        "lll" + "r" * (len(sizes) + 1))
    return out, summ


def bvh(rows, res_dir, cfg):
    """Section 7 table and plot."""
    if not rows:
        return "(no data: bench_bvh_build missing or failed)\n"
    keys = []
    for r in rows:
        k = (r["scene"], r["threads"])
        if k not in keys:
            keys.append(k)
    table, csv_rows, vals = [], [], {}
    tmax = max(r["threads"] for r in rows)
    for sc, th in keys:
        sel = [r for r in rows if r["scene"] == sc and r["threads"] == th]
        g = {f: summary([r[f] for r in sel]) for f in ("ours_ms", "ours_mtris", "medium_ms", "x_medium", "sbvh_ms",
                                                       "high_ms", "x_high", "sah", "sah_sbvh", "mib")}
        tris = sel[0]["tris"]
        table.append([sc, tris, th, fmt_range(*g["ours_ms"]), fmt(g["ours_mtris"][0]), fmt_range(*g["medium_ms"]),
                      fmt_range(*g["x_medium"]), fmt(g["sbvh_ms"][0]), fmt(g["high_ms"][0]),
                      fmt_range(*g["x_high"]), fmt(g["sah"][0]), fmt(g["sah_sbvh"][0]), fmt(g["mib"][0], 1)])
        csv_rows.append([sc, tris, th] + [v for f in g for v in g[f]])
        if th == tmax and tris:
            mt = lambda ms: None if ms is None else tris / ms * 1e-3  # noqa: E731
            for lab, f in (("ours", "ours_ms"), ("Embree MEDIUM", "medium_ms"), ("ours SBVH", "sbvh_ms"),
                           ("Embree HIGH", "high_ms")):
                m, lo, hi = g[f]
                vals[(sc, lab)] = (mt(m), mt(hi), mt(lo))
    fields = ("ours_ms", "ours_mtris", "medium_ms", "x_medium", "sbvh_ms", "high_ms", "x_high", "sah", "sah_sbvh", "mib")
    write_csv(os.path.join(res_dir, "7_bvh_build.csv"),
              ["scene", "tris", "threads"] + [f"{f}_{s}" for f in fields for s in ("median", "min", "max")], csv_rows)
    png = plots.grouped_bars(res_dir, "7_bvh_build", f"BVH build speed, {tmax} threads ({cfg})", "Mtris/s",
                             [k[0] for k in keys if k[1] == tmax], ["ours", "Embree MEDIUM", "ours SBVH", "Embree HIGH"],
                             vals, logscale=True)
    out = md_table(["scene", "tris", "thr", "ours ms", "ours Mtris/s", "Embree MEDIUM ms", "ours ÷ MEDIUM speed",
                    "ours SBVH ms", "Embree HIGH ms", "SBVH ÷ HIGH speed", "SAH cost", "SAH cost (SBVH)",
                    "our BVH MiB"], table)
    return out + (f"\n![BVH build](results/{png})\n" if png else "\n(plot not drawn)\n")


def shading(rows, res_dir):
    if not rows:
        return "(no data: bench_shade missing or failed)\n"
    table, csv_rows = [], []
    for r in rows:
        table.append([r["name"], r["label"], fmt(r.get("Mpts/s_median")), fmt(None if r.get("simd_util_median") is None
                                                                                 else 100 * r["simd_util_median"], 1),
                      fmt(r.get("ns/ray_median"), 2)])
        csv_rows.append([r["name"], r["label"], r.get("Mpts/s_median"), r.get("simd_util_median"), r.get("ns/ray_median")])
    write_csv(os.path.join(res_dir, "shade_micro.csv"), ["benchmark", "label", "mpts_per_s", "simd_util", "ns_per_ray"],
              csv_rows)
    return md_table(["benchmark", "config", "M shading points/s", "SIMD util %", "sort ns/ray"], table, "llrrr")
