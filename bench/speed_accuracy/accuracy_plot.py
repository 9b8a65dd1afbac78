#!/usr/bin/python3
"""Draws speed against accuracy on the seed's own figures as SVG + PNG next to the CSVs.

  resolution_crack_cube.csv + resolution_cylinder.csv -> speed_accuracy.svg, speed_accuracy.png
  (a) crack cube, Paper IV Table IV at p0 = 0: |alpha - 1.694| against the one-thread time of
      the five packings; (b) lab cylinder, Paper III Table 2 at 85 MPa: each fraction's error
      in percentage points against the one-thread time of one run.

usage: accuracy_plot.py [FOLDER]     (default: this file's folder)

Resolution (particle diameter) and dt_safety share the axes. A point is the estimate (the
fines regression on the summed FSD; the cylinder's seed mean); its bar spans the smallest to
the largest single-packing error, so it never reaches below zero. Failures are drawn on the
upper edge: x diverged, v fit not converged, open square too few fragment sizes. A star marks
the cheapest setting within the thesis's own error (Table IV's 0.263; the slow test's 12
points for every Table 2 fraction), which is also printed. Needs Debian's python3-matplotlib
(/usr/bin/python3).
"""
import csv
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

plt.rcParams.update({"svg.hashsalt": "brisance", "font.size": 9})

ALPHA_ERR = 0.263  # Paper IV Table IV, p0 = 0
BAND_PP = 12.0  # tests/api/test_thesis_targets_slow.cpp
FRACTIONS = (("crushing", "crushing", "C0"), ("branching_merging", "branching–merging", "C1"),
             ("boulders", "boulders", "C2"))
FAIL_MARK = {"diverged": ("x", "diverged"), "fit_not_converged": ("v", "fit not converged"),
             "too_few_sizes": ("s", "too few fragment sizes")}
DEFAULT_DT = 0.5


