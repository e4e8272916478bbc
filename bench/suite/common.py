"""Shared helpers of the benchmark suite: running commands, statistics, CSV and Markdown I/O."""
import csv
import json
import os
import shutil
import statistics
import subprocess
import sys
import time


def log(msg):
    """Progress line on stderr (stdout stays clean)."""
    print(f"[bench {time.strftime('%H:%M:%S')}] {msg}", file=sys.stderr, flush=True)


def pinned(cmd, threads):
    """cmd run on one fixed CPU when it uses one thread: the vCPUs of a shared VM can differ in
    speed (on the Zen 5 VM of 2026-12-18 vCPU 1 rendered 15-20 % slower than vCPU 0, the same
    binary back to back), so unpinned 1-thread runs land on either and their ratios scatter.
    RS_BENCH_CPU picks the CPU (default: the lowest this process may run on, CPU 0 on a whole machine;
    'none': no pinning)."""
    if threads != 1:
        return list(cmd)
    cpu = os.environ.get("RS_BENCH_CPU") or str(min(os.sched_getaffinity(0)))
    if cpu == "none" or not shutil.which("taskset"):
        return list(cmd)
    return ["taskset", "-c", cpu] + list(cmd)


def run(cmd, env=None, timeout=None, check=True):
    """Runs cmd (a list), returns (stdout, stderr). Raises RuntimeError with stderr on failure."""
    full_env = dict(os.environ)
    if env:
        full_env.update(env)
    p = subprocess.run(cmd, capture_output=True, text=True, env=full_env, timeout=timeout)
    if check and p.returncode != 0:
        raise RuntimeError(f"{' '.join(cmd)} failed ({p.returncode}): {p.stderr.strip()[-500:]}")
    return p.stdout, p.stderr


def med(xs):
    xs = [x for x in xs if x is not None]
    return statistics.median(xs) if xs else None


def summary(xs):
    """(median, min, max) of the non-None values, or (None, None, None)."""
    xs = [x for x in xs if x is not None]
    if not xs:
        return None, None, None
    return statistics.median(xs), min(xs), max(xs)


def paired_ratio(a, b):
    """Median/min/max of a[r] / b[r] over repeats r where both exist: ratios within one repeat."""
    rs = [x / y for x, y in zip(a, b) if x is not None and y not in (None, 0)]
    return summary(rs)


def fmt(x, digits=2):
    if x is None:
        return "–"
    if isinstance(x, str):
        return x
    return f"{x:.{digits}f}"


def fmt_range(m, lo, hi, digits=2):
    """'median (min–max)'."""
    if m is None:
        return "–"
    return f"{m:.{digits}f} ({lo:.{digits}f}–{hi:.{digits}f})"


def write_csv(path, header, rows):
    os.makedirs(os.path.dirname(path), exist_ok=True)
    with open(path, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(header)
        for r in rows:
            w.writerow(["" if v is None else (f"{v:.6g}" if isinstance(v, float) else v) for v in r])


def md_table(header, rows, align=None):
    """Markdown table; align is a string of 'l'/'r' per column (default: first left, rest right)."""
    align = align or ("l" + "r" * (len(header) - 1))
    out = ["| " + " | ".join(header) + " |",
           "|" + "|".join("---" if a == "l" else "---:" for a in align) + "|"]
    for r in rows:
        out.append("| " + " | ".join(str(v) for v in r) + " |")
    return "\n".join(out) + "\n"


def parse_md_tables(text):
    """All Markdown tables in text as lists of dicts (header -> cell); '### title' lines before a
    table are kept in each row under the key '_title'."""
    tables, title, lines = [], "", text.splitlines()
    i = 0
    while i < len(lines):
        line = lines[i].strip()
        if line.startswith("###"):
            title = line.lstrip("#").strip()
        if line.startswith("|") and i + 1 < len(lines) and lines[i + 1].strip().startswith("|---"):
            header = [c.strip() for c in line.strip("|").split("|")]
            rows = []
            i += 2
            while i < len(lines) and lines[i].strip().startswith("|"):
                cells = [c.strip() for c in lines[i].strip().strip("|").split("|")]
                row = dict(zip(header, cells))
                row["_title"] = title
                rows.append(row)
                i += 1
            tables.append(rows)
            continue
        i += 1
    return tables


def num(s):
    """Float of a table cell, or None."""
    try:
        return float(str(s).split()[0])
    except (ValueError, IndexError):
        return None


def save_json(path, obj):
    os.makedirs(os.path.dirname(path), exist_ok=True)
    with open(path, "w") as f:
        json.dump(obj, f, indent=1, sort_keys=True)
