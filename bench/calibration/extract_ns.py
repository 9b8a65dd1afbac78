#!/usr/bin/python3
"""Keeps what the charts need from a run's result.json: its n(s) and the thesis's estimators'
lines, one CSV each (rows replaced by ID, so re-running a scene updates it).

usage: extract_ns.py ID RESULT.json [NS_CSV [LINES_CSV]]
       (defaults: n_s.csv and estimator_lines.csv next to this script)

n_s.csv: id, s (fragment size in particles; above 10 the bin centre), n (fragments per unit
size, the result's n_s), state_hash. estimator_lines.csv: id, estimator (fines_regression,
fines_regression_weighted, crushing_slope), lnC, exponent (alpha or beta), s_f (empty: no
cut-off), s_lo, s_hi (the fitted range), state_hash.
"""
import csv
import json
import os
import sys

HERE = os.path.dirname(os.path.abspath(__file__))


def replace_rows(path, fields, ident, rows):
    old = []
    if os.path.exists(path):
        with open(path) as f:
            old = [r for r in csv.DictReader(f) if r["id"] != ident]
    with open(path, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=fields)
        w.writeheader()
        w.writerows(old + rows)


def main():
    if len(sys.argv) not in (3, 4, 5) or sys.argv[1] in ("-h", "--help"):
        sys.exit(__doc__)
    ident, result = sys.argv[1], sys.argv[2]
    ns_csv = sys.argv[3] if len(sys.argv) > 3 else os.path.join(HERE, "n_s.csv")
    lines_csv = sys.argv[4] if len(sys.argv) > 4 else os.path.join(HERE, "estimator_lines.csv")
    r = json.load(open(result))
    h = r.get("state_hash", "")
    ns = [{"id": ident, "s": "%.6g" % s, "n": "%.6g" % n, "state_hash": h} for s, n in r["n_s"]]
    e = r.get("estimators", {})
    lines = []
    for name, est, key in (("fines_regression", e.get("fines_regression", {}), "lnC1"),
                           ("fines_regression_weighted",
                            e.get("fines_regression", {}).get("weighted", {}), "lnC1"),
                           ("crushing_slope", e.get("crushing_slope", {}), "lnC")):
        if est.get("status") != "ok":
            continue
        exponent = est.get("alpha", est.get("beta"))
        sf = est.get("s_f") if est.get("cutoff") else None
        lo, hi = est.get("s_range", [1, 100])
        lines.append({"id": ident, "estimator": name, "lnC": "%.6g" % est[key],
                      "exponent": "%.6g" % exponent, "s_f": "" if sf is None else "%.6g" % sf,
                      "s_lo": "%.6g" % lo, "s_hi": "%.6g" % hi, "state_hash": h})
    replace_rows(ns_csv, ["id", "s", "n", "state_hash"], ident, ns)
    replace_rows(lines_csv, ["id", "estimator", "lnC", "exponent", "s_f", "s_lo", "s_hi",
                             "state_hash"], ident, lines)


if __name__ == "__main__":
    main()
