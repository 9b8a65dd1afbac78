#!/usr/bin/env bash
# Replicas several at once (OpenMP tasks, `--concurrent-replicas on`) against one after another
# (`off`, the loop they replace): the same job, paired and alternating (on/off, then off/on) in
# one invocation, the 1-minute load average written before each run, and the state_hash of both
# checked equal. One CSV row per run; a summary per case (min and median wall s, ratio off/on).
#   bench/replica_tasks.sh [BUILD_DIR]      (default: build)
# Settings (environment): ROUNDS (3), THREADS (2), CASES (default "crack_cube quickstart
# cylinder_3mm"), CYLINDER_T_END_US (50: the lab cylinder shortened), BRISANCE (the CLI; a copy
# keeps a rebuild from changing it mid-run), OUT (default
# bench/tasks/replica_tasks.csv). Run at nice 0 with OMP_WAIT_POLICY=passive (set here).
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build=${1:-$root/build}
cli=${BRISANCE:-$build/engine/brisance}
[[ -x $cli ]] || { echo "no $cli: build first" >&2; exit 2; }
ROUNDS=${ROUNDS:-3}
THREADS=${THREADS:-2}
CASES=${CASES:-"crack_cube quickstart cylinder_3mm"}
OUT=${OUT:-$root/bench/tasks/replica_tasks.csv}
export OMP_WAIT_POLICY=passive
mkdir -p "$(dirname "$OUT")"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

echo "case,round,mode,load_1min,wall_s,run_s,scene_build_s,state_hash" >"$OUT"
for c in $CASES; do
  case $c in
    crack_cube) example=crack_cube sets=(replicas=5) ;;
    quickstart) example=quickstart sets=(replicas=4) ;;
    cylinder_3mm) example=cylinder_blast sets=(replicas=2 "run.t_end_us=${CYLINDER_T_END_US:-50}") ;;
    *) echo "unknown case $c" >&2; exit 2 ;;
  esac
  args=()
  for s in "${sets[@]}"; do args+=(--set "$s"); done
  for ((r = 1; r <= ROUNDS; ++r)); do
    order="on off"
    ((r % 2 == 0)) && order="off on"
    for mode in $order; do
      load=$(cut -d' ' -f1 /proc/loadavg)
      out=$work/$c-$mode
      "$cli" run "$root/examples/$example.json" "${args[@]}" --threads "$THREADS" --no-snapshots --quiet \
        --concurrent-replicas "$mode" --out "$out" >/dev/null
      jq -r --arg c "$c" --arg r "$r" --arg m "$mode" --arg l "$load" \
        '[$c, $r, $m, $l, .timing.wall_s, .timing.run_s, .timing.scene_build_s, .state_hash] | @csv' \
        "$out/result.json" | tr -d '"' >>"$OUT"
      tail -1 "$OUT" >&2
    done
  done
done

# Per case: min and median wall time of each mode, their ratio, and whether the hashes agree.
/usr/bin/python3 - "$OUT" <<'EOF'
import csv, statistics, sys
rows = list(csv.DictReader(open(sys.argv[1])))
print("| case | off: min / median wall s | on: min / median wall s | off/on (min) | off/on (median) | load 1 min | same state_hash |")
print("|---|---|---|---|---|---|---|")
for case in dict.fromkeys(r["case"] for r in rows):
    w = {m: [float(r["wall_s"]) for r in rows if r["case"] == case and r["mode"] == m] for m in ("off", "on")}
    loads = [float(r["load_1min"]) for r in rows if r["case"] == case]
    hashes = {r["state_hash"] for r in rows if r["case"] == case}
    off, on = w["off"], w["on"]
    print(f"| {case} | {min(off):.2f} / {statistics.median(off):.2f} | {min(on):.2f} / {statistics.median(on):.2f} "
          f"| {min(off) / min(on):.2f} | {statistics.median(off) / statistics.median(on):.2f} "
          f"| {min(loads):.1f}–{max(loads):.1f} | {'yes' if len(hashes) == 1 else 'NO'} |")
EOF
