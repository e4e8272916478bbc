"""Sections 1-5 and 8 of RESULTS.md (whole renders): CSV files, plots and Markdown."""
import os

import plots
from common import fmt, fmt_range, md_table, paired_ratio, summary, write_csv
from render_suite import STAGES, field, scene_name, series, stage_ns_per_ray

MODE_LABEL = {"single": "single + scalar", "packet": "packet + SIMD", "stream": "stream"}


def _img(png, alt):
    return f"\n![{alt}](results/{png})\n" if png else "\n(plot not drawn: gnuplot missing or failed)\n"


def perf(data, scenes, modes, res_dir, cfg):
    """Section 1: Mray/s per scene per mode, ratios to single inside each repeat."""
    rows, csv_rows, vals = [], [], {}
    for s in scenes:
        n = scene_name(s)
        base = series(data[(s, "single")], "mrays_per_second") if "single" in modes else None
        row = [n]
        for m in modes:
            xs = series(data[(s, m)], "mrays_per_second")
            md, lo, hi = summary(xs)
            vals[(n, MODE_LABEL[m])] = (md, lo, hi)
            rm, rlo, rhi = paired_ratio(xs, base) if base else (None, None, None)
            row.append(fmt_range(md, lo, hi))
            csv_rows.append([n, m, md, lo, hi, rm, rlo, rhi, len([x for x in xs if x is not None])])
        for m in modes[1:]:
            rm, rlo, rhi = paired_ratio(series(data[(s, m)], "mrays_per_second"), base)
            row.append(fmt_range(rm, rlo, rhi))
        rows.append(row)
    write_csv(os.path.join(res_dir, "1_path_tracing_mrays.csv"),
              ["scene", "mode", "mrays_median", "mrays_min", "mrays_max", "x_single_median", "x_single_min",
               "x_single_max", "repeats"], csv_rows)
    png = plots.grouped_bars(res_dir, "1_path_tracing_mrays", f"Path tracing Mray/s ({cfg})", "Mray/s (median, min-max)",
                             [scene_name(s) for s in scenes], [MODE_LABEL[m] for m in modes], vals, logscale=True)
    hdr = ["scene"] + [f"{MODE_LABEL[m]} Mray/s" for m in modes] + [f"{m} × single" for m in modes[1:]]
    return md_table(hdr, rows) + _img(png, "Mray/s per scene and mode")


def utilization(data, scenes, modes, res_dir):
    """Section 2: shading SIMD utilization per scene per mode."""
    rows, csv_rows, vals = [], [], {}
    for s in scenes:
        n = scene_name(s)
        row = [n]
        for m in modes:
            xs = [None if x is None else 100 * x for x in series(data[(s, m)], "shading", "simd_utilization")]
            md, lo, hi = summary(xs)
            width = field(next((d for d in data[(s, m)] if d), None), "simd_width")
            vals[(n, MODE_LABEL[m])] = (md, lo, hi)
            row.append(fmt_range(md, lo, hi, 1))
            csv_rows.append([n, m, width, md, lo, hi])
        rows.append(row)
    write_csv(os.path.join(res_dir, "2_shading_simd_utilization.csv"),
              ["scene", "mode", "simd_width", "util_pct_median", "util_pct_min", "util_pct_max"], csv_rows)
    png = plots.grouped_bars(res_dir, "2_shading_simd_utilization", "Shading SIMD utilization",
                             "active lanes / executed lanes (%)", [scene_name(s) for s in scenes],
                             [MODE_LABEL[m] for m in modes], vals)
    return md_table(["scene"] + [f"{MODE_LABEL[m]} %" for m in modes], rows) + _img(png, "SIMD utilization")


def utilization_widths(main, wdata, scenes, widths, res_dir, cfg):
    """Section 2, second table: stream-mode utilization at other SIMD widths and stream sizes."""
    rows, csv_rows = [], []
    for s in scenes:
        n = scene_name(s)
        md = summary([None if x is None else 100 * x for x in series(main[(s, "stream")], "shading", "simd_utilization")])[0]
        row = [n, fmt(md, 1)]
        for label, w, size, flags in widths:
            u = summary([None if x is None else 100 * x for x in series(wdata[(s, label)], "shading", "simd_utilization")])[0]
            row.append(fmt(u, 1))
            csv_rows.append([n, w, size, " ".join(flags), u])
        rows.append(row)
    write_csv(os.path.join(res_dir, "2_stream_utilization_by_width.csv"),
              ["scene", "simd_width", "stream_size", "flags", "util_pct"], csv_rows)
    head = ("\n\nStream mode at other SIMD widths and stream sizes (" + cfg + ": twice the spp above, so that at "
            "the full preset's 16 spp a 4K stream starts full; one render each, as utilization does not depend on "
            "timing). The paper's 90 % is "
            "at 8 lanes; Intel's code for it (embree-benchmark-protoray) uses 2K streams for AVX2 and 4K for "
            "AVX-512. A material batch is cut into ceil(k / W) SIMD calls, so in the paper's scheme (no tail merge, no "
            "defer) the last call of each material idles on average W / 2 lanes in every stage. Merging (default) "
            "collects the remainders of all materials of one shader kind, so only each kind's last call idles; "
            "deferring (default) keeps that partial call's rays in the stream for the next stage, so that calls "
            "idle only in a job's last stages (a job: about 4 streams of samples, several tiles at 8 spp). "
            "'no defer' keeps merging on.\n\n")
    return head + md_table(["scene", "16-wide, 2K (above) %"] + [f"{label} %" for label, *_ in widths], rows)


