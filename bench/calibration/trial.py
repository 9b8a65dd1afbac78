#!/usr/bin/python3
"""Runs one calibration trial and appends its row to a trials CSV.

usage: trial.py CSV TRIAL_ID "what is tried" JOB.json [--set path=value ...]

The trial is `brisance run JOB --set ...` (niced, THREADS threads, default 2); the row holds the settings that
the calibration varies, the Paper III Table 2 estimator (estimators.mpf_eq3), the largest
fragment, the run's size and wall time, the load average at the start, and the exact command.
A failed run is recorded too (status column), with what its partial result holds.
"""
import sys

from run_common import append_row, command, get, run, t_reached_us

FIELDS = ["trial", "what", "status", "P_peak_MPa", "d_mm", "d2_mm", "length_mm", "t_end_us",
          "post_fraction", "post_scope", "post_duration_us", "bond_damping_per_us",
          "damping_per_us", "beam_width_factor", "bending_factor", "friction",
          "crushing", "branching_merging", "boulders", "bm_lt10", "r_max_mm",
          "boulder_fragments", "largest_mass_fraction", "fragments", "particles",
          "wall_s", "load_avg", "state_hash", "t_reached_us", "command"]


def main():
    if len(sys.argv) < 5:
        sys.exit(__doc__)
    csv_path, trial, what, job = sys.argv[1:5]
    sets = sys.argv[5:]
    r, out, wall, load = run(job, sets, "trial_")
    j = r.get("job", {})
    m = get(r, "estimators/mpf_eq3", {})
    row = {
        "trial": trial, "what": what, "status": r.get("status", ""),
        "P_peak_MPa": get(j, "load/P_peak_MPa"), "d_mm": get(j, "scene/particle_diameter_mm"),
        "d2_mm": get(j, "scene/particle_diameter_2_mm"), "length_mm": get(j, "scene/length_mm"),
        "t_end_us": get(j, "run/t_end_us"), "post_fraction": get(j, "load/post_fraction"),
        "post_scope": get(j, "load/post_scope"), "post_duration_us": get(j, "load/post_duration_us"),
        "bond_damping_per_us": get(j, "material/bond_damping_per_us"),
        "damping_per_us": get(j, "material/damping_per_us"),
        "beam_width_factor": get(j, "scene/beam_width_factor"),
        "bending_factor": get(j, "material/bending_factor"), "friction": get(j, "material/friction"),
        "crushing": m.get("crushing", ""), "branching_merging": m.get("branching_merging", ""),
        "boulders": m.get("boulders", ""), "bm_lt10": m.get("branching_merging_lt10", ""),
        "r_max_mm": m.get("r_max_mm", ""), "boulder_fragments": m.get("boulder_fragments", ""),
        "largest_mass_fraction": get(r, "fragments/largest_mass_fraction"),
        "fragments": get(r, "fragments/count"), "particles": get(r, "scene/particles"),
        "wall_s": round(wall, 1), "load_avg": round(load, 1), "state_hash": r.get("state_hash", ""),
        "t_reached_us": t_reached_us(r), "command": command(job, sets),
    }
    for k in ("crushing", "branching_merging", "boulders", "bm_lt10", "largest_mass_fraction"):
        if isinstance(row[k], float):
            row[k] = round(row[k], 4)
    if isinstance(row["r_max_mm"], float):
        row["r_max_mm"] = round(row["r_max_mm"], 1)
    append_row(csv_path, FIELDS, row, out, trial)
    print(trial, row["status"], row["crushing"], row["branching_merging"], row["boulders"],
          row["largest_mass_fraction"], "%.0f s" % wall, flush=True)


if __name__ == "__main__":
    main()
