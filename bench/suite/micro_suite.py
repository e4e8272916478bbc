"""Kernel benchmarks (sections 6 and 7 and the shading micro-benchmark): the other helpers'
executables (bench/traverse, bench/bvh, bench/shade), each run once per repeat with one timed pass,
so every figure gets a median and min-max across runs and every ratio is taken inside one run
(each executable interleaves its variants on the same rays)."""
import json
import os

from common import log, num, parse_md_tables, pinned, run
from render_suite import scene_name


def _exe(build, name):
    for p in (os.path.join(build, name), os.path.join(build, "bench", name.split("_")[1], name)):
        if os.path.isfile(p) and os.access(p, os.X_OK):
            return p
    # bench executables land in build/bench/<part>/
    for root, _, files in os.walk(os.path.join(build, "bench")):
        if name in files:
            return os.path.join(root, name)
    return None


def traversal(build, scenes, rays, runs, repeats, threads, errors):
    """Rows {scene, set, kernel, run, mrays, x_embree1, nodes, tris, source} from bench_traverse
    (single avx2/avx512, packet8/16, Embree 1/8/16) and bench_stream (drst/orst, Embree 1M)."""
    bt, bs = _exe(build, "bench_traverse"), _exe(build, "bench_stream")
    rows = []
    for s in scenes:
        name = scene_name(s)
        for r in range(runs):
            log(f"traversal: {name}, run {r + 1}/{runs}")
            if bt:
                try:
                    out, _ = run(pinned([bt, "--rays", str(rays), "--repeats", str(repeats), "--threads", str(threads), s], threads), timeout=1200)
                    for t in parse_md_tables(out):
                        for row in t:
                            rows.append({"scene": name, "set": row["rays"], "kernel": row["kernel"], "stream": 1,
                                         "run": r, "mrays": num(row["Mrays/s (median)"]),
                                         # ratio to Embree's default kernel of the same ISA (the
                                         # robust one's is in "x Embree robust")
                                         "x_embree1": num(row["x Embree default"]), "best": num(row.get("Mrays/s (best)")),
                                         "x_embree1_best": None,
                                         "nodes": num(row["nodes/ray"]),
                                         "tris": num(row["tris/ray"]), "source": "bench_traverse"})
                except Exception as e:
                    errors.append(f"bench_traverse {name}: {e}")
                    log(f"bench_traverse failed: {e}")
            if bs:
                try:
                    out, _ = run(pinned([bs, "--rays", str(rays), "--repeats", str(repeats), "--threads", str(threads), s], threads), timeout=1200)
                    for t in parse_md_tables(out):
                        for row in t:
                            set_name = row["_title"].split(",")[1].split()[0] if "," in row["_title"] else "?"
                            rows.append({"scene": name, "set": set_name, "kernel": row["kernel"],
                                         "stream": int(num(row["stream"]) or 1), "run": r, "mrays": num(row["Mrays/s"]),
                                         "x_embree1": num(row["x Embree 1"]), "x_single": num(row["x single"]),
                                         "util": num(row.get("rays/node visit")), "nodes": num(row.get("nodes/ray")),
                                         "tris": num(row.get("tris/ray")), "source": "bench_stream"})
                except Exception as e:
                    errors.append(f"bench_stream {name}: {e}")
                    log(f"bench_stream failed: {e}")
    if not bt:
        errors.append("bench_traverse not built: section 6 lacks single/packet/Embree 1/8/16 rows")
    if not bs:
        errors.append("bench_stream not built: section 6 lacks drst/orst/Embree 1M rows")
    return rows


def bvh_build(build, scenes, runs, repeats, thread_counts, errors):
    """Rows per (scene, threads, run) from bench_bvh_build."""
    exe = _exe(build, "bench_bvh_build")
    if not exe:
        errors.append("bench_bvh_build not built: section 7 is empty")
        return []
    rows = []
    for r in range(runs):
        log(f"BVH build: run {r + 1}/{runs}")
        try:
            # RS_FORCE_ISA=avx2 / avx512 forces Embree's ISA too (our builder has one code path)
            isa = os.environ.get("RS_FORCE_ISA", "")
            isa_args = ["--embree-isa", isa] if isa in ("avx2", "avx512") else []
            # one process per thread count, so that the 1-thread one is pinned (common.pinned)
            out = ""
            for k, th in enumerate(thread_counts):
                o, err = run(pinned([exe, "--repeats", str(repeats), "--threads", str(th)] + isa_args + scenes, th),
                             timeout=1800)
                out += o + "\n"
                for line in err.splitlines():
                    if line.startswith("skip") and r == 0 and k == 0:
                        errors.append(f"bench_bvh_build: {line}")
            for t in parse_md_tables(out):
                for row in t:
                    cpu = row.get("CPU ms ours / MEDIUM", "").split("/")
                    sah = row.get("SAH cost (SBVH)", "").replace("(", " ").replace(")", " ").split()
                    rows.append({
                        "scene": row["scene"], "tris": int(num(row["tris"]) or 0), "threads": int(num(row["thr"]) or 0),
                        "run": r, "ours_ms": num(row["ours ms"]), "ours_mtris": num(row["ours Mtris/s"]),
                        "medium_ms": num(row["Embree MEDIUM ms"]), "x_medium": num(row["ours/MEDIUM speed"]),
                        "sbvh_ms": num(row["ours SBVH ms"]), "high_ms": num(row["Embree HIGH ms"]),
                        "x_high": num(row["SBVH/HIGH speed"]), "sah": num(sah[0]) if sah else None,
                        "sah_sbvh": num(sah[1]) if len(sah) > 1 else None, "nodes": num(row["nodes"]),
                        "mib": num(row["MiB"]), "cpu_ms_ours": num(cpu[0]) if cpu else None,
                        "cpu_ms_medium": num(cpu[1]) if len(cpu) > 1 else None})
        except Exception as e:
            errors.append(f"bench_bvh_build: {e}")
            log(f"bench_bvh_build failed: {e}")
    return rows


def shading(build, repeats, min_time, errors):
    """Rows {name, label, mpts, util, ns_per_ray} (median aggregates) from bench_shade."""
    exe = _exe(build, "bench_shade")
    if not exe:
        errors.append("bench_shade not built: the shading micro-benchmark is missing")
        return []
    log("shading micro-benchmark (Google Benchmark)")
    try:
        out, _ = run([exe, "--benchmark_format=json", f"--benchmark_repetitions={repeats}",
                      f"--benchmark_min_time={min_time}", "--benchmark_report_aggregates_only=true"], timeout=900)
        d = json.loads(out)
    except Exception as e:
        errors.append(f"bench_shade: {e}")
        return []
    rows = {}
    for b in d.get("benchmarks", []):
        agg = b.get("aggregate_name")
        if agg not in ("median", "min", "max") and agg is not None:
            continue
        if b.get("error_occurred"):
            continue
        key = b.get("run_name", b["name"])
        row = rows.setdefault(key, {"name": key, "label": b.get("label", "")})
        for c in ("Mpts/s", "simd_util", "ns/ray"):
            if c in b:
                row[f"{c}_{agg or 'median'}"] = b[c]
    return list(rows.values())
