#!/usr/bin/python3
"""One CSV row from a brisance result.json, for the crack-cube sweeps.

usage: crack_result_row.py RESULT.json COLUMN [COLUMN ...]
Known columns are looked up in the result (DESIGN §7 names); unknown ones must be given as
NAME=VALUE (e.g. p0=-0.1). Missing or null values print as empty fields.
"""
import json
import sys


def get(doc, path):
    for key in path:
        if not isinstance(doc, dict) or doc.get(key) is None:
            return None
        doc = doc[key]
    return doc


def main():
    result = json.load(open(sys.argv[1]))
    reps = result.get("replicas") or [{}]
    steps = get(result, ["timing", "steps"])
    wall = get(result, ["timing", "wall_s"])
    particles = reps[0].get("particles")
    alpha = get(result, ["fit", "alpha"])
    known = {
        "replicas": len(reps),
        "particles": particles,
        "steps": steps,
        "wall_s": wall,
        "particle_steps_per_s": get(result, ["timing", "particle_steps_per_s"]),
        "alpha": alpha,
        "alpha_err": get(result, ["fit", "alpha_err"]),
        "alpha_error_vs_5_3": None if alpha is None else alpha - 5.0 / 3.0,
        "s_f": get(result, ["fit", "s_f"]),
        "s_f_err": get(result, ["fit", "s_f_err"]),
        "fine_slope": get(result, ["regions", "fine", "slope"]),
        "fine_slope_err": get(result, ["regions", "fine", "slope_err"]),
        "largest_mass_fraction": get(result, ["fragments", "largest_mass_fraction"]),
        "broken_beams": result.get("broken_beams"),
        "selected": get(result, ["fit", "selected"]),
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
