#!/usr/bin/python3
"""One chart per scene, ours against the thesis's, from the CSVs in this folder, as SVG into
docs/figures/ (matplotlib; Debian's python3-matplotlib, hence /usr/bin/python3).

usage: figures.py [OUT_DIR]      (default: docs/figures of the repository)

  cylinder_table2.svg      Paper III Table 2: Eq. 3 crushing / branching-merging / boulder mass
                           fractions against P_peak (trials.csv: k_b 0.2, the chosen setting,
                           trial s5f where run to the end, else s5; and k_b 0.05, Paper III's
                           settings as stated, s1f where run to the end, else s1), the
                           +-12-point band.
  crack_cube_table_iv.svg  Paper IV Table IV: the fines' alpha (unweighted and 1/sqrt(ln s)
                           weighted) and s_f against p0 (crack_cube_table_iv.csv) with the
                           paper's values and standard errors; on the log s_f axis an error bar
                           that would reach zero or below is cut at the axis and marked, and
                           s_f without a cut-off (the paper's 2.62E30) is drawn at the top;
                           n(s) at p0 = -0.2 / 0 / +0.15 (n_s.csv) against Table IV's lines.
  inflation_ns.svg         Paper II Fig. 4(a): n(s) at 120 and 150 us (n_s.csv) with the fines
                           regression (estimator_lines.csv) and the thesis's slope -5/3.
  grinding_ns.svg          Paper II Fig. 4(c): n(s) with the crushing slope and the thesis's 2.9.
  disk_vs_fem.svg          Paper I Tables 4-5: radial cracks at the mantle and the crushed zone
                           (tensile and compressive measures) against the FEM (disk_vs_fem.csv).
A chart whose CSV rows are missing is skipped with a message.
"""
import csv
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
matplotlib.rcParams.update({"font.size": 9, "svg.hashsalt": "brisance", "svg.fonttype": "none"})


def rows(name):
    path = os.path.join(HERE, name)
    if not os.path.exists(path):
        return []
    with open(path) as f:
        return list(csv.DictReader(f))


def num(v):
    try:
        x = float(v)
        return x if math.isfinite(x) else None
    except (TypeError, ValueError):
        return None


def save(fig, out, name):
    fig.tight_layout()
    fig.savefig(os.path.join(out, name), metadata={"Date": None})
    plt.close(fig)
    print(os.path.join(out, name))


def cylinder(out):
    table2 = {35: (4.5, 1.5, 94.0), 85: (26.5, 19.6, 53.9), 166: (37.5, 55.3, 7.1)}
    trials = {r["trial"]: r for r in rows("trials.csv")}
    # A trial run to the end (s5f) replaces the one stopped early (s5) where both exist.
    series = [(("s5f", "s5"), "ours, k_b 0.2 (chosen at 85 MPa)", "C0", "o"),
              (("s1f", "s1"), "ours, Paper III settings as stated (k_b 0.05)", "C1", "s")]
    def trial(ids, p):
        return next((trials["%s-%d" % (i, p)] for i in ids if "%s-%d" % (i, p) in trials), None)
    if not any(trial(ids, 85) for ids, *_ in series):
        print("cylinder: no trials in trials.csv, skipped", file=sys.stderr)
        return
    fig, axes = plt.subplots(1, 3, figsize=(10, 3.4), sharey=True)
    P = sorted(table2)
    for k, (ax, title) in enumerate(zip(axes, ("crushing", "branching–merging", "boulders"))):
        ref = [table2[p][k] for p in P]
        ax.fill_between(P, [max(0, v - 12) for v in ref], [min(100, v + 12) for v in ref],
                        color="0.85", label="Table 2 ± 12 points")
        ax.plot(P, ref, "k^-", label="Paper III Table 2")
        key = ("crushing", "branching_merging", "boulders")[k]
        for ids, label, color, marker in series:
            pts = [(p, 100 * float(trial(ids, p)[key]), trial(ids, p)["t_reached_us"])
                   for p in P if trial(ids, p)]
            if not pts:
                continue
            ax.plot([p for p, _, _ in pts], [v for _, v, _ in pts], marker=marker, color=color,
                    ls="--", label=label)
            if k == 0:
                for p, v, t in pts:
                    ax.annotate("%.0f µs" % float(t), (p, v), textcoords="offset points",
                                xytext=(4, -10 if ids[0] == "s1f" else 4), fontsize=7, color=color)
        ax.set_title(title)
        ax.set_xlabel("P_peak (MPa)")
        ax.set_xticks(P)
        ax.set_ylim(0, 100)
    axes[0].set_ylabel("mass fraction, Eq. 3 fit (%)")
    axes[1].legend(fontsize=7, loc="upper left")
    fig.suptitle("Lab cylinder, Paper III Table 2 (labels: simulated time reached)", fontsize=9)
    save(fig, out, "cylinder_table2.svg")


