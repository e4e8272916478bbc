"""What the report says about the machine, the build and the commit."""
import json
import os
import re

from common import run


def _cpu_model():
    model, flags = "unknown", set()
    try:
        with open("/proc/cpuinfo") as f:
            for line in f:
                if line.startswith("model name") and model == "unknown":
                    model = line.split(":", 1)[1].strip()
                elif line.startswith("flags") and not flags:
                    flags = set(line.split(":", 1)[1].split())
    except OSError:
        pass
    isa = [x for x in ("avx2", "fma", "avx512f", "avx512bw", "avx512vl", "avx512dq") if x in flags]
    return model, isa


def _cache_var(build_dir, name):
    try:
        with open(os.path.join(build_dir, "CMakeCache.txt")) as f:
            for line in f:
                m = re.match(rf"{name}(:\w+)?=(.*)", line.strip())
                if m:
                    return m.group(2)
    except OSError:
        pass
    return ""


def collect(repo, build_dir, raystream, threads):
    """Dict with cpu, isa, threads, compiler, flags, commit, load average."""
    model, cpu_isa = _cpu_model()
    info = {}
    try:
        out, _ = run([raystream, "info", "builtin:cornell", "--json"])
        info = json.loads(out)
    except Exception as e:  # the report still gets written
        info = {"isa": f"unknown ({e})"}
    compiler = _cache_var(build_dir, "CMAKE_CXX_COMPILER")
    try:
        ver = run([compiler, "--version"])[0].splitlines()[0] if compiler else "unknown"
    except Exception:
        ver = compiler or "unknown"
    native = _cache_var(build_dir, "RS_NATIVE").upper() in ("ON", "TRUE", "1")
    btype = _cache_var(build_dir, "CMAKE_BUILD_TYPE")
    flags = "-O3 " if btype == "Release" else ""
    flags += "-march=native" if native else "-march=x86-64-v3"
    flags += " (kernels: AVX2 -march=x86-64-v3, AVX-512 -march=x86-64-v4 -mprefer-vector-width=512)"
    try:
        commit = run(["git", "-C", repo, "rev-parse", "--short=12", "HEAD"])[0].strip()
        dirty = run(["git", "-C", repo, "status", "--porcelain", "--untracked-files=no"])[0].strip()
        if dirty:
            commit += " (working tree has uncommitted changes)"
    except Exception:
        commit = "unknown"
    try:
        with open("/proc/loadavg") as f:
            load = " ".join(f.read().split()[:3])
    except OSError:
        load = "unknown"
    return {
        "cpu": model,
        "cpu_flags": " ".join(cpu_isa),
        "cores": os.cpu_count(),
        "isa": info.get("isa", "unknown"),
        "threads": threads,
        "compiler": ver,
        "build_type": btype,
        "flags": flags,
        "commit": commit,
        "load_start": load,
    }


def load_now():
    try:
        with open("/proc/loadavg") as f:
            return " ".join(f.read().split()[:3])
    except OSError:
        return "unknown"
