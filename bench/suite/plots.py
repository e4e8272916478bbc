"""gnuplot figures: each plot is a .dat file plus a .gp script beside the PNG, so a figure can be
re-drawn (or restyled) with `gnuplot FILE.gp` from the results folder."""
import os
import shutil
import subprocess

from common import log

HEAD = """set terminal pngcairo size {w},{h} font "sans,10"
set output "{png}"
set title "{title}" noenhanced
set ylabel "{ylabel}" noenhanced
set key {key} noenhanced
set grid ytics
{colors}"""
# 14 distinguishable colours (the default cycle repeats after 8)
COLORS = ["#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd", "#8c564b", "#e377c2", "#7f7f7f", "#bcbd22",
          "#17becf", "#393b79", "#e7ba52", "#843c39", "#5254a3"]
COLOR_LINES = "".join(f'set linetype {i + 1} lc rgb "{c}" lw 1.5 pt {i % 7 + 1}\n' for i, c in enumerate(COLORS))
COLOR_LINES += f"set linetype cycle {len(COLORS)}\n"


def _q(s):
    return '"' + str(s).replace('"', "'") + '"'


def _v(x):
    return "NaN" if x is None else f"{x:.6g}"


def _draw(outdir, stem, script, dat_lines):
    dat = os.path.join(outdir, stem + ".dat")
    with open(dat, "w") as f:
        f.write("\n".join(dat_lines) + "\n")
    gp = os.path.join(outdir, stem + ".gp")
    with open(gp, "w") as f:
        f.write(script)
    if not shutil.which("gnuplot"):
        log("gnuplot not found: plots skipped (scripts written)")
        return None
    p = subprocess.run(["gnuplot", stem + ".gp"], cwd=outdir, capture_output=True, text=True)
    if p.returncode != 0:
        log(f"gnuplot {stem}: {p.stderr.strip()[-300:]}")
        return None
    return stem + ".png"


def grouped_bars(outdir, stem, title, ylabel, groups, series, values, logscale=False, w=1100, h=480):
    """Clustered bars with min-max error bars. values[(group, series)] = (median, min, max)."""
    lines = ["group " + " ".join(f"{_q(s)} {_q(s + '_min')} {_q(s + '_max')}" for s in series)]
    for g in groups:
        cells = []
        for s in series:
            m, lo, hi = values.get((g, s), (None, None, None))
            cells += [_v(m), _v(lo), _v(hi)]
        lines.append(_q(g) + " " + " ".join(cells))
    plots = ", ".join(f'"{stem}.dat" using {2 + 3 * i}:{3 + 3 * i}:{4 + 3 * i}:xtic(1) title {_q(s)}'
                      for i, s in enumerate(series))
    script = HEAD.format(w=w, h=h, png=stem + ".png", title=title, ylabel=ylabel, colors=COLOR_LINES,
                         key="outside right top" if len(series) > 4 else "top left")
    script += ("set style data histograms\nset style histogram errorbars gap 2 lw 1\n"
               "set style fill solid 0.8 border -1\nset xtics rotate by -35 noenhanced\nset yrange [0:*]\n"
               "set bars front\nset datafile missing 'NaN'\nset key autotitle columnhead\n")
    if logscale:
        script += "set logscale y\nset yrange [*:*]\n"
    script += f"plot {plots}\n"
    return _draw(outdir, stem, script, lines)


def stacked_bars(outdir, stem, title, ylabel, bars, stages, values, w=1300, h=520):
    """Stacked bars: one bar per label in bars, one segment per stage; values[(bar, stage)]."""
    lines = ["bar " + " ".join(_q(s) for s in stages)]
    for b in bars:
        lines.append(_q(b) + " " + " ".join(_v(values.get((b, s))) for s in stages))
    plots = ", ".join(f'"{stem}.dat" using {2 + i}{":xtic(1)" if i == 0 else ""} title {_q(s)}'
                      for i, s in enumerate(stages))
    script = HEAD.format(w=w, h=h, png=stem + ".png", title=title, ylabel=ylabel, colors=COLOR_LINES,
                         key="outside right top")
    script += ("set style data histograms\nset style histogram rowstacked\nset boxwidth 0.75\n"
               "set style fill solid 0.85 border -1\nset xtics rotate by -45 noenhanced font ',8'\n"
               "set datafile missing 'NaN'\nset yrange [0:*]\nset key autotitle columnhead\n")
    script += f"plot {plots}\n"
    return _draw(outdir, stem, script, lines)


def lines_plot(outdir, stem, title, xlabel, ylabel, xs, series, values, logx=True, w=900, h=480):
    """One line per series with min-max error bars over xs. values[(series, x)] = (median, min, max)."""
    lines = []
    blocks = []
    for i, s in enumerate(series):
        lines.append(f"# {s}")
        for x in xs:
            m, lo, hi = values.get((s, x), (None, None, None))
            lines.append(f"{x} {_v(m)} {_v(lo)} {_v(hi)}")
        lines += ["", ""]
        blocks.append(f'"{stem}.dat" index {i} using 1:2:3:4 with yerrorlines lw 2 title {_q(s)}')
    script = HEAD.format(w=w, h=h, png=stem + ".png", title=title, ylabel=ylabel, colors=COLOR_LINES,
                         key="outside right top")
    script += f'set xlabel "{xlabel}"\nset datafile missing "NaN"\nset offsets graph 0.04, graph 0.04, 0, 0\n'
    script += "set yrange [0:*]\n"
    if logx:
        script += "set logscale x 2\n"
    script += f"set xtics ({', '.join(f'{_q(x)} {x}' for x in xs)})\n"
    script += "plot " + ", ".join(blocks) + "\n"
    return _draw(outdir, stem, script, lines)
