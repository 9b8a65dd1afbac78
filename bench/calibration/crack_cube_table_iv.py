#!/usr/bin/python3
"""Paper IV Table IV from the crack-cube runs of crack_cube_runs.sh: for each confinement p0,
the fragments of its packings (RUNS_DIR/p0_<p0>_s<seed>/fragments.csv) are summed into one FSD
as the paper does ("their FSDs were added to each other") and fitted by `brisance fit --kind
fragments`, which gives the same estimators as a job with "replicas": 5.

usage: crack_cube_table_iv.py RUNS_DIR [CSV]     (CSV default: crack_cube_table_iv.csv here)

Each level's summed n(s) and its fines regression also go to n_s.csv / estimator_lines.csv
here (ids cube_p0_<p0>, see extract_ns.py) for the charts.

One row per level with every packing finished: estimators.fines_regression (unweighted as
Table IV prints it, and weighted 1/sqrt(ln s), Paper IV Sec. IV.B), the AICc-selected law's
alpha beside it, each packing's largest fragment over its own mass (whole cube: above 0.5),
Paper IV's alpha and s_f with their errors, the runs' wall time and load average.
BRISANCE names the executable (default build/engine/brisance).
"""
import csv
import glob
import json
import os
import re
import subprocess
import sys
import tempfile

from extract_ns import replace_rows

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
BRISANCE = os.environ.get("BRISANCE", os.path.join(ROOT, "build", "engine", "brisance"))

# Paper IV Table IV (the fines' regression; alpha printed negative there, the values after
# the sign are standard errors of the mean).
PAPER = {  # p0: (alpha, alpha_err, s_f, s_f_err)
    -0.2: (2.357, 0.082, 2.62e30, 0.0), -0.15: (2.328, 0.444, 14.87, 21.60),
    -0.1: (1.969, 0.227, 11.10, 4.83), -0.05: (1.657, 0.245, 4.84, 1.26),
    0.0: (1.694, 0.263, 5.07, 1.78), 0.05: (1.881, 0.250, 8.95, 3.46),
    0.07: (1.782, 0.220, 7.12, 2.44), 0.1: (1.702, 0.185, 4.80, 1.13),
    0.15: (1.524, 0.175, 4.24, 0.83),
}
SPLIT_IN_PAPER = {0.07, 0.1, 0.15}  # "the three highest external tensile stresses"
FIELDS = ["p0", "packings", "particles_per_cube", "fines_alpha", "fines_alpha_err", "fines_s_f",
          "fines_s_f_err", "fines_cutoff", "fines_s_range", "weighted_alpha", "weighted_alpha_err",
          "aicc_law", "aicc_alpha", "fragments", "n1", "n2", "n3", "largest_per_packing",
          "whole_packings", "paper_alpha", "paper_alpha_err", "paper_s_f", "paper_s_f_err",
          "paper_whole", "alpha_minus_paper", "within_1sigma", "wall_s_sum", "load_avg",
          "state_hashes"]


def r4(v):
    return round(v, 4) if isinstance(v, float) else v


def keep_ns(ident, a, hashes):
    """The summed n(s) and the fines regression's line, for figures.py."""
    ns = [{"id": ident, "s": "%.6g" % s, "n": "%.6g" % n, "state_hash": hashes}
          for s, n in a["fragments"]["n_s"]]
    lines = []
    for name, est in (("fines_regression", a["estimators"]["fines_regression"]),
                      ("fines_regression_weighted",
                       a["estimators"]["fines_regression"].get("weighted", {}))):
        if est.get("status") == "ok":
            lo, hi = est["s_range"]
            lines.append({"id": ident, "estimator": name, "lnC": "%.6g" % est["lnC1"],
                          "exponent": "%.6g" % est["alpha"],
                          "s_f": "%.6g" % est["s_f"] if est.get("cutoff") else "",
                          "s_lo": "%.6g" % lo, "s_hi": "%.6g" % hi, "state_hash": hashes})
    replace_rows(os.path.join(HERE, "n_s.csv"), ["id", "s", "n", "state_hash"], ident, ns)
    replace_rows(os.path.join(HERE, "estimator_lines.csv"),
                 ["id", "estimator", "lnC", "exponent", "s_f", "s_lo", "s_hi", "state_hash"],
                 ident, lines)


