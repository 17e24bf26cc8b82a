#!/usr/bin/env python3
"""Plots what one drone costs the simulator against N (from the CSV scripts/scale_cost.py
writes): CPU per drone per simulated second, peak memory per drone and the most peers one drone
stored, log-log, one line per label. Writes an SVG and, with headless Chromium (a dependency of the viewer), the PNG beside it.

Usage: scripts/plot_scale_cost.py results/scale/cost.csv results/scale/per_drone_cost.png
"""
import csv
import math
import os
import subprocess
import sys
import tempfile

W, H = 1560, 460
PANEL_W, PANEL_H = 400, 320
COLORS = {"after": "#1f77b4", "before": "#d62728"}


def log_ticks(lo, hi):
    ticks = []
    e = math.floor(math.log10(lo))
    while 10 ** e <= hi * 1.0001:
        for m in (1, 2, 5):
            v = m * 10 ** e
            if lo / 1.0001 <= v <= hi * 1.0001:
                ticks.append(v)
        e += 1
    return ticks


def fmt(v):
    return f"{v:g}" if v >= 0.01 else f"{v:.0e}"


def label_text(y):
    return f"{y:.0f}" if y >= 100 else f"{y:.3g}"


def panel(x0, y0, title, ylabel, rows, key, xs_all):
    ys = [float(r[key]) for r in rows if float(r[key]) > 0]
    ylo = 10 ** math.floor(math.log10(min(ys)))
    yhi = 10 ** math.ceil(math.log10(max(ys)))
    xlo, xhi = 5, 2000

    def px(x):
        return x0 + (math.log10(x) - math.log10(xlo)) / (math.log10(xhi) - math.log10(xlo)) * PANEL_W

    def py(y):
        return y0 + PANEL_H - (math.log10(y) - math.log10(ylo)) / (
            math.log10(yhi) - math.log10(ylo)) * PANEL_H

    out = [f'<rect x="{x0}" y="{y0}" width="{PANEL_W}" height="{PANEL_H}" fill="none" '
           'stroke="#444"/>',
           f'<text x="{x0 + PANEL_W / 2}" y="{y0 - 12}" text-anchor="middle" '
           f'font-size="15" font-weight="bold">{title}</text>',
           f'<text x="{x0 + PANEL_W / 2}" y="{y0 + PANEL_H + 40}" text-anchor="middle" '
           'font-size="13">drones N (log scale)</text>',
           f'<text transform="translate({x0 - 58},{y0 + PANEL_H / 2}) rotate(-90)" '
           f'text-anchor="middle" font-size="13">{ylabel}</text>']
    for x in xs_all:
        out.append(f'<line x1="{px(x)}" y1="{y0}" x2="{px(x)}" y2="{y0 + PANEL_H}" '
                   'stroke="#ddd"/>')
        out.append(f'<text x="{px(x)}" y="{y0 + PANEL_H + 18}" text-anchor="middle" '
                   f'font-size="12">{x}</text>')
    for y in log_ticks(ylo, yhi):
        out.append(f'<line x1="{x0}" y1="{py(y)}" x2="{x0 + PANEL_W}" y2="{py(y)}" '
                   'stroke="#eee"/>')
        out.append(f'<text x="{x0 - 6}" y="{py(y) + 4}" text-anchor="end" '
                   f'font-size="11">{fmt(y)}</text>')
    for rank, label in enumerate(sorted({r["label"] for r in rows})):
        pts = sorted((int(r["drones"]), float(r[key])) for r in rows if r["label"] == label)
        color = COLORS.get(label, "#2ca02c")
        path = " ".join(f"{'M' if i == 0 else 'L'}{px(x):.1f},{py(y):.1f}"
                        for i, (x, y) in enumerate(pts))
        out.append(f'<path d="{path}" fill="none" stroke="{color}" stroke-width="2.5"/>')
        for x, y in pts:
            out.append(f'<circle cx="{px(x):.1f}" cy="{py(y):.1f}" r="4" fill="{color}"/>')
            dy = -8 if rank == 1 else 16  # "before" above its points, "after" below
            out.append(f'<text x="{px(x) + 6:.1f}" y="{py(y) + dy:.1f}" font-size="11" '
                       f'fill="{color}">{label_text(y)}</text>')
    return out


def main():
    src, png = sys.argv[1], sys.argv[2]
    with open(src) as f:
        rows = list(csv.DictReader(f))
    xs_all = sorted({int(r["drones"]) for r in rows})
    svg = [f'<svg xmlns="http://www.w3.org/2000/svg" width="{W}" height="{H}" '
           'font-family="DejaVu Sans, sans-serif">',
           f'<rect width="{W}" height="{H}" fill="white"/>']
    svg += panel(80, 50, "CPU per drone per simulated second", "ms", rows,
                 "cpu_per_drone_ms_per_sim_s", xs_all)
    svg += panel(590, 50, "Peak memory per drone (process / N)", "KB", rows,
                 "mem_per_drone_kb", xs_all)
    svg += panel(1100, 50, "Most peers one drone stores", "peers", rows, "max_peers_stored",
                 xs_all)
    ly = H - 22
    lx = 90
    for label in sorted({r["label"] for r in rows}):
        color = COLORS.get(label, "#2ca02c")
        svg.append(f'<rect x="{lx}" y="{ly - 10}" width="14" height="14" fill="{color}"/>')
        svg.append(f'<text x="{lx + 20}" y="{ly + 2}" font-size="13">{label}</text>')
        lx += 120
    svg.append(f'<text x="{lx + 20}" y="{ly + 2}" font-size="12" fill="#555">scale_N, cdd, '
               '100 ms, fixed compute, 1 thread; CPU: (CPU(T) - CPU(1 s)) / (N (T - 1 s))</text>')
    svg.append("</svg>")
    svg_path = os.path.splitext(png)[0] + ".svg"
    with open(svg_path, "w") as f:
        f.write("\n".join(svg) + "\n")
    with tempfile.TemporaryDirectory() as tmp:
        html = os.path.join(tmp, "plot.html")
        with open(html, "w") as f:
            f.write('<html><body style="margin:0">' + "\n".join(svg) + "</body></html>")
        subprocess.run(["chromium", "--headless", "--no-sandbox", "--disable-gpu",
                        f"--user-data-dir={tmp}/profile", f"--window-size={W},{H}",
                        f"--screenshot={os.path.abspath(png)}", "file://" + html],
                       check=True, capture_output=True)
    print("wrote", svg_path, "and", png)


if __name__ == "__main__":
    main()