def read(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def num(row, key):
    try:
        return float(row.get(key, ""))
    except (TypeError, ValueError):
        return math.nan


def mark_failures(ax, fails, y):
    """Failures on the upper edge at their cost (or the axis' left end when they have none)."""
    seen = set()
    for x, status, label in fails:
        marker, name = FAIL_MARK.get(status, ("x", status))
        if math.isnan(x):
            x = ax.get_xlim()[0] * 1.2
        ax.plot([x], [y], marker=marker, color="C3", mfc="none", ms=7, ls="none",
                label=None if status in seen else name, clip_on=False)
        ax.annotate(label, (x, y), textcoords="offset points", xytext=(0, -11), ha="center",
                    fontsize=7, color="C3")
        seen.add(status)


def cube_panel(ax, rows):
    levels = {}
    for r in rows:
        levels.setdefault((num(r, "particle_diameter_mm"), num(r, "dt_safety")), []).append(r)
    fails, best = [], None
    series = {"resolution": [], "dt": []}
    for (d, dt), rs in sorted(levels.items(), key=lambda kv: (-kv[0][0], kv[0][1])):
        pooled = [r for r in rs if r["packing"] == "all"]
        singles = [r for r in rs if r["packing"] != "all"]
        if not pooled:
            continue
        p = pooled[0]
        x = num(p, "cpu_s")
        fitted = [num(r, "abs_error") for r in singles if r["status"] == "ok"]
        label = ("d %g mm" % d) if dt == DEFAULT_DT else ("dt %.1f" % dt)
        for r in singles:
            if r["status"] not in ("ok", "missing", "running"):
                fails.append((num(r, "cpu_s") * 5, r["status"], "%s s%s" % (label, r["packing"])))
        if p["status"] != "ok":
            fails.append((x, p["status"], label))
            continue
        y = max(num(p, "abs_error"), 1e-3)  # an exact hit stays on the log axis
        kind = "resolution" if dt == DEFAULT_DT else "dt"
        series[kind].append((x, y, min(fitted, default=y), max(fitted, default=y), label,
                             len(fitted)))
        if p["within_thesis"] == "True" and (best is None or x < best[0]):
            best = (x, y, label)
    for kind, colour, marker, name in (("resolution", "C0", "o", "particle diameter (dt 0.5)"),
                                       ("dt", "C1", "D", "dt_safety (d 0.1 mm)")):
        pts = sorted(series[kind])
        if kind == "dt":  # chain the dt points through the d = 0.1 mm resolution point
            base = [s for s in series["resolution"] if s[4] == "d 0.1 mm"]
            pts = sorted(base + pts)
        if not pts:
            continue
        xs, ys = [s[0] for s in pts], [s[1] for s in pts]
        ax.plot(xs, ys, marker=marker, color=colour, label=name, ms=5)
        for x, y, lo, hi, label, n in pts:
            if label and (kind == "resolution" or not label.startswith("d ")):
                ax.vlines(x, lo, hi, color=colour, alpha=0.5, lw=3)
                ax.annotate("%s (%d/5)" % (label, n), (x, y), textcoords="offset points",
                            xytext=(4, 4), fontsize=7, color=colour)
    ax.axhline(ALPHA_ERR, color="grey", ls="--", lw=1, label="Table IV's ±0.263")
    if best:
        ax.plot([best[0]], [best[1]], marker="*", ms=14, color="gold", mec="k", ls="none",
                label="cheapest within ±0.263", zorder=5)
        print("crack cube: cheapest within Table IV's 0.263: %s (%.0f CPU s for 5 packings, "
              "|alpha - 1.694| = %.3f)" % (best[2], best[0], best[1]))
    else:
        print("crack cube: no setting within Table IV's 0.263")
    ax.set(xscale="log", yscale="log", xlabel="one-thread time of the 5 packings [CPU s]",
           ylabel="|α − 1.694|  (fines regression, summed FSD)",
           title="(a) crack cube, Paper IV Table IV at p0 = 0")
    lows = [s[2] for kind in series.values() for s in kind] + [ALPHA_ERR]
    ax.set_ylim(min(lows) / 2, 3)
    mark_failures(ax, fails, 2.2)
    ax.legend(fontsize=7, loc="lower left")


def cylinder_panel(ax, rows):
    fails, best = [], None
    groups = {}
    for r in rows:
        key = (num(r, "particle_diameter_mm"), num(r, "dt_safety"))
        groups.setdefault(key, []).append(r)
    means = {k: [r for r in rs if r["seed"] == "mean"] for k, rs in groups.items()}
    for (d, dt), rs in groups.items():
        label = ("d %g mm" % d) if dt == DEFAULT_DT else ("d %g, dt %.1f" % (d, dt))
        for r in rs:
            if r["seed"] != "mean" and r["status"] not in ("ok", "missing", "running"):
                fails.append((num(r, "cpu_s"), r["status"], "%s s%s" % (label, r["seed"])))
    for frac, name, colour in FRACTIONS:
        for kind, marker, ls in (("resolution", "o", "-"), ("dt", "D", ":")):
            pts = []
            for (d, dt), m in means.items():
                if not m or (kind == "resolution") != (dt == DEFAULT_DT):
                    continue
                seeds = [abs(num(r, frac + "_error_pp")) for r in groups[(d, dt)]
                         if r["seed"] != "mean" and r["status"] == "ok"]
                y = abs(num(m[0], frac + "_error_pp"))
                pts.append((num(m[0], "cpu_s"), y, min(seeds), max(seeds), d, dt, len(seeds)))
            if not pts:
                continue
            pts.sort()
            ax.plot([p[0] for p in pts], [p[1] for p in pts], marker=marker, ls=ls, color=colour,
                    ms=5, mfc=colour if kind == "resolution" else "none",
                    label=name if kind == "resolution" else name + ", dt_safety")
            for x, y, lo, hi, d, dt, n in pts:
                ax.vlines(x, lo, hi, color=colour, alpha=0.4, lw=3)
                if frac == "crushing":
                    text = ("%g mm (%d)" % (d, n)) if kind == "resolution" else ("dt %.1f" % dt)
                    ax.annotate(text, (x, 0), textcoords="offset points", xytext=(0, 3),
                                ha="center", fontsize=7, color="k")
    for (d, dt), m in means.items():
        if m and m[0]["within_band"] == "True":
            x = num(m[0], "cpu_s")
            if best is None or x < best[0]:
                best = (x, num(m[0], "max_abs_error_pp"), d, dt)
    ax.axhline(BAND_PP, color="grey", ls="--", lw=1, label="slow test's 12-point band")
    if best:
        ax.plot([best[0]], [best[1]], marker="*", ms=14, color="gold", mec="k", ls="none",
                label="cheapest with all three within 12", zorder=5)
        print("cylinder: cheapest with every fraction within 12 points: d %g mm dt %.1f "
              "(%.0f CPU s a run, largest error %.1f points)" % (best[2:] + best[:2]))
    else:
        print("cylinder: no setting has all three Table 2 fractions within 12 points")
    top = max([abs(num(r, f + "_error_pp")) for r in rows for f, _, _ in FRACTIONS
               if not math.isnan(num(r, f + "_error_pp"))] + [BAND_PP]) * 1.15
    ax.set(xscale="log", ylim=(0, top), xlabel="one-thread time of one run [CPU s]",
           ylabel="|fraction − Table 2|  [percentage points]",
           title="(b) lab cylinder, Paper III Table 2 at 85 MPa (mpf_eq3)")
    mark_failures(ax, fails, top)
    ax.legend(fontsize=7, loc="center left")


def main():
    if len(sys.argv) > 2 or (len(sys.argv) == 2 and sys.argv[1] in ("-h", "--help")):
        sys.exit(__doc__)
    folder = sys.argv[1] if len(sys.argv) == 2 else os.path.dirname(os.path.abspath(__file__))
    fig, ax = plt.subplots(1, 2, figsize=(11, 4.2))
    for a, name, panel in ((ax[0], "resolution_crack_cube.csv", cube_panel),
                           (ax[1], "resolution_cylinder.csv", cylinder_panel)):
        path = os.path.join(folder, name)
        if os.path.exists(path):
            panel(a, read(path))
        else:
            print("%s absent, panel left empty" % name)
    for ext in ("svg", "png"):
        fig.savefig(os.path.join(folder, "speed_accuracy." + ext), dpi=130, bbox_inches="tight",
                    metadata={"Date": None} if ext == "svg" else None)
    print("wrote speed_accuracy.svg, speed_accuracy.png")


if __name__ == "__main__":
    main()
