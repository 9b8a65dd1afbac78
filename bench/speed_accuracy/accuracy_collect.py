#!/usr/bin/python3
"""Speed against accuracy on the seed's own figures: the CSVs from accuracy_runs.sh's folders.

usage: accuracy_collect.py RUNS_DIR      (writes resolution_crack_cube.csv and
                                           resolution_cylinder.csv here, and prints their
                                           summary tables in Markdown, as docs/speed.md has them)

resolution_crack_cube.csv, one row per (particle diameter, dt_safety, packing): Paper IV Table IV
at p0 = 0 (alpha = 1.694 +- 0.263) with Table IV's own estimator, the fines regression on the
five packings' summed FSD (packing "all"; bench/calibration/crack_cube_table_iv.py's level_row,
the same code as the Table IV chart), and the same regression on each packing alone (packing
1..5) for the spread. cpu_s is the run's user + system time on its one thread (for "all" the sum
over the packings: the estimate needs all five), wall_s its wall time at the load average
beside it (nice 19 on a shared machine, hence the CPU time on the charts).

resolution_cylinder.csv, one row per (diameter, dt_safety, seed): Paper III Table 2 at 85 MPa
(crushing / branching-merging / boulders 26.5 / 19.6 / 53.9 %) with estimators.mpf_eq3, each
fraction's error in percentage points and whether it is inside the slow test's 12-point band;
rows with seed "mean" average the seeds' fractions.

status: ok, or the failure: diverged (the run failed; its error in `reason`), too_few_sizes
(the estimator had too few fragment sizes or screens), fit_not_converged (any other estimator
failure, or no error estimate), missing (no result). Runs still in progress (claimed, no
result yet) are left out and named on stderr. BRISANCE names the executable whose `brisance fit`
refits the fragments (default build/engine/brisance).
"""
import csv
import glob
import json
import os
import re
import statistics
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(os.path.dirname(HERE), "calibration"))
from crack_cube_table_iv import PAPER, level_row  # noqa: E402  (Table IV's estimator)

ALPHA, ALPHA_ERR = PAPER[0.0][0], PAPER[0.0][1]
TABLE2 = {"crushing": 26.5, "branching_merging": 19.6, "boulders": 53.9}  # 85 MPa, percent
BAND_PP = 12.0  # tests/api/test_thesis_targets_slow.cpp
DEFAULT_DT = 0.5  # both examples' run.dt_safety

CUBE_FIELDS = ["particle_diameter_mm", "dt_safety", "packing", "status", "reason", "particles",
               "steps", "dt_s", "cpu_s", "wall_s", "scene_build_s", "max_balance_error",
               "fragments", "largest_mass_fraction", "fines_alpha", "fines_alpha_err",
               "fines_n_points", "fines_s_range", "abs_error", "within_thesis", "load_start",
               "load_end", "state_hash", "run_warnings"]
CYL_FIELDS = ["particle_diameter_mm", "particle_diameter_2_mm", "dt_safety", "seed", "status",
              "reason", "particles", "steps", "dt_s", "cpu_s", "wall_s", "scene_build_s",
              "max_balance_error", "fragments", "largest_mass_fraction", "crushing",
              "branching_merging", "boulders", "crushing_error_pp", "branching_merging_error_pp",
              "boulders_error_pp", "max_abs_error_pp", "within_band", "r_max_mm", "n_screens",
              "identified", "mpf_warnings",
              "load_start", "load_end", "state_hash", "run_warnings"]


def loads(run):
    """Load averages (1 min) at the run's start and end from <run>.load."""
    path = run.rstrip("/") + ".load"
    vals = re.findall(r"load average: ([0-9.]+)", open(path).read()) if os.path.exists(path) else []
    return (vals[0] if vals else "", vals[-1] if len(vals) > 1 else "")


def pending(run):
    return "running" if os.path.isdir(run.rstrip("/") + ".claim") else "missing"


def cpu_s(run):
    path = run.rstrip("/") + ".cpu"
    try:
        user, system = open(path).read().split()[-2:]
        return round(float(user) + float(system), 3)
    except (OSError, ValueError):
        return ""


def estimator_status(est):
    if est.get("status") != "ok":
        reason = est.get("reason", "")
        few = reason.startswith("too few") or reason.startswith("fewer")
        return ("too_few_sizes" if few else "fit_not_converged"), reason
    return "ok", ""