def breakdown(data, scenes, modes, res_dir):
    """Section 3: time per stage (ns per ray, wall-time shares) per scene and mode, stacked bars."""
    rows, csv_rows, vals, bars = [], [], {}, []
    for s in scenes:
        n = scene_name(s)
        for m in modes:
            runs = data[(s, m)]
            label = f"{n} {m}"
            bars.append(label)
            cells = []
            for st in STAGES:
                md = summary([stage_ns_per_ray(d, st) for d in runs])[0]
                vals[(label, st)] = md
                cells.append(md)
            tot = summary([None if d is None else field(d, "render_seconds") / field(d, "rays", "total") * 1e9
                           for d in runs])[0]
            csv_rows.append([n, m] + cells + [tot])
            rows.append([n, m] + [fmt(c, 1) for c in cells] + [fmt(tot, 1)])
    write_csv(os.path.join(res_dir, "3_time_breakdown_ns_per_ray.csv"),
              ["scene", "mode"] + STAGES + ["total"], csv_rows)
    png = plots.stacked_bars(res_dir, "3_time_breakdown", "Render time per stage", "ns per ray (wall time share)",
                             bars, STAGES, vals, w=max(1000, 34 * len(bars) + 300))
    # shading-time ratios inside each repeat
    ratio_rows = []
    for s in scenes:
        sh = {m: [stage_ns_per_ray(d, "shading") for d in data[(s, m)]] for m in modes}
        r_p = paired_ratio(sh["packet"], sh["stream"]) if "packet" in sh and "stream" in sh else (None,) * 3
        r_s = paired_ratio(sh["single"], sh["stream"]) if "single" in sh and "stream" in sh else (None,) * 3
        ratio_rows.append([scene_name(s), fmt_range(*r_s), fmt_range(*r_p)])
    out = md_table(["scene", "mode"] + STAGES + ["total"], rows, "ll" + "r" * (len(STAGES) + 1))
    out += _img(png, "time breakdown")
    out += ("\nShading time of single and packet mode as a multiple of stream mode's (ns per ray, ratio inside each "
            "repeat; > 1 means stream shades faster):\n\n")
    out += md_table(["scene", "single ÷ stream", "packet ÷ stream"], ratio_rows)
    return out


def materials(data, counts, modes, res_dir, cfg):
    """Section 4: utilization and Mray/s vs the number of materials."""
    vu, vm, rows, csv_rows = {}, {}, [], []
    for n in counts:
        s = f"builtin:materials-{n}"
        base = series(data[(s, "single")], "mrays_per_second") if "single" in modes else None
        row = [n]
        for m in modes:
            mr = summary(series(data[(s, m)], "mrays_per_second"))
            ut = summary([None if x is None else 100 * x for x in series(data[(s, m)], "shading", "simd_utilization")])
            x1 = paired_ratio(series(data[(s, m)], "mrays_per_second"), base) if base else (None,) * 3
            vm[(MODE_LABEL[m], n)] = mr
            vu[(MODE_LABEL[m], n)] = ut
            row += [fmt_range(*mr), fmt_range(*ut, 1)]
            csv_rows.append([n, m, *mr, *ut, *x1])
        if "stream" in modes and base:
            row.append(fmt_range(*paired_ratio(series(data[(s, "stream")], "mrays_per_second"), base)))
        rows.append(row)
    write_csv(os.path.join(res_dir, "4_materials_sweep.csv"),
              ["materials", "mode", "mrays_median", "mrays_min", "mrays_max", "util_pct_median", "util_pct_min",
               "util_pct_max", "x_single_median", "x_single_min", "x_single_max"], csv_rows)
    series_l = [MODE_LABEL[m] for m in modes]
    p1 = plots.lines_plot(res_dir, "4_materials_utilization", f"Shading SIMD utilization vs materials ({cfg})",
                          "materials (builtin:materials-N)", "utilization (%)", counts, series_l, vu)
    p2 = plots.lines_plot(res_dir, "4_materials_mrays", f"Mray/s vs materials ({cfg})",
                          "materials (builtin:materials-N)", "Mray/s", counts, series_l, vm)
    hdr = ["N"]
    for m in modes:
        hdr += [f"{m} Mray/s", f"{m} util %"]
    if "stream" in modes and "single" in modes:
        hdr.append("stream × single")
    return md_table(hdr, rows) + _img(p1, "utilization vs materials") + _img(p2, "Mray/s vs materials")


