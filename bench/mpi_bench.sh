#!/usr/bin/env bash
# Runs split over MPI ranks on this machine, paired against one process with the same cores:
#   - intact 10^6 FCC lattice (d = 0.1 mm, 8.9 mm cube, a slow expansion of 100/s that stays far
#     below the fracture strain; with no motion at all the energy yardstick is round-off and the
#     balance check trips): 2 ranks x 1 thread against
#     1 rank x 2 threads, alternating, REPEATS pairs; the stepping rate (scene build excluded);
#   - the quickstart (fracturing) on 1 x 2, 2 x 1 and 3 x 1;
# every result.json kept (timing, decomposition: ghosts, halo bytes and messages per step, time
# in communication), then a summary table and the scaling model's check against them
# (bench/mpi_scaling_model.py --check DIR).
#
# Usage: bench/mpi_bench.sh [BUILD_DIR] [OUT_DIR] [REPEATS]
# Timings on a shared machine are noisy: the load average is recorded with every run; compare
# the pairs' ratios, not absolute rates.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
build="${1:-$root/build}"
out="${2:-$root/bench/results/mpi-$(date -u +%Y%m%dT%H%M%SZ)}"
repeats="${3:-3}"
bin="$build/engine/brisance"
mpirun=(mpirun --oversubscribe)
[[ $(id -u) -eq 0 ]] && mpirun+=(--allow-run-as-root)
export OMP_WAIT_POLICY=passive
mkdir -p "$out"

lattice_job="$out/intact_lattice_1e6.json"
cat > "$lattice_job" <<'EOF'
{ "name": "intact_lattice_1e6", "seed": 1,
  "scene": { "kind": "box", "size_mm": [8.9, 8.9, 8.9], "particle_diameter_mm": 0.1, "packing": "fcc" },
  "load": { "kind": "expansion", "strain_rate_per_s": 100 },
  "run": { "t_end_us": 1.1, "dt_safety": 0.5 },
  "analysis": { "fit": "none" } }
EOF

# run NAME RANKS THREADS JOB [--set ...]: one run, its result.json as $out/NAME.json
run() {
  local name="$1" ranks="$2" threads="$3" job="$4"
  shift 4
  local load
  load="$(cut -d' ' -f1-3 /proc/loadavg)"
  local launch=()
  if [[ "$ranks" -gt 1 ]]; then launch=("${mpirun[@]}" -np "$ranks" --bind-to none); fi
  "${launch[@]}" "$bin" run "$job" --quiet --threads "$threads" --out "$out/$name" "$@" >/dev/null
  /usr/bin/python3 - "$out/$name/result.json" "$out/$name.json" "$load" <<'EOF'
import json, sys
r = json.load(open(sys.argv[1]))
r["bench_load_average"] = sys.argv[3]
json.dump(r, open(sys.argv[2], "w"), indent=1)
EOF
  rm -rf "${out:?}/$name"
  echo "$name: load $load"
}

for k in $(seq 1 "$repeats"); do
  run "lattice_1x2_$k" 1 2 "$lattice_job"
  run "lattice_2x1_$k" 2 1 "$lattice_job"
done
for rt in "1 2" "2 1" "3 1"; do
  set -- $rt
  run "quickstart_${1}x${2}" "$1" "$2" "$root/examples/quickstart.json" --set run.t_end_us=4
done

/usr/bin/python3 - "$out" <<'EOF'
import glob, json, os, statistics, sys
out = sys.argv[1]
def load(name):
    return json.load(open(os.path.join(out, name + ".json")))
def rate(r):
    rep = r["replicas"][0]
    return rep["particles"] * rep["steps"] / rep["wall_s"]
pairs = sorted(glob.glob(os.path.join(out, "lattice_1x2_*.json")))
rows = []
for p in pairs:
    k = p.rsplit("_", 1)[1][:-5]
    a, b = load(f"lattice_1x2_{k}"), load(f"lattice_2x1_{k}")
    d = b["decomposition"]
    rows.append((k, rate(a), rate(b), rate(b) / rate(a), d, a["bench_load_average"], b["bench_load_average"]))
print("\n| pair | 1x2 particle-steps/s | 2x1 particle-steps/s | 2x1 / 1x2 | ghosts per rank | bytes/step per rank | messages/step per rank | wait s per rank | load avg (1x2; 2x1) |")
print("|---|---|---|---|---|---|---|---|---|")
for k, ra, rb, q, d, la, lb in rows:
    print(f"| {k} | {ra:.3g} | {rb:.3g} | {q:.3f} | {d['ghosts_per_rank']} | "
          f"{[round(x) for x in d['ghost_bytes_per_step_per_rank']]} | "
          f"{[round(x, 2) for x in d['ghost_messages_per_step_per_rank']]} | "
          f"{[round(x, 2) for x in d['communication_wait_s_per_rank']]} | {la}; {lb} |")
if rows:
    print(f"\nmedian 2x1 / 1x2 = {statistics.median(r[3] for r in rows):.3f} over {len(rows)} pairs")
print("\n| quickstart | state_hash | particle-steps/s | halo rebuilds | wait s per rank |")
print("|---|---|---|---|---|")
for name in ("quickstart_1x2", "quickstart_2x1", "quickstart_3x1"):
    r = load(name)
    d = r.get("decomposition", {})
    print(f"| {name} | {r['state_hash']} | {rate(r):.3g} | {d.get('halo_rebuilds', '-')} | "
          f"{[round(x, 2) for x in d.get('communication_wait_s_per_rank', [])]} |")
# The end of a split run: the whole model to rank 0, which labels the fragments (and runs the rest
# of the analysis); against the stepping time of the same run.
print("\n| run | particles | beams | gathered MB | B/particle | gather s | labelling s | labelling ns/particle | stepping s | (gather + labelling) / stepping | load avg |")
print("|---|---|---|---|---|---|---|---|---|---|---|")
for path in sorted(glob.glob(os.path.join(out, "*.json"))):
    r = json.load(open(path))
    g = r.get("decomposition", {}).get("final_gather")
    if not g or "scene" not in r:
        continue
    n, nb = r["scene"]["particles"], r["scene"]["beams"]
    run_s = r["timing"]["run_s"]
    print(f"| {os.path.basename(path)[:-5]} | {n} | {nb} | {g['bytes'] / 1e6:.1f} | {g['bytes'] / n:.0f} | "
          f"{g['s']:.3f} | {g['labelling_s']:.3f} | {g['labelling_s'] / n * 1e9:.0f} | {run_s:.1f} | "
          f"{(g['s'] + g['labelling_s']) / run_s:.4f} | {r['bench_load_average']} |")
EOF
/usr/bin/python3 "$root/bench/mpi_scaling_model.py" --check "$out"