def level_row(p0, dirs, keep=True):
    """Table IV's row for the packings in dirs (None when one of them did not succeed); keep:
    also write the summed n(s) and the regression's line for the charts."""
    sizes_volumes, largest, wall, hashes, particles, loads = [], [], 0.0, [], None, []
    for d in dirs:
        res = json.load(open(os.path.join(d, "result.json")))
        if res.get("status") != "succeeded":
            return None
        density = res["job"]["material"]["density_kg_m3"]
        with open(os.path.join(d, "fragments.csv")) as f:
            rows = list(csv.DictReader(f))
        masses = [float(r["mass_kg"]) for r in rows]
        largest.append(max(masses) / sum(masses))
        sizes_volumes += [(int(r["size_particles"]), float(r["mass_kg"]) / density) for r in rows]
        wall += res["timing"]["wall_s"]
        hashes.append(res["state_hash"])
        particles = res["scene"]["particles"]
        load = d.rstrip("/") + ".load"  # `uptime` at the run's start (crack_cube_runs.sh)
        m = re.search(r"load average: ([0-9.]+)", open(load).read()) if os.path.exists(load) else None
        if m:
            loads.append(float(m.group(1)))
    with tempfile.NamedTemporaryFile("w", suffix=".csv", delete=False) as f:
        f.write("particles,volume_m3\n")
        for s, v in sizes_volumes:
            f.write("%d,%.17g\n" % (s, v))
        path = f.name
    try:
        a = json.loads(subprocess.check_output([BRISANCE, "fit", path, "--kind", "fragments",
                                                "--json"]))
    finally:
        os.unlink(path)
    fr = a["estimators"]["fines_regression"]
    w = fr.get("weighted", {})
    if keep:
        keep_ns("cube_p0_%g" % p0, a, " ".join(hashes))
    counts = {}
    for s, _ in sizes_volumes:
        counts[s] = counts.get(s, 0) + 1
    pa, pe, psf, psfe = PAPER.get(p0, ("", "", "", ""))
    alpha = fr.get("alpha")
    diff = alpha - pa if isinstance(alpha, float) and pa != "" else ""
    return {
        "p0": p0, "packings": len(dirs), "particles_per_cube": particles,
        "fines_status": fr.get("status"), "fines_reason": fr.get("reason", ""),
        "fines_alpha": r4(alpha), "fines_alpha_err": r4(fr.get("alpha_err")),
        "fines_s_f": r4(fr.get("s_f")), "fines_s_f_err": r4(fr.get("s_f_err")),
        "fines_cutoff": fr.get("cutoff"), "fines_s_range": "%g-%g" % tuple(fr.get("s_range", [0, 0])),
        "weighted_alpha": r4(w.get("alpha")), "weighted_alpha_err": r4(w.get("alpha_err")),
        "aicc_law": a["fit"].get("selected"), "aicc_alpha": r4(a["fit"].get("alpha")),
        "fragments": len(sizes_volumes), "n1": counts.get(1, 0), "n2": counts.get(2, 0),
        "n3": counts.get(3, 0), "largest_per_packing": " ".join("%.3f" % l for l in largest),
        "whole_packings": sum(l > 0.5 for l in largest),
        "paper_alpha": pa, "paper_alpha_err": pe, "paper_s_f": psf, "paper_s_f_err": psfe,
        "paper_whole": p0 not in SPLIT_IN_PAPER, "alpha_minus_paper": r4(diff),
        "within_1sigma": abs(diff) <= pe if diff != "" else "",
        "wall_s_sum": round(wall, 1),
        "load_avg": "%.1f-%.1f" % (min(loads), max(loads)) if loads else "",
        "state_hashes": " ".join(hashes),
    }


def main():
    if len(sys.argv) not in (2, 3) or sys.argv[1] in ("-h", "--help"):
        sys.exit(__doc__)
    runs = sys.argv[1]
    out = sys.argv[2] if len(sys.argv) == 3 else os.path.join(HERE, "crack_cube_table_iv.csv")
    levels = {}
    for d in glob.glob(os.path.join(runs, "p0_*_s*")):
        m = re.fullmatch(r"p0_(-?[0-9.]+)_s([0-9]+)", os.path.basename(d))
        if m and os.path.isdir(d) and os.path.exists(os.path.join(d, "result.json")):
            levels.setdefault(float(m.group(1)), []).append(d)
    rows = []
    for p0 in sorted(levels):
        dirs = sorted(levels[p0])
        if len(dirs) < 5:
            print("p0 = %g: %d of 5 packings finished, left out" % (p0, len(dirs)), file=sys.stderr)
            continue
        row = level_row(p0, dirs)
        if row:
            rows.append(row)
    with open(out, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=FIELDS, extrasaction="ignore")
        w.writeheader()
        w.writerows(rows)
    for r in rows:
        print("p0 %+.2f: alpha %s +- %s (weighted %s), s_f %s, paper %s +- %s, whole %d/5" %
              (r["p0"], r["fines_alpha"], r["fines_alpha_err"], r["weighted_alpha"],
               r["fines_s_f"], r["paper_alpha"], r["paper_alpha_err"], r["whole_packings"]))


if __name__ == "__main__":
    main()