def run_columns(run):
    """The columns every row shares, from the run's result.json (None: no result)."""
    path = os.path.join(run, "result.json")
    if not os.path.exists(path):
        return None
    res = json.load(open(path))
    t = res.get("timing") or {}
    lo, hi = loads(run)
    return res, {
        "particles": (res.get("scene") or {}).get("particles", ""), "steps": t.get("steps", ""),
        "dt_s": res.get("dt_s", ""), "cpu_s": cpu_s(run), "wall_s": round(t.get("wall_s", 0), 2),
        "scene_build_s": round(t.get("scene_build_s", 0), 2),
        "max_balance_error": (res.get("energy") or {}).get("max_balance_error", ""),
        "fragments": (res.get("fragments") or {}).get("count", ""),
        "largest_mass_fraction": (res.get("fragments") or {}).get("largest_mass_fraction", ""),
        "load_start": lo, "load_end": hi, "state_hash": res.get("state_hash", ""),
        # the run's warnings by their tag (e.g. "crushed zone": dt above that limit)
        "run_warnings": "; ".join(w.split(":")[0] for w in res.get("warnings") or []),
    }


def cube_fit_row(dirs):
    """Table IV's fines regression over the packings in dirs (level_row, no chart side effects)."""
    row = level_row(0.0, dirs, keep=False)
    alpha = row["fines_alpha"] if row else None
    if row is None:
        return {"status": "diverged", "reason": "a packing did not succeed"}
    if row["fines_status"] != "ok":
        st = "too_few_sizes" if row["fines_reason"].startswith(("too few", "fewer")) \
            else "fit_not_converged"
        return {"status": st, "reason": row["fines_reason"]}
    if alpha is None or row["fines_alpha_err"] is None:
        return {"status": "fit_not_converged", "reason": "no alpha or no error estimate",
                "fines_alpha": alpha}
    err = abs(alpha - ALPHA)
    return {"status": "ok", "reason": "", "fines_alpha": alpha,
            "fines_alpha_err": row["fines_alpha_err"], "fines_s_range": row["fines_s_range"],
            "abs_error": round(err, 4), "within_thesis": err <= ALPHA_ERR}


def cube_rows(runs):
    rows, levels = [], []
    for level in glob.glob(os.path.join(runs, "cube_d*")):
        m = re.fullmatch(r"cube_d([0-9.]+)(?:_dt([0-9.]+))?", os.path.basename(level))
        if m and os.path.isdir(level):
            levels.append((float(m.group(2) or DEFAULT_DT), -float(m.group(1)), level))
    for dt, minus_d, level in sorted(levels):  # by dt_safety, coarse to fine
        d = -minus_d
        packings = sorted(glob.glob(os.path.join(level, "p0_0_s*[0-9]")),
                          key=lambda p: int(p.rsplit("s", 1)[1]))
        done, per = [], []
        for run in packings:
            seed = int(run.rsplit("s", 1)[1])
            row = {"particle_diameter_mm": d, "dt_safety": dt, "packing": seed}
            got = run_columns(run)
            if got is None:
                row.update(status="missing", load_start=loads(run)[0])
                per.append(row)
                continue
            res, cols = got
            row.update(cols)
            if res.get("status") != "succeeded":
                row.update(status="diverged", reason=res.get("error", res.get("status")))
            else:
                done.append(run)
                row.update(cube_fit_row([run]))
                fr = res["estimators"]["fines_regression"]
                row["fines_n_points"] = fr.get("n_points", "")
            per.append(row)
        if len(packings) == 5 and all(r["status"] not in ("missing", "running") for r in per):
            all_row = {"particle_diameter_mm": d, "dt_safety": dt, "packing": "all",
                       "particles": per[0].get("particles", "")}
            all_row.update(cube_fit_row(packings) if len(done) == 5 else
                           {"status": "diverged", "reason": "%d of 5 packings ran" % len(done)})
            for key in ("cpu_s", "wall_s", "fragments"):
                vals = [r[key] for r in per if r.get(key) not in (None, "")]
                all_row[key] = round(sum(vals), 2) if len(vals) == 5 else ""
            for key in ("steps", "dt_s"):
                all_row[key] = per[0].get(key, "")
            all_row["max_balance_error"] = max(
                (r["max_balance_error"] for r in per if r.get("max_balance_error") != ""),
                default="")
            ls = [float(v) for r in per for v in (r.get("load_start"), r.get("load_end")) if v]
            all_row["load_start"], all_row["load_end"] = (min(ls), max(ls)) if ls else ("", "")
            all_row["state_hash"] = " ".join(r.get("state_hash", "") for r in per)
            rows.append(all_row)
        rows += per
    return rows


