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


DT_MARK = {0.3: "s", 0.5: "o", 0.7: "D", 0.9: "^"}


def dt_marker(dt):
    return DT_MARK.get(round(dt, 1), "P")


def draw_lines(ax, points, colour, label):
    """points: {(d, dt): (x, y)}. Solid through the diameters at each dt_safety, dotted through
    the dt_safety values at each diameter; every point with its dt_safety's marker."""
    for solid, key in ((True, lambda k: k[1]), (False, lambda k: k[0])):
        groups = {}
        for k, xy in points.items():
            groups.setdefault(key(k), []).append(xy)
        for value, xys in groups.items():
            if len(xys) > 1:
                xys.sort()
                main = solid and value == DEFAULT_DT  # the default step's resolution line
                ax.plot([p[0] for p in xys], [p[1] for p in xys], color=colour,
                        ls="-" if solid else ":", lw=1.4 if main else 0.9,
                        alpha=1 if main or not solid else 0.5)
    for (d, dt), (x, y) in points.items():
        ax.plot([x], [y], marker=dt_marker(dt), color=colour, ms=5, ls="none",
                mfc=colour if dt == DEFAULT_DT else "none")
    ax.plot([], [], marker="o", color=colour, ls="-", label=label)


def dt_legend(ax, dts):
    for dt in sorted(dts):
        ax.plot([], [], marker=dt_marker(dt), color="k", ls="none", ms=5,
                mfc="k" if dt == DEFAULT_DT else "none", label="dt_safety %.1f" % dt)


def cube_panel(ax, rows):
    levels = {}
    for r in rows:
        levels.setdefault((num(r, "particle_diameter_mm"), num(r, "dt_safety")), []).append(r)
    fails, best, points, lows = [], None, {}, [ALPHA_ERR]
    for (d, dt), rs in sorted(levels.items()):
        pooled = [r for r in rs if r["packing"] == "all"]
        singles = [r for r in rs if r["packing"] != "all"]
        label = "d %g mm, dt %.1f" % (d, dt)
        for r in singles:
            if r["status"] not in ("ok", "missing", "running"):
                fails.append((num(r, "cpu_s") * 5, r["status"], "%s s%s" % (label, r["packing"])))
        if not pooled:
            continue
        p = pooled[0]
        x = num(p, "cpu_s")
        if p["status"] != "ok":
            fails.append((x, p["status"], label))
            continue
        y = max(num(p, "abs_error"), 1e-3)  # an exact hit stays on the log axis
        points[(d, dt)] = (x, y)
        fitted = [max(num(r, "abs_error"), 1e-3) for r in singles if r["status"] == "ok"]
        if fitted:
            ax.vlines(x, min(fitted), max(fitted), color="C0", alpha=0.35, lw=3)
            lows.append(min(fitted))
        if dt == DEFAULT_DT:
            ax.annotate("%g mm" % d, (x, y), textcoords="offset points", xytext=(4, 4),
                        fontsize=7, color="C0")
        if len(fitted) < 5:
            ax.annotate("%d/5 fitted" % len(fitted), (x, y), textcoords="offset points",
                        xytext=(4, -9), fontsize=6, color="C3")
        if p["within_thesis"] == "True" and (best is None or x < best[0]):
            best = (x, y, label)
    draw_lines(ax, points, "C0", "summed FSD of 5 packings (bar: single packings)")
    dt_legend(ax, {k[1] for k in points})
    ax.axhline(ALPHA_ERR, color="grey", ls="--", lw=1, label="Table IV's ±0.263")
    if best:
        ax.plot([best[0]], [best[1]], marker="*", ms=14, color="gold", mec="k", ls="none",
                label="cheapest within ±0.263", zorder=5)
        print("crack cube: cheapest within Table IV's 0.263: %s (%.0f CPU s for 5 packings, "
              "|alpha - 1.694| = %.3f)" % (best[2], best[0], best[1]))
    else:
        print("crack cube: no setting within Table IV's 0.263")
    ax.set(xscale="log", yscale="log", xlabel="one-thread time of the 5 packings [CPU s]",
           ylabel="|α − 1.694|  (fines regression)",
           title="(a) crack cube, Paper IV Table IV at p0 = 0")
    ax.set_ylim(min(lows) / 2, 4)
    mark_failures(ax, fails, 3)
    ax.legend(fontsize=7, loc="lower left")


def cylinder_panel(ax, rows):
    fails, best = [], None
    groups = {}
    for r in rows:
        groups.setdefault((num(r, "particle_diameter_mm"), num(r, "dt_safety")), []).append(r)
    means = {k: m[0] for k, rs in groups.items()
             for m in [[r for r in rs if r["seed"] == "mean"]] if m}
    for (d, dt), rs in groups.items():
        for r in rs:
            if r["seed"] != "mean" and r["status"] not in ("ok", "missing", "running"):
                fails.append((num(r, "cpu_s"), r["status"], "d %g, dt %.1f s%s" % (d, dt, r["seed"])))
    # Eq. 3's fit not identified (f_bm at its bound, no errors): said in the legend
    unidentified = any(m["identified"] == "False" for m in means.values())
    for frac, name, colour in FRACTIONS:
        points = {}
        for (d, dt), m in means.items():
            seeds = [abs(num(r, frac + "_error_pp")) for r in groups[(d, dt)]
                     if r["seed"] != "mean" and r["status"] == "ok"]
            x, y = num(m, "cpu_s"), abs(num(m, frac + "_error_pp"))
            points[(d, dt)] = (x, y)
            ax.vlines(x, min(seeds), max(seeds), color=colour, alpha=0.35, lw=3)
            if frac == "crushing" and dt == DEFAULT_DT:
                ax.annotate("%g mm (%d)" % (d, len(seeds)), (x, 0), textcoords="offset points",
                            xytext=(0, 3), ha="center", fontsize=7)
        if frac == "branching_merging" and unidentified:
            name += " (f_bm at its bound: fit not identified)"
        draw_lines(ax, points, colour, name)
    dt_legend(ax, {k[1] for k in means})
    for (d, dt), m in means.items():
        if m["within_band"] == "True":
            x = num(m, "cpu_s")
            if best is None or x < best[0]:
                best = (x, num(m, "max_abs_error_pp"), d, dt)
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
    ax.legend(fontsize=7, loc="upper left", bbox_to_anchor=(1.01, 1))


def main():
    if len(sys.argv) > 2 or (len(sys.argv) == 2 and sys.argv[1] in ("-h", "--help")):
        sys.exit(__doc__)
    folder = sys.argv[1] if len(sys.argv) == 2 else os.path.dirname(os.path.abspath(__file__))
    fig, ax = plt.subplots(1, 2, figsize=(12.5, 4.4))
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