def crack_cube(out):
    data = rows("crack_cube_table_iv.csv")
    if not data:
        print("crack cube: crack_cube_table_iv.csv missing, skipped", file=sys.stderr)
        return
    paper = {-0.2: (2.357, 0.082, None, 0), -0.15: (2.328, 0.444, 14.87, 21.60),
             -0.1: (1.969, 0.227, 11.10, 4.83), -0.05: (1.657, 0.245, 4.84, 1.26),
             0.0: (1.694, 0.263, 5.07, 1.78), 0.05: (1.881, 0.250, 8.95, 3.46),
             0.07: (1.782, 0.220, 7.12, 2.44), 0.1: (1.702, 0.185, 4.80, 1.13),
             0.15: (1.524, 0.175, 4.24, 0.83)}  # Table IV; s_f None: 2.62E30, no cut-off
    fig, (a1, a2, a3) = plt.subplots(1, 3, figsize=(14, 3.8))
    pp = sorted(paper)
    a1.errorbar(pp, [paper[p][0] for p in pp], yerr=[paper[p][1] for p in pp], fmt="k^",
                capsize=3, label="Paper IV Table IV (± s.e.)")
    a1.axhline(5 / 3, color="0.6", ls=":", lw=1, label="5/3")
    p0 = [float(r["p0"]) for r in data]
    for key, label, color, dx in (("fines", "ours, unweighted (as Table IV)", "C0", -0.006),
                                  ("weighted", "ours, weights 1/√ln s", "C2", 0.006)):
        a = [num(r["%s_alpha" % key]) for r in data]
        e = [num(r["%s_alpha_err" % key]) or 0 for r in data]
        ok = [i for i, v in enumerate(a) if v is not None]
        a1.errorbar([p0[i] + dx for i in ok], [a[i] for i in ok], yerr=[e[i] for i in ok],
                    fmt="o", color=color, capsize=3, label=label)
    a1.set_xlabel("p0 = P_conf / P_app")
    a1.set_ylabel("fines exponent α")
    a1.set_title("α of ln n = ln C1 − α ln s − s/s_f (5 packings summed)")
    a1.legend(fontsize=7)
    # s_f on a log axis: a bar reaching zero or below is cut at the axis bottom (marked "v").
    lo_axis, hi_axis = 0.5, 5e3
    def sf_points(vals, errs):
        ys, lo, hi, cut, none = [], [], [], [], []
        for k, (v, e) in enumerate(zip(vals, errs)):
            if v is None or v >= hi_axis:
                none.append(k)
                continue
            e = e or 0
            bottom = v - e if v - e > lo_axis else lo_axis
            if v - e <= lo_axis:
                cut.append(k)
            ys.append(k)
            lo.append(v - bottom)
            hi.append(min(e, hi_axis - v))
        return ys, lo, hi, cut, none
    for label, xs, vals, errs, fmt, color, dx in (
            ("Paper IV (± s.e.)", pp, [paper[p][2] for p in pp], [paper[p][3] for p in pp],
             "^", "k", 0),
            ("ours, unweighted", p0, [num(r["fines_s_f"]) if r["fines_cutoff"] == "True" else None
                                      for r in data],
             [num(r["fines_s_f_err"]) for r in data], "o", "C0", 0.008)):
        ys, lo, hi, cut, none = sf_points(vals, errs)
        a2.errorbar([xs[k] + dx for k in ys], [vals[k] for k in ys], yerr=[lo, hi], fmt=fmt,
                    color=color, capsize=3, label=label)
        a2.plot([xs[k] + dx for k in cut], [lo_axis * 1.08] * len(cut), "v", color=color, ms=5)
        a2.plot([xs[k] + dx for k in none], [hi_axis / 1.15] * len(none), fmt, color=color,
                mfc="none", ms=7)
    a2.set_yscale("log")
    a2.set_ylim(lo_axis, hi_axis)
    a2.set_xlabel("p0 = P_conf / P_app")
    a2.set_ylabel("s_f (particles)")
    a2.set_title("cut-off s_f (open marks at top: no cut-off; v: bar reaches ≤ 0)", fontsize=8)
    a2.legend(fontsize=7, loc="center left")
    # Paper IV Fig. 5(b): n(s) at three levels against Table IV's own fitted lines.
    ln_c1 = {-0.2: 6.32, 0.0: 7.68, 0.15: 8.14}
    ns = rows("n_s.csv")
    for k, p in enumerate(sorted(ln_c1)):
        pts = [(float(r["s"]), float(r["n"])) for r in ns if r["id"] == "cube_p0_%g" % p]
        if not pts:
            continue
        color = "C%d" % (k + 3)
        a3.loglog([s for s, _ in pts], [n for _, n in pts], "o", color=color, ms=4,
                  label="ours, p0 = %+g" % p)
        a, sf = paper[p][0], paper[p][2]
        x = [1 + i * 0.25 for i in range(57)]
        a3.loglog(x, [math.exp(ln_c1[p] - a * math.log(v) - (v / sf if sf else 0)) for v in x],
                  "-", color=color, lw=1, label="Paper IV fit, p0 = %+g" % p)
    a3.set_xlabel("fragment size s (particles)")
    a3.set_ylabel("n(s), 5 packings summed")
    a3.set_title("n(s) against Table IV's fitted lines (Paper IV Fig. 5b)", fontsize=8)
    a3.legend(fontsize=6)
    fig.suptitle("Crack cube 3 mm, 0.1 mm, Paper IV Table IV", fontsize=9)
    save(fig, out, "crack_cube_table_iv.svg")