def cylinder_rows(runs):
    rows, groups, found = [], {}, []
    for run in glob.glob(os.path.join(runs, "cyl_d*_s*[0-9]")):
        m = re.fullmatch(r"cyl_d([0-9.]+)(?:_dt([0-9.]+))?_s([0-9]+)", os.path.basename(run))
        if m and os.path.isdir(run):
            found.append((float(m.group(2) or DEFAULT_DT), -float(m.group(1)), int(m.group(3)),
                          run))
    for dt, minus_d, seed, run in sorted(found):  # by dt_safety, coarse to fine, seed
        d = -minus_d
        row = {"particle_diameter_mm": d, "particle_diameter_2_mm": 1.5 * d, "dt_safety": dt,
               "seed": seed}
        got = run_columns(run)
        if got is None:
            row.update(status=pending(run), load_start=loads(run)[0])
            rows.append(row)
            continue
        res, cols = got
        row.update(cols)
        if res.get("status") != "succeeded":
            row.update(status="diverged", reason=res.get("error", res.get("status")))
        else:
            est = res["estimators"]["mpf_eq3"]
            st, reason = estimator_status(est)
            row.update(status=st, reason=reason)
            if st == "ok":
                errs = {}
                for k, target in TABLE2.items():
                    v = est.get(k)
                    if v is None:
                        row.update(status="fit_not_converged", reason="no " + k)
                        break
                    row[k] = round(100 * v, 2)
                    errs[k] = round(100 * v - target, 2)
                    row[k + "_error_pp"] = errs[k]
                if row["status"] == "ok":
                    row["max_abs_error_pp"] = max(abs(e) for e in errs.values())
                    row["within_band"] = row["max_abs_error_pp"] <= BAND_PP
                    row["r_max_mm"] = est.get("r_max_mm", "")
                    row["n_screens"] = est.get("n_screens", "")
                    warnings = est.get("warnings") or []
                    # Eq. 3 with f_bm at 0 and r_max at r_grain: the fractions stand, their
                    # errors do not (the fit reports "not all identified: no errors")
                    row["identified"] = not any("not all identified" in w for w in warnings)
                    row["mpf_warnings"] = "; ".join(warnings)
                    groups.setdefault((d, dt), []).append(row)
        rows.append(row)
    for (d, dt), ok in sorted(groups.items(), key=lambda kv: (kv[0][1], -kv[0][0])):
        mean = {"particle_diameter_mm": d, "particle_diameter_2_mm": 1.5 * d, "dt_safety": dt,
                "seed": "mean", "status": "ok", "reason": "%d seeds" % len(ok)}
        for key in ("particles", "steps", "cpu_s", "wall_s", "scene_build_s", "fragments",
                    "largest_mass_fraction", "r_max_mm") + tuple(TABLE2):
            vals = [r[key] for r in ok if r.get(key) not in (None, "")]
            mean[key] = round(statistics.fmean(vals), 4) if vals else ""
        errs = []
        for k, target in TABLE2.items():
            mean[k + "_error_pp"] = round(mean[k] - target, 2)
            errs.append(abs(mean[k] - target))
        mean["max_abs_error_pp"] = round(max(errs), 2)
        mean["identified"] = all(r["identified"] for r in ok)
        mean["within_band"] = max(errs) <= BAND_PP
        mean["max_balance_error"] = max(r["max_balance_error"] for r in ok)
        mean["dt_s"] = ok[0]["dt_s"]
        ls = [float(v) for r in ok for v in (r.get("load_start"), r.get("load_end")) if v]
        mean["load_start"], mean["load_end"] = (min(ls), max(ls)) if ls else ("", "")
        rows.append(mean)
    return rows


def fmt(v, spec="%.2f"):
    try:
        return spec % float(v)
    except (TypeError, ValueError):
        return str(v) if v not in (None, "") else "–"