def sweep(data, scene, sizes, traversals, res_dir, cfg):
    """Section 5: stream size sweep (Mray/s, utilization, memory) with/without regeneration, per traversal."""
    base = series(data[("single", False, "single")], "mrays_per_second")
    vm, vu, rows, csv_rows = {}, {}, [], []
    combos = [(g, t) for g in (False, True) for t in traversals if (sizes[0], g, t) in data]
    for g, t in combos:
        if True:
            lab = f"{t}{' +regen' if g else ''}"
            for n in sizes:
                runs = data[(n, g, t)]
                mr = summary(series(runs, "mrays_per_second"))
                ut = summary([None if x is None else 100 * x for x in series(runs, "shading", "simd_utilization")])
                mem = summary(series(runs, "stream_bytes_per_thread"))[0]
                x1 = paired_ratio(series(runs, "mrays_per_second"), base)
                vm[(lab, n)] = mr
                vu[(lab, n)] = ut
                rows.append([n, "yes" if g else "no", t, fmt_range(*mr), fmt_range(*x1), fmt_range(*ut, 1),
                             fmt(None if mem is None else mem / 1024, 0)])
                csv_rows.append([n, int(g), t, *mr, *x1, *ut, mem])
    write_csv(os.path.join(res_dir, "5_stream_size_sweep.csv"),
              ["stream_size", "regenerate", "traversal", "mrays_median", "mrays_min", "mrays_max", "x_single_median",
               "x_single_min", "x_single_max", "util_pct_median", "util_pct_min", "util_pct_max",
               "stream_bytes_per_thread"], csv_rows)
    labs = [f"{t}{' +regen' if g else ''}" for g, t in combos]
    p1 = plots.lines_plot(res_dir, "5_stream_sweep_mrays", f"{scene_name(scene)}: Mray/s vs stream size ({cfg})",
                          "rays per local stream", "Mray/s", sizes, labs, vm)
    p2 = plots.lines_plot(res_dir, "5_stream_sweep_utilization", f"{scene_name(scene)}: shading utilization vs stream size",
                          "rays per local stream", "utilization (%)", sizes, labs, vu)
    single = summary(base)
    out = (f"Scene `{scene_name(scene)}`; single mode (the × single baseline, run between the stream runs): "
           f"{fmt_range(*single)} Mray/s.\n\n")
    out += md_table(["stream size", "regenerate", "traversal", "Mray/s", "× single", "shading util %",
                     "stream KiB/thread"], rows, "rll" + "r" * 4)
    return out + _img(p1, "Mray/s vs stream size") + _img(p2, "utilization vs stream size")


def threads(data, scenes, counts, res_dir, cfg):
    """Section 8: thread scaling of stream mode, ratios to the first thread count inside each repeat."""
    rows, csv_rows, vals = [], [], {}
    for s in scenes:
        n = scene_name(s)
        base = series(data[(s, counts[0])], "mrays_per_second")
        for t in counts:
            xs = series(data[(s, t)], "mrays_per_second")
            mr = summary(xs)
            sp = paired_ratio(xs, base)
            vals[(n, t)] = sp
            rows.append([n, t, fmt_range(*mr), fmt_range(*sp), fmt(None if sp[0] is None else 100 * sp[0] / (t / counts[0]), 0)])
            csv_rows.append([n, t, *mr, *sp])
    write_csv(os.path.join(res_dir, "8_thread_scaling.csv"),
              ["scene", "threads", "mrays_median", "mrays_min", "mrays_max", "speedup_median", "speedup_min",
               "speedup_max"], csv_rows)
    png = plots.lines_plot(res_dir, "8_thread_scaling", f"Stream mode thread scaling ({cfg})", "threads",
                           f"speed-up over {counts[0]} thread(s)", counts, [scene_name(s) for s in scenes],
                           {(n, t): v for (n, t), v in vals.items()}, logx=False)
    return md_table(["scene", "threads", "Mray/s", f"× {counts[0]} thread", "efficiency %"], rows, "lrrrr") + _img(
        png, "thread scaling")
