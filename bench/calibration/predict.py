#!/usr/bin/python3
"""Runs one prediction (a shipped example with the calibrated material, no further tuning) and
appends the thesis's estimators of its result to a CSV.

usage: predict.py CSV ID "what" JOB.json [--set path=value ...]

The run is `brisance run JOB --set ...` (niced, THREADS threads, default 2). The row holds every estimator the
targets use: estimators.mpf_eq3 (Paper III Table 2), estimators.fines_regression (Paper IV
Table IV, unweighted and 1/sqrt(ln s)), estimators.crushing_slope (Paper II Fig. 4c), the
grinding spin ratio, the largest fragment, the run's size and wall time, the load average at the
start and the command. BRISANCE names the executable (default build/engine/brisance);
KEEP_RESULTS a directory to keep result.json in (as ID.json).
"""
import sys

from run_common import append_row, command, get, run, t_reached_us

FIELDS = ["id", "what", "status", "job", "replicas", "t_end_us", "P_peak_MPa", "p0",
          "crushing", "branching_merging", "boulders", "r_max_mm",
          "fines_alpha", "fines_alpha_err", "fines_s_f", "fines_weighted_alpha",
          "crushing_slope_beta", "crushing_slope_beta_err", "spin_ratio",
          "largest_mass_fraction", "fragments", "particles", "wall_s", "load_avg", "state_hash",
          "t_reached_us", "command"]



def rounded(v, digits=4):
    return round(v, digits) if isinstance(v, float) else v


def main():
    if len(sys.argv) < 5:
        sys.exit(__doc__)
    csv_path, ident, what, job = sys.argv[1:5]
    sets = sys.argv[5:]
    r, out, wall, load = run(job, sets, "predict_")
    j = r.get("job", {})
    e = r.get("estimators", {})
    row = {
        "id": ident, "what": what, "status": r.get("status", ""),
        "job": os.path.basename(job), "replicas": j.get("replicas", ""),
        "t_end_us": get(j, "run/t_end_us"), "P_peak_MPa": get(j, "load/P_peak_MPa"),
        "p0": get(j, "load/p0"),
        "crushing": rounded(get(e, "mpf_eq3/crushing")),
        "branching_merging": rounded(get(e, "mpf_eq3/branching_merging")),
        "boulders": rounded(get(e, "mpf_eq3/boulders")),
        "r_max_mm": rounded(get(e, "mpf_eq3/r_max_mm"), 1),
        "fines_alpha": rounded(get(e, "fines_regression/alpha")),
        "fines_alpha_err": rounded(get(e, "fines_regression/alpha_err")),
        "fines_s_f": rounded(get(e, "fines_regression/s_f"), 3),
        "fines_weighted_alpha": rounded(get(e, "fines_regression/weighted/alpha")),
        "crushing_slope_beta": rounded(get(e, "crushing_slope/beta")),
        "crushing_slope_beta_err": rounded(get(e, "crushing_slope/beta_err")),
        "spin_ratio": rounded(get(r, "grinding/spin_ratio")),
        "largest_mass_fraction": rounded(get(r, "fragments/largest_mass_fraction")),
        "fragments": get(r, "fragments/count"), "particles": get(r, "scene/particles"),
        "wall_s": round(wall, 1), "load_avg": round(load, 1), "state_hash": r.get("state_hash", ""),
        "t_reached_us": t_reached_us(r), "command": command(job, sets),
    }
    append_row(csv_path, FIELDS, row, out, ident)
    print(ident, row["status"], row["fines_alpha"], row["crushing_slope_beta"], row["crushing"],
          row["branching_merging"], row["boulders"], "%.0f s" % wall, flush=True)


if __name__ == "__main__":
    main()