def cube_markdown(rows):
    print("| d [mm] | dt_safety | particles | steps | CPU s (5 packings) | α, summed FSD ± 1σ | "
          "\\|α − 1.694\\| | single packings: α (min – max) | \\|α − 1.694\\| (min – max) | "
          "energy balance (max) | load |")
    print("|---|---|---|---|---|---|---|---|---|---|---|")
    for r in rows:
        if r["packing"] != "all":
            continue
        singles = [q for q in rows if q["packing"] != "all" and q["status"] == "ok" and
                   q["particle_diameter_mm"] == r["particle_diameter_mm"] and
                   q["dt_safety"] == r["dt_safety"]]
        alphas = [q["fines_alpha"] for q in singles]
        errs = [q["abs_error"] for q in singles]
        est = ("%s ± %s" % (fmt(r.get("fines_alpha")), fmt(r.get("fines_alpha_err")))
               if r["status"] == "ok" else r["status"])
        err = fmt(r.get("abs_error")) + (" ✓" if r.get("within_thesis") else "")
        print("| %g | %.1f | %s | %s | %s | %s | %s | %s – %s (%d/5 fitted) | %s – %s | %s %% | "
              "%s–%s |" % (
                  r["particle_diameter_mm"], r["dt_safety"], r["particles"], r["steps"],
                  fmt(r["cpu_s"], "%.0f"), est, err, fmt(min(alphas, default="")),
                  fmt(max(alphas, default="")), len(singles), fmt(min(errs, default="")),
                  fmt(max(errs, default="")), fmt(100 * r["max_balance_error"], "%.3f")
                  if r.get("max_balance_error") != "" else "–",
                  fmt(r["load_start"], "%.1f"), fmt(r["load_end"], "%.1f")))


def cylinder_markdown(rows):
    print("| d / d₂ [mm] | dt_safety | particles | steps | CPU s a run | seeds | crushing % | "
          "branching–merging % | boulders % | error [points] cr / bm / bo | energy balance (max) "
          "| load |")
    print("|---|---|---|---|---|---|---|---|---|---|---|---|")
    for r in rows:
        if r["seed"] != "mean":
            continue
        seeds = [q for q in rows if q["seed"] != "mean" and q["status"] == "ok" and
                 q["particle_diameter_mm"] == r["particle_diameter_mm"] and
                 q["dt_safety"] == r["dt_safety"]]
        cols = []
        for k in TABLE2:
            vals = [q[k] for q in seeds]
            cols.append("%s (%s – %s)" % (fmt(r[k], "%.1f"), fmt(min(vals), "%.1f"),
                                          fmt(max(vals), "%.1f")))
        errs = " / ".join(fmt(r[k + "_error_pp"], "%+.1f") for k in TABLE2)
        print("| %g / %g | %.1f | %s | %s | %s | %d | %s | %s | %s | %s | %s %% | %s–%s |" % (
            r["particle_diameter_mm"], r["particle_diameter_2_mm"], r["dt_safety"],
            fmt(r["particles"], "%.0f"), fmt(r["steps"], "%.0f"), fmt(r["cpu_s"], "%.0f"),
            len(seeds), *cols, errs, fmt(100 * r["max_balance_error"], "%.2f"),
            fmt(r["load_start"], "%.1f"), fmt(r["load_end"], "%.1f")))


def write(name, fields, rows):
    running = [r for r in rows if r.get("status") == "running"]
    for r in running:
        print("still running, left out: %s" % {k: v for k, v in r.items() if k in (
            "particle_diameter_mm", "dt_safety", "packing", "seed")}, file=sys.stderr)
    rows = [r for r in rows if r.get("status") != "running"]
    with open(os.path.join(HERE, name), "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=fields, extrasaction="ignore")
        w.writeheader()
        w.writerows(rows)
    print("%s: %d rows" % (name, len(rows)))


def main():
    if len(sys.argv) != 2 or sys.argv[1] in ("-h", "--help"):
        sys.exit(__doc__)
    cube, cylinder = cube_rows(sys.argv[1]), cylinder_rows(sys.argv[1])
    write("resolution_crack_cube.csv", CUBE_FIELDS, cube)
    write("resolution_cylinder.csv", CYL_FIELDS, cylinder)
    for r in cube + cylinder:
        if r["status"] not in ("ok",):
            print("not ok: %s" % {k: v for k, v in r.items() if k in (
                "particle_diameter_mm", "dt_safety", "packing", "seed", "status", "reason")})
    print()
    cube_markdown(cube)
    print()
    cylinder_markdown(cylinder)


if __name__ == "__main__":
    main()
