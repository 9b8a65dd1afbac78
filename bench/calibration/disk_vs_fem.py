#!/usr/bin/python3
"""The disk against Paper I's FEM end faces: one row per run folder (`brisance run
examples/disk.json --set load.P_peak_MPa=P --out DIR`), written to CSV.

usage: disk_vs_fem.py CSV DIR...     (e.g. disk_vs_fem.csv here, runs at 35 / 85 / 166 MPa)

Columns: P_peak_MPa, radial_cracks_at_mantle and fem_crack_tips (Paper I Table 5, crack tips
reaching the outer periphery: 5 / 15 / 30 for models A / B / C), crushed_zone_diameter_mm (our
tensile-failure zone), compressive_crushed_zone_diameter_mm (radial bonds past -UCS/E, the
FEM's kind of zone) and fem_crushed_zone_mm (Table 4: 12 / 14 / 36), cracked_sectors,
saturated, particles, broken_beams, wall_s, load_avg (from DIR.load, `uptime` at the start,
when present), state_hash.
"""
import csv
import json
import os
import re
import sys

FEM = {35.0: (5, 12), 85.0: (15, 14), 166.0: (30, 36)}  # Paper I Tables 5 and 4
FIELDS = ["P_peak_MPa", "radial_cracks_at_mantle", "fem_crack_tips", "crushed_zone_diameter_mm",
          "compressive_crushed_zone_diameter_mm", "fem_crushed_zone_mm", "cracked_sectors",
          "saturated", "particles", "broken_beams", "t_end_us", "wall_s", "load_avg",
          "state_hash"]


def main():
    if len(sys.argv) < 3 or sys.argv[1] in ("-h", "--help"):
        sys.exit(__doc__)
    out = []
    for d in sys.argv[2:]:
        r = json.load(open(os.path.join(d, "result.json")))
        disk = r["disk"]
        P = float(r["job"]["load"]["P_peak_MPa"])
        load = ""
        if os.path.exists(d.rstrip("/") + ".load"):
            m = re.search(r"load average: ([0-9.]+)", open(d.rstrip("/") + ".load").read())
            load = m.group(1) if m else ""
        cz = disk.get("compressive_crushed_zone_diameter_mm")
        out.append({
            "P_peak_MPa": P, "radial_cracks_at_mantle": disk["radial_cracks_at_mantle"],
            "fem_crack_tips": FEM.get(P, ("", ""))[0],
            "crushed_zone_diameter_mm": round(disk["crushed_zone_diameter_mm"], 1),
            "compressive_crushed_zone_diameter_mm": round(cz, 1) if isinstance(cz, float) else cz,
            "fem_crushed_zone_mm": FEM.get(P, ("", ""))[1],
            "cracked_sectors": disk["cracked_sectors"], "saturated": disk["saturated"],
            "particles": r["scene"]["particles"], "broken_beams": r["broken_beams"],
            "t_end_us": r["job"]["run"]["t_end_us"], "wall_s": round(r["timing"]["wall_s"], 1),
            "load_avg": load, "state_hash": r["state_hash"],
        })
    out.sort(key=lambda row: row["P_peak_MPa"])
    with open(sys.argv[1], "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=FIELDS)
        w.writeheader()
        w.writerows(out)


if __name__ == "__main__":
    main()
