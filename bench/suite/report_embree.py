"""Section 9 of RESULTS.md: raystream's three modes (and single mode with the Moller test) against Embree's
pathtracer (tables, CSV, commands)."""
import os

from common import fmt, fmt_range, md_table, paired_ratio, summary, write_csv
from embree_suite import EMBREE, raystream_command
from render_suite import STAGES

LABEL = {"embree": "Embree pathtracer", "embree-untextured": "Embree untextured", "single": "single",
         "single::moller": "single (Moller)", "packet": "packet", "stream": "stream"}


def _figures(runs, key):
    return [None if d is None else d.get(key) for d in runs]


def comparison(data, objs, modes, thread_counts, res_dir, cfg, commands, checks):
    """Mray/s, ratios to Embree inside each repeat, time and rays per sample; then where raystream's time goes."""
    engines = EMBREE + list(modes)
    rows, ratio_rows, sample_rows, csv_rows, stage_rows = [], [], [], [], []
    for n in objs:
        for t in thread_counts:
            emb = _figures(data[(n, t, "embree")], "mrays_per_second")
            row, rrow, srow = [n, t], [n, t], [n, t]
            for e in engines:
                runs = data[(n, t, e)]
                mr = summary(_figures(runs, "mrays_per_second"))
                ns = summary(_figures(runs, "ns_per_sample"))[0]
                rps = summary(_figures(runs, "rays_per_sample"))[0]
                ratio = paired_ratio(_figures(runs, "mrays_per_second"), emb) if e != "embree" else (None,) * 3
                row.append(fmt_range(*mr))
                if e != "embree":
                    rrow.append(fmt_range(*ratio))
                srow.append(f"{fmt(ns, 0)} / {fmt(rps, 2)}")
                csv_rows.append([n, t, e, *mr, *ratio, ns, rps])
            rows.append(row)
            ratio_rows.append(rrow)
            sample_rows.append(srow)
            for m in modes:
                runs = [d for d in data[(n, t, m)] if d]
                shares = []
                for st in STAGES:
                    v = summary([d["time_breakdown_seconds"][st] / d["render_seconds"] for d in runs
                                 if d["render_seconds"] > 0])[0]
                    shares.append(fmt(None if v is None else 100 * v, 1))
                stage_rows.append([n, t, LABEL[m]] + shares)
    write_csv(os.path.join(res_dir, "9_vs_embree_pathtracer.csv"),
              ["scene", "threads", "engine", "mrays_median", "mrays_min", "mrays_max", "x_embree_median",
               "x_embree_min", "x_embree_max", "ns_per_sample", "rays_per_sample"], csv_rows)
    out = md_table(["scene", "threads"] + [f"{LABEL[e]} Mray/s" for e in engines], rows, "lr" + "r" * len(engines))
    out += ("\nraystream ÷ Embree Mray/s, ratio inside each repeat (median, min–max); Embree is its textured run, the "
            "first column its untextured run against it:\n\n")
    out += md_table(["scene", "threads"] + [f"{LABEL[e]} × Embree" for e in engines[1:]], ratio_rows,
                    "lr" + "r" * (len(engines) - 1))
    out += ("\nWall time per path sample (ns, all threads together) / rays per sample (every ray query: camera or "
            "extension + shadow):\n\n")
    out += md_table(["scene", "threads"] + [LABEL[e] for e in engines], sample_rows, "lr" + "r" * len(engines))
    out += ("\nWhere raystream's render time goes (`time_breakdown_seconds` ÷ `render_seconds`, %, median; single "
            "mode times every 61st path):\n\n")
    out += md_table(["scene", "threads", "mode"] + STAGES, stage_rows, "lrl" + "r" * len(STAGES))
    if checks:
        out += "\nSame geometry: triangles in raystream (`raystream info --json`) and in Embree's BVH " \
               "(`pathtracer --rtcore verbose=2`):\n\n"
        out += md_table(["scene", "raystream", "Embree"], [[n, fmt(a, 0), fmt(b, 0)] for n, (a, b) in checks.items()])
    out += "\nCommands (" + cfg + "), per scene:\n\n"
    for n, cmd_list in commands.items():
        out += f"- `{n}`:\n" + "".join(f"  - `{c}`\n" for c in cmd_list)
    return out


def commands_for(objs, copies, pathtracer_cmd, modes, res, spp, thread_counts, max_depth):
    """{scene: [commands]} at the first thread count (the others differ in --threads only): Embree on the textured
    copy (where there is one; its folder is deleted after the run) and on the original, then raystream's modes."""
    t = thread_counts[0]
    return {n: [" ".join(pathtracer_cmd(o, t)) for o in (copies.get(n), obj) if o] +
            [raystream_command(obj, m, res, spp, t, max_depth) for m in modes] for n, obj in objs.items()}
