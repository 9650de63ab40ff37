#!/usr/bin/env python3
"""Figure 10 of Siméon et al. 2004 from `regrasp bench` results: median planning time per alpha.

Reads the JSON lines written by `regrasp bench --alpha LIST` (one or more runs*.jsonl files, e.g.
the shards of one campaign) and writes an SVG: per alpha, the median of the chosen statistic
over all runs of the scene (an unsolved run counts with the time it used, i.e. about the time
limit, so the median is a lower bound when fewer than half the runs were solved), a bar from
the minimum to the maximum, and the success rate above each point. Standard library only.

  scripts/plot_alpha.py bench-results/runs.jsonl --scene Cage --out docs/images/figure10.svg
"""
import argparse
import json
import math
import statistics
import sys
from xml.sax.saxutils import escape


def load(paths, scene, metric):
    by_alpha = {}
    for path in paths:
        with open(path, encoding="utf-8") as f:
            for n, line in enumerate(f, 1):
                line = line.strip()
                if not line:
                    continue
                try:
                    row = json.loads(line)
                except json.JSONDecodeError as e:
                    sys.exit(f"{path}:{n}: not a JSON line ({e})")
                if scene and row.get("scene") != scene:
                    continue
                value = row.get(metric)
                if not isinstance(value, (int, float)):
                    continue
                by_alpha.setdefault(float(row["alpha"]), []).append((float(value), bool(row.get("solved"))))
    return by_alpha


def nice_ticks(lo, hi, count=5):
    span = hi - lo if hi > lo else 1.0
    step = 10 ** math.floor(math.log10(span / count))
    for m in (1, 2, 5, 10):
        if span / (step * m) <= count:
            step *= m
            break
    first = math.floor(lo / step) * step
    ticks = []
    t = first
    while t <= hi + 1e-9 * step:
        if t >= lo - 1e-9 * step:
            ticks.append(round(t, 10))
        t += step
    return ticks


def svg(by_alpha, title, ylabel):
    width, height = 640, 420
    left, right, top, bottom = 70, 20, 50, 60
    pw, ph = width - left - right, height - top - bottom
    alphas = sorted(by_alpha)
    points = []
    for a in alphas:
        values = [v for v, _ in by_alpha[a]]
        solved = sum(1 for _, s in by_alpha[a] if s)
        points.append((a, statistics.median(values), min(values), max(values), solved, len(values)))
    ymax = max(p[3] for p in points) * 1.12 or 1.0
    yticks = nice_ticks(0.0, ymax)
    ymax = max(ymax, yticks[-1])

    def x(a):
        return left + pw * a

    def y(v):
        return top + ph * (1.0 - v / ymax)

    out = [f'<svg xmlns="http://www.w3.org/2000/svg" width="{width}" height="{height}" '
           f'viewBox="0 0 {width} {height}" font-family="sans-serif" font-size="12">',
           f'<rect width="{width}" height="{height}" fill="white"/>',
           f'<text x="{width / 2}" y="24" text-anchor="middle" font-size="15">{escape(title)}</text>']
    # Axes, grid and ticks.
    out.append(f'<line x1="{left}" y1="{top + ph}" x2="{left + pw}" y2="{top + ph}" stroke="black"/>')
    out.append(f'<line x1="{left}" y1="{top}" x2="{left}" y2="{top + ph}" stroke="black"/>')
    for t in yticks:
        out.append(f'<line x1="{left}" y1="{y(t):.1f}" x2="{left + pw}" y2="{y(t):.1f}" stroke="#ddd"/>')
        out.append(f'<text x="{left - 6}" y="{y(t) + 4:.1f}" text-anchor="end">{t:g}</text>')
    for t in [i / 10 for i in range(11)]:
        out.append(f'<line x1="{x(t):.1f}" y1="{top + ph}" x2="{x(t):.1f}" y2="{top + ph + 5}" stroke="black"/>')
        out.append(f'<text x="{x(t):.1f}" y="{top + ph + 19}" text-anchor="middle">{t:g}</text>')
    out.append(f'<text x="{left + pw / 2}" y="{height - 18}" text-anchor="middle">alpha (share of Type1, CG∩CP, '
               f'expansions)</text>')
    out.append(f'<text x="18" y="{top + ph / 2}" text-anchor="middle" '
               f'transform="rotate(-90 18 {top + ph / 2})">{escape(ylabel)}</text>')
    # Min-max bars, the median polyline, points and success rates.
    for a, med, lo, hi, solved, n in points:
        out.append(f'<line x1="{x(a):.1f}" y1="{y(lo):.1f}" x2="{x(a):.1f}" y2="{y(hi):.1f}" stroke="#9ab" '
                   f'stroke-width="3"/>')
    path = " ".join(f"{x(a):.1f},{y(med):.1f}" for a, med, *_ in points)
    out.append(f'<polyline points="{path}" fill="none" stroke="#1f5fa8" stroke-width="2"/>')
    for a, med, lo, hi, solved, n in points:
        out.append(f'<circle cx="{x(a):.1f}" cy="{y(med):.1f}" r="4" fill="#1f5fa8"/>')
        out.append(f'<text x="{x(a):.1f}" y="{y(hi) - 6:.1f}" text-anchor="middle" font-size="10" '
                   f'fill="#444">{solved}/{n}</text>')
    out.append(f'<text x="{left + pw - 4}" y="{top + 14}" text-anchor="end" font-size="10" fill="#444">'
               f'line: median; bar: min-max; label: solved/runs</text>')
    out.append("</svg>")
    return "\n".join(out) + "\n"


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("jsonl", nargs="+", help="runs*.jsonl files written by regrasp bench")
    ap.add_argument("--scene", default="", help="scene name to plot (default: every row)")
    ap.add_argument("--metric", default="total_time_s", help="statistic on the y axis (default total_time_s)")
    ap.add_argument("--title", default="", help="plot title")
    ap.add_argument("--out", required=True, help="SVG file to write")
    args = ap.parse_args()
    by_alpha = load(args.jsonl, args.scene, args.metric)
    if not by_alpha:
        sys.exit(f"no rows with '{args.metric}'" + (f" for scene '{args.scene}'" if args.scene else ""))
    title = args.title or f"{args.scene or 'all scenes'}: median {args.metric} per alpha"
    with open(args.out, "w", encoding="utf-8") as f:
        f.write(svg(by_alpha, title, args.metric))
    for a in sorted(by_alpha):
        values = [v for v, _ in by_alpha[a]]
        print(f"alpha {a:g}: median {statistics.median(values):.3f} over {len(values)} runs, "
              f"{sum(1 for _, s in by_alpha[a] if s)} solved")


if __name__ == "__main__":
    main()
