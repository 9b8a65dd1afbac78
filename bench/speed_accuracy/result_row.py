#!/usr/bin/python3
"""One CSV row from a brisance result.json, for the sweeps in this folder.

usage: result_row.py RESULT.json COLUMN [COLUMN ...]
Known columns are looked up in the result (DESIGN §7 names); unknown ones must be given as
NAME=VALUE (e.g. p0=-0.1). Missing or null values print as empty fields. `status` is the run's
("succeeded", "failed") and, for a run that succeeded, the fit's failure when it has one
("fit_not_converged", "too_few_sizes").
"""
import json
import sys


def get(doc, path):
    for key in path:
        if not isinstance(doc, dict) or doc.get(key) is None:
            return None
        doc = doc[key]
    return doc


def mass_fraction_up_to(result, s_max):
    """Share of the particles in fragments of at most s_max particles (exact n(s) part)."""
    n_s = get(result, ["fragments", "n_s"]) or []
    particles = get(result, ["fragments", "particles"])
    if not particles:
        return None
    m = 0.0
    for s, n in n_s:
        if s > s_max:
            break
        m += s * n
    return m / particles


def simulated_us_per_s(result):
    """timing.simulated_us_per_s, or steps × dt / wall_s from a result that lacks it."""
    v = get(result, ["timing", "simulated_us_per_s"])
    if v is not None:
        return v
    steps, dt, wall = get(result, ["timing", "steps"]), result.get("dt_s"), get(result, ["timing", "wall_s"])
    return steps * dt * 1e6 / wall if steps is not None and dt and wall else None


def status(result):
    if result.get("status") != "succeeded":
        return result.get("status") or "failed"
    fit = result.get("fit") or {}
    if fit.get("alpha") is None and fit.get("beta") is None:
        return "too_few_sizes"
    if fit.get("converged") is False:
        return "fit_not_converged"
    return "succeeded"


def main():
    result = json.load(open(sys.argv[1]))
    reps = result.get("replicas") or [{}]
    alpha = get(result, ["fit", "alpha"])
    dt, dt_crit = result.get("dt_s"), result.get("dt_crit_s")
    wall, build = get(result, ["timing", "wall_s"]), get(result, ["timing", "scene_build_s"])
    known = {
        "replicas": len(reps),
        "particles": reps[0].get("particles"),
        "steps": get(result, ["timing", "steps"]),
        "wall_s": get(result, ["timing", "wall_s"]),
        "scene_build_s": get(result, ["timing", "scene_build_s"]),
        "run_s": get(result, ["timing", "run_s"]),
        "scene_share": build / wall if wall and build is not None else None,
        "run_particle_steps_per_s": get(result, ["timing", "run_particle_steps_per_s"]),
        "simulated_us_per_s": simulated_us_per_s(result),
        "particle_steps_per_s": get(result, ["timing", "particle_steps_per_s"]),
        "dt_s": dt,
        "dt_crit_s": dt_crit,
        "dt_ratio": dt / dt_crit if dt and dt_crit else None,
        "balance_error": get(result, ["energy", "balance_error"]),
        "max_balance_error": get(result, ["energy", "max_balance_error"]),
        "alpha": alpha,
        "alpha_err": get(result, ["fit", "alpha_err"]),
        "alpha_error_vs_5_3": None if alpha is None else alpha - 5.0 / 3.0,
        "s_f": get(result, ["fit", "s_f"]),
        "s_f_err": get(result, ["fit", "s_f_err"]),
        "fine_slope": get(result, ["regions", "fine", "slope"]),
        "fine_slope_err": get(result, ["regions", "fine", "slope_err"]),
        "fragments": get(result, ["fragments", "count"]),
        "largest_mass_fraction": get(result, ["fragments", "largest_mass_fraction"]),
        "single_mass_fraction": mass_fraction_up_to(result, 1),
        "s10_mass_fraction": mass_fraction_up_to(result, 10),
        "boulders": get(result, ["fit", "mass_fractions", "boulders"]),
        "crushing": get(result, ["fit", "mass_fractions", "crushing"]),
        "broken_beams": result.get("broken_beams"),
        "selected": get(result, ["fit", "selected"]),
        "fines_alpha": get(result, ["estimators", "fines_regression", "alpha"]),
        "fines_alpha_err": get(result, ["estimators", "fines_regression", "alpha_err"]),
        "fines_alpha_weighted": get(result, ["estimators", "fines_regression", "weighted", "alpha"]),
        "mpf_crushing": get(result, ["estimators", "mpf_eq3", "crushing"]),
        "mpf_branching_merging": get(result, ["estimators", "mpf_eq3", "branching_merging"]),
        "mpf_boulders": get(result, ["estimators", "mpf_eq3", "boulders"]),
        "crushing_slope_beta": get(result, ["estimators", "crushing_slope", "beta"]),
        "status": status(result),
    }
    out = []
    for col in sys.argv[2:]:
        if "=" in col:
            out.append(col.split("=", 1)[1])
            continue
        v = known[col]
        out.append("" if v is None else (f"{v:.6g}" if isinstance(v, float) else str(v)))
    print(",".join(out))


if __name__ == "__main__":
    main()
