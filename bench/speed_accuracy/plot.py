#!/usr/bin/python3
"""Draws every speed-vs-accuracy CSV present in this folder (or the folder given) as SVG + PNG.

  dt_sweep.csv         -> dt_sweep.svg          (b) time-step sweep on the elastic wave bar
  threads.csv          -> threads.svg           (c) thread scaling of a full step
(The resolution sweeps of the seed's figures are accuracy_plot.py's.) A CSV that is absent is
skipped with a message. Needs Debian's python3-matplotlib (run with
/usr/bin/python3; the pyenv python cannot see Debian packages).
"""
import csv
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

plt.rcParams.update({"svg.hashsalt": "brisance", "font.size": 9})


def read(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def num(row, key):
    v = row.get(key, "")
    try:
        return float(v)
    except (TypeError, ValueError):
        return math.nan


def save(fig, folder, stem):
    for ext in ("svg", "png"):
        fig.savefig(os.path.join(folder, f"{stem}.{ext}"), dpi=130, bbox_inches="tight",
                    metadata={"Date": None} if ext == "svg" else None)
    plt.close(fig)
    print(f"wrote {stem}.svg, {stem}.png")


def plot_dt(rows, folder):
    ok = [r for r in rows if r["status"] == "completed"]
    bad = [r for r in rows if r["status"] != "completed"]
    # A failed run stops early; it is drawn at the wall time the whole run would have taken
    # (simulated time of the completed runs / its dt × its measured time per step).
    t_sim = num(ok[0], "steps") * num(ok[0], "dt_s") if ok else math.nan
    for r in bad:
        per_step = num(r, "wall_s") / max(num(r, "steps"), 1)
        r["wall_full_s"] = t_sim / num(r, "dt_s") * per_step
    fail_label = "failed (" + ", ".join(f"{r['dt_safety']}: {r['status']}" for r in bad) + ")"
    fig, ax = plt.subplots(1, 3, figsize=(13, 3.8))
    panels = [("max_balance_error_after_pulse", "energy-balance error (after the pulse)"),
              ("wave_speed_error", "|c / c_ref − 1| (P-wave speed)")]
    for a, (key, label), where in zip(ax[:2], panels, ("lower left", "center right")):
        x = [num(r, "wall_s") for r in ok]
        y = [max(num(r, key), 1e-12) for r in ok]
        a.plot(x, y, "o-", label="completed (label: dt_safety)")
        for r, xi, yi in zip(ok, x, y):
            a.annotate(r["dt_safety"], (xi, yi), textcoords="offset points", xytext=(3, 3),
                       fontsize=7)
        if bad:
            top = max(y) * 2 if y else 1
            a.plot([r["wall_full_s"] for r in bad], [top] * len(bad), "rx", ms=8, label=fail_label)
        a.set(xscale="log", yscale="log", xlabel="wall time of the run [s]", ylabel=label)
        a.grid(True, which="both", alpha=0.3)
        a.legend(fontsize=7, loc=where)
    ax[0].set_title("(b) time-step sweep: energy balance vs cost")
    ax[1].set_title("(b) time-step sweep: wave speed vs cost")
    s = [num(r, "dt_safety") for r in ok]
    ax[2].plot(s, [max(num(r, panels[0][0]), 1e-12) for r in ok], "o-", label="energy-balance error")
    ax[2].plot(s, [max(num(r, panels[1][0]), 1e-12) for r in ok], "s-", label="wave-speed error")
    ax[2].axvspan(1.0, max(num(r, "dt_safety") for r in rows) + 0.05, color="r", alpha=0.1)
    ax[2].axvline(1.0, color="r", ls="--", lw=1)
    ax[2].text(1.01, 0.5, "dt > dt_crit:\nneeds \"unsafe\";\ndiverges", color="r", fontsize=7,
               transform=ax[2].get_xaxis_transform())
    ax[2].set(yscale="log", xlabel="dt_safety = dt / dt_crit", ylabel="error",
              title="(b) errors vs dt_safety")
    ax[2].grid(True, which="both", alpha=0.3)
    ax[2].legend(fontsize=7, loc="upper left")
    save(fig, folder, "dt_sweep")


def plot_threads(rows, folder):
    fig, ax = plt.subplots(1, 2, figsize=(9, 3.6))
    groups = {}
    for r in rows:
        groups.setdefault((r["case"], int(num(r, "particles"))), []).append(r)
    for (case, n), g in sorted(groups.items()):
        t = [num(r, "threads") for r in g]
        label = f"{case}, {n:.1e} particles"
        ax[0].plot(t, [num(r, "particle_steps_per_s") for r in g], "o-", label=label)
        ax[1].plot(t, [num(r, "speedup") for r in g], "o-", label=label)
    tmax = max(num(r, "threads") for r in rows)
    ax[1].plot([1, tmax], [1, tmax], "k:", lw=1, label="ideal")
    ax[0].set(xlabel="threads", ylabel="particle-steps/s", title="(c) full step throughput")
    ax[1].set(xlabel="threads", ylabel="speed-up over 1 thread", title="(c) thread scaling")
    loads = sorted({num(r, "load1") for r in rows})
    fig.suptitle(f"load average during the runs: {loads[0]} … {loads[-1]}", fontsize=8)
    for a in ax:
        a.set_xticks(range(1, int(tmax) + 1))
        a.grid(True, alpha=0.3)
        a.legend(fontsize=7)
    save(fig, folder, "threads")


def main():
    folder = sys.argv[1] if len(sys.argv) > 1 else os.path.dirname(os.path.abspath(__file__))
    for stem, fn in (("dt_sweep", plot_dt), ("threads", plot_threads)):
        path = os.path.join(folder, stem + ".csv")
        if not os.path.exists(path):
            print(f"skip {stem}: no {path}")
            continue
        rows = read(path)
        if not rows:
            print(f"skip {stem}: {path} has no rows")
            continue
        fn(rows, folder)


if __name__ == "__main__":
    main()