def ns_chart(out, ids, labels, thesis_exponent, thesis_label, estimator, name, title):
    ns = rows("n_s.csv")
    lines = {(r["id"], r["estimator"]): r for r in rows("estimator_lines.csv")}
    if not any(r["id"] in ids for r in ns):
        print("%s: no n(s) in n_s.csv, skipped" % name, file=sys.stderr)
        return
    fig, ax = plt.subplots(figsize=(5.2, 4))
    for k, (ident, label) in enumerate(zip(ids, labels)):
        pts = [(float(r["s"]), float(r["n"])) for r in ns if r["id"] == ident and float(r["n"]) > 0]
        if not pts:
            continue
        color = "C%d" % k
        ax.loglog([s for s, _ in pts], [n for _, n in pts], "o", color=color, ms=4,
                  label="ours, %s" % label)
        ln = lines.get((ident, estimator))
        if ln:
            lnC, ex, sf = float(ln["lnC"]), float(ln["exponent"]), num(ln["s_f"])
            s = [float(ln["s_lo"]) * (float(ln["s_hi"]) / float(ln["s_lo"])) ** (i / 40)
                 for i in range(41)]
            n = [math.exp(lnC - ex * math.log(x) - (x / sf if sf else 0)) for x in s]
            ax.loglog(s, n, "-", color=color, lw=1.2,
                      label="%s: %s %.2f%s" % (label, "α" if estimator.startswith("fines") else "β",
                                               ex, ", s_f %.3g" % sf if sf else ""))
        if k == 0:
            n1 = pts[0][1]
            s = [1, 100]
            ax.loglog(s, [n1 * x ** -thesis_exponent for x in s], "k--", lw=1, label=thesis_label)
    ax.set_xlabel("fragment size s (particles)")
    ax.set_ylabel("n(s)")
    ax.set_title(title, fontsize=9)
    ax.legend(fontsize=7)
    save(fig, out, name)


def disk(out):
    data = rows("disk_vs_fem.csv")
    if not data:
        print("disk: disk_vs_fem.csv missing, skipped", file=sys.stderr)
        return
    fem = {35: (5, 12), 85: (15, 14), 166: (30, 36)}  # Paper I Tables 5 and 4 (models A, B, C)
    P = [float(r["P_peak_MPa"]) for r in data]
    fig, (a1, a2) = plt.subplots(1, 2, figsize=(9, 3.4))
    fp = sorted(fem)
    a1.plot(fp, [fem[p][0] for p in fp], "k^-", label="Paper I FEM: crack tips at the periphery")
    a1.plot(P, [num(r["radial_cracks_at_mantle"]) for r in data], "o--", color="C0",
            label="ours: radial cracks at the mantle")
    a1.set_xlabel("P_peak (MPa)")
    a1.set_ylabel("cracks")
    a1.legend(fontsize=7)
    a2.plot(fp, [fem[p][1] for p in fp], "k^-", label="Paper I FEM crushed zone")
    a2.plot(P, [num(r["compressive_crushed_zone_diameter_mm"]) for r in data], "o--", color="C3",
            label="ours, compressive (the FEM's definition, UCS)")
    a2.plot(P, [num(r["crushed_zone_diameter_mm"]) for r in data], "s--", color="C0",
            label="ours, tensile-failure zone")
    a2.set_xlabel("P_peak (MPa)")
    a2.set_ylabel("crushed zone Ø (mm)")
    a2.legend(fontsize=7)
    for a in (a1, a2):
        a.set_xticks(fp)
    fig.suptitle("Disk Ø140 mm, 1 mm particles, against Paper I's FEM (hole Ø10 mm vs 6 mm)",
                 fontsize=9)
    save(fig, out, "disk_vs_fem.svg")


def main():
    if len(sys.argv) > 2 or (len(sys.argv) == 2 and sys.argv[1] in ("-h", "--help")):
        sys.exit(__doc__)
    out = sys.argv[1] if len(sys.argv) == 2 else os.path.join(ROOT, "docs", "figures")
    os.makedirs(out, exist_ok=True)
    cylinder(out)
    crack_cube(out)
    ns_chart(out, ["inflation120", "inflation150"], ["120 µs", "150 µs"], 5 / 3,
             "Paper II: α = 5/3 (through our n(1))", "fines_regression", "inflation_ns.svg",
             "Inflation Ø100 mm, fines regression, Paper II Fig. 4(a)")
    ns_chart(out, ["grinding"], ["150 µs"], 2.9, "Paper II: β = 2.9 (through our n(1))",
             "crushing_slope", "grinding_ns.svg",
             "Grinding, crushing slope over 1 ≤ s ≤ 100 (Paper II Fig. 4c)")
    disk(out)


if __name__ == "__main__":
    main()
