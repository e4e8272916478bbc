"""The issue-7 goals (the paper's claims) checked against this run's figures."""
from common import fmt, md_table, paired_ratio, summary
from render_suite import scene_name, series, stage_ns_per_ray

CHEAP_SCENES = ("builtin:cornell", "cornell-box", "stanford-bunny", "stanford-dragon")


def _verdict(ok):
    return "–" if ok is None else ("holds" if ok else "does not hold")


def _share_verdict(ok, n):
    """Verdict for a goal judged per scene: holds on all n, on none, or on some."""
    return _verdict(ok == n) if ok in (0, n) else "holds on some scenes"


def _utilization_row(title, runs_of, judged, name_count=False):
    """Goal-table row for stream shading utilization >= 90 % over the judged scenes, or None;
    runs_of(scene) gives that scene's stats runs."""
    u = {scene_name(s): summary(series(runs_of(s), "shading", "simd_utilization"))[0] for s in judged}
    u = {k: v for k, v in u.items() if v is not None}
    if not u:
        return None
    ok = sum(v >= 0.9 for v in u.values())
    med = summary(list(u.values()))
    over = f"over {len(u)} scenes " if name_count else ""
    return [title, f"median {over}{100 * med[0]:.1f} % (min {100 * med[1]:.1f} %, max {100 * med[2]:.1f} %); "
                   f"≥ 90 % on {ok}/{len(u)}", _share_verdict(ok, len(u))]


def check(main, scenes, mat, mat_counts, sweep, thr, thr_counts, paper_scenes, widths=None, width_cfgs=()):
    """Markdown table: goal, measured figure(s), verdict; plus a list of text findings."""
    rows, notes = [], []
    judged = [s for s in scenes if s in paper_scenes]

    # 1. stream shading utilization >= 90 %, then the same at the paper's 8 lanes and at a 4K
    # stream (section 2, second table)
    row = _utilization_row("stream-mode shading SIMD utilization ≥ 90 %", lambda s: main[(s, "stream")], judged,
                           name_count=True)
    if row:
        rows.append(row)
        for label, *_ in width_cfgs:
            row = _utilization_row(f"… stream mode {label}", lambda s: widths.get((s, label), []), judged)
            if row:
                rows.append(row)

    # 2. shading time >= 2x lower than packet and single
    for other in ("packet", "single"):
        rs = {}
        for s in judged:
            a = [stage_ns_per_ray(d, "shading") for d in main[(s, other)]]
            b = [stage_ns_per_ray(d, "shading") for d in main[(s, "stream")]]
            r = paired_ratio(a, b)[0]
            if r is not None:
                rs[scene_name(s)] = r
        if rs:
            ok = [k for k, v in rs.items() if v >= 2.0]
            m = summary(list(rs.values()))
            rows.append([f"shading time ≥ 2× lower than {other} mode",
                         f"{other} ÷ stream shading time: median {fmt(m[0])}× (range {fmt(m[1])}–{fmt(m[2])}×); "
                         f"≥ 2× on {len(ok)}/{len(rs)}",
                         _share_verdict(len(ok), len(rs))])

    # 3. total Mray/s >= 1.3x single
    rs = {}
    for s in judged:
        r = paired_ratio(series(main[(s, "stream")], "mrays_per_second"), series(main[(s, "single")], "mrays_per_second"))[0]
        if r is not None:
            rs[scene_name(s)] = r
    if rs:
        ok = [k for k, v in rs.items() if v >= 1.3]
        m = summary(list(rs.values()))
        rows.append(["total Mray/s ≥ 1.3× single mode",
                     f"stream ÷ single: median {fmt(m[0])}× (range {fmt(m[1])}–{fmt(m[2])}×); ≥ 1.3× on {len(ok)}/{len(rs)}",
                     _share_verdict(len(ok), len(rs))])
        if "builtin:materials-100" in rs:
            notes.append(f"builtin:materials-100: stream ÷ single = {fmt(rs['builtin:materials-100'])}×")

    # 4. cheap scenes (1-5 materials): stream no more than 5 % slower than single
    cheap = {}
    for s in scenes:
        if scene_name(s) in CHEAP_SCENES:
            cheap[scene_name(s)] = paired_ratio(series(main[(s, "stream")], "mrays_per_second"),
                                                series(main[(s, "single")], "mrays_per_second"))[0]
    for n in mat_counts:
        if n <= 5 and mat:
            s = f"builtin:materials-{n}"
            if (s, "stream") in mat:
                cheap[s] = paired_ratio(series(mat[(s, "stream")], "mrays_per_second"),
                                        series(mat[(s, "single")], "mrays_per_second"))[0]
    cheap = {k: v for k, v in cheap.items() if v is not None}
    if cheap:
        ok = all(v >= 0.95 for v in cheap.values())
        rows.append(["1–5 cheap materials: stream ≥ 0.95× single",
                     ", ".join(f"{k} {fmt(v)}×" for k, v in cheap.items()), _verdict(ok)])

    # 5. threads
    if thr and len(thr_counts) > 1:
        t0, t1 = thr_counts[0], thr_counts[-1]
        sp = {}
        for s in {k[0] for k in thr}:
            r = paired_ratio(series(thr[(s, t1)], "mrays_per_second"), series(thr[(s, t0)], "mrays_per_second"))[0]
            if r is not None:
                sp[scene_name(s)] = r
        if sp:
            target = 0.9 * t1 / t0
            rows.append([f"{t1} threads ≥ {target:.2g}× {t0} thread(s)",
                         ", ".join(f"{k} {fmt(v)}×" for k, v in sorted(sp.items())),
                         _verdict(all(v >= target for v in sp.values()))])

    # 6. stream memory per thread at 2K rays (stream buffers + the traversal kernel's per-thread
    # scratch): the < 400 KB goal is judged on the stream itself (single-ray traversal, which has no
    # scratch); ORST (the default) and DRST add their scratch and get rows of their own
    mem = {}
    for runs in list(sweep.values()) + [main[k] for k in main if k[1] == "stream"]:
        for d in runs:
            if d and d.get("stream_size") == 2048 and d.get("stream_bytes_per_thread"):
                mem.setdefault(d.get("traversal", "single"), []).append(d["stream_bytes_per_thread"])
    for kernel, title in (("single", "stream memory per thread at 2K rays < 400 KB"),
                          ("drst", "… with DRST traversal (its scratch included)"),
                          ("orst", "… with ORST traversal (its scratch included)")):
        if kernel in mem:
            m = max(mem[kernel])
            rows.append([title, f"{m} bytes = {m / 1000:.0f} KB ({m / 1024:.0f} KiB), largest over the 2K runs", _verdict(m < 400000)])
    return md_table(["goal (issue 7 / the paper)", "measured in this run", "verdict"], rows, "lll"), notes
