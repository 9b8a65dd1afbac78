"""What trial.py and predict.py share: one niced `brisance run`, its result, and one CSV row."""
import csv
import json
import os
import shlex
import subprocess
import tempfile
import time

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
BRISANCE = os.environ.get("BRISANCE", os.path.join(ROOT, "build", "engine", "brisance"))


def get(d, path, default=""):
    """d["a"]["b"] for path "a/b", or default."""
    for k in path.split("/"):
        if not isinstance(d, dict) or k not in d:
            return default
        d = d[k]
    return d


def run(job, sets, prefix):
    """Runs `brisance run JOB --set ...` niced on THREADS threads (environment, default 2);
    returns (result, out_dir, wall_s, load average at the start). A run without a result gives
    {"status": "no result (exit N)"}; an interrupted one (SIGINT/SIGTERM) its partial result."""
    out = tempfile.mkdtemp(prefix=prefix)
    cmd = ["nice", "-n", "10", BRISANCE, "run", job, "--out", out, "--threads",
           os.environ.get("THREADS", "2"), "--no-snapshots", "--quiet"]
    cmd += sets
    load = os.getloadavg()[0]
    t0 = time.time()
    env = dict(os.environ, OMP_WAIT_POLICY="passive")
    rc = subprocess.call(cmd, env=env, stdout=subprocess.DEVNULL)
    wall = time.time() - t0
    try:
        r = json.load(open(os.path.join(out, "result.json")))
    except (OSError, ValueError):
        r = {"status": "no result (exit %d)" % rc}
    return r, out, wall, load


def t_reached_us(r):
    """Simulated time the run reached (an interrupted run stops early), µs."""
    dt, steps = r.get("dt_s"), get(r, "timing/steps")
    return round(dt * steps * 1e6, 1) if isinstance(dt, float) and isinstance(steps, int) else ""


def command(job, sets):
    return " ".join(["brisance", "run", os.path.relpath(os.path.abspath(job), ROOT)] +
                    [shlex.quote(c) for c in sets])


def append_row(csv_path, fields, row, out, ident):
    """Appends row to csv_path (header first when new); with KEEP_RESULTS set, keeps the run's
    result.json there as IDENT.json."""
    new = not os.path.exists(csv_path)
    with open(csv_path, "a", newline="") as f:
        w = csv.DictWriter(f, fieldnames=fields)
        if new:
            w.writeheader()
        w.writerow(row)
    keep = os.environ.get("KEEP_RESULTS")
    if keep and os.path.exists(os.path.join(out, "result.json")):
        os.makedirs(keep, exist_ok=True)
        os.replace(os.path.join(out, "result.json"), os.path.join(keep, ident + ".json"))
