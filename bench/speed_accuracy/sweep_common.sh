# Shared by the sweeps in this folder; sourced, not run. The sourcing script sets `here` (its
# folder), OUT (its CSV) and the array `columns`: the result fields of its rows (result_row.py
# names), which also head the CSV. The crack-cube sweeps also set REPLICAS, SIZE_MM, T_END_US
# and THREADS.

# sweep_setup BUILD_DIR: sets root and cli (exits 2 when the CLI is not built), exports a
# passive OpenMP wait policy and makes the scratch folder `work`, removed on exit.
sweep_setup() {
  root=$(cd "$here/../.." && pwd)
  local build=${1:-$root/build}
  cli=${BRISANCE:-$build/engine/brisance}
  [[ -x $cli ]] || { echo "needs $cli: cmake --build $build --target brisance (or set BRISANCE)" >&2; exit 2; }
  export OMP_WAIT_POLICY=${OMP_WAIT_POLICY:-passive}
  work=$(mktemp -d)
  trap 'rm -rf "$work"' EXIT
}

# sweep_header KEY...: starts $OUT with the header KEY...,<columns>,load1.
sweep_header() {
  local IFS=,
  echo "$*,${columns[*]},load1" >"$OUT"
}

# sweep_row EXAMPLE TAG FIRST SET...: runs examples/EXAMPLE.json as job TAG with the --set
# overrides SET... (THREADS threads), then appends the row FIRST,<columns>,load1 to $OUT and
# prints it. FIRST is the row's leading field(s), comma-separated. A run that fails still adds
# its row (result_row.py's `status` says how it failed) when it wrote a result; one that wrote
# none is reported on stderr with its log's last lines.
sweep_row() {
  local example=$1 tag=$2 first=$3 set sets=()
  shift 3
  for set in "$@"; do sets+=(--set "$set"); done
  if ! "$cli" run "$root/examples/$example.json" --out "$work/$tag" --threads "${THREADS:-2}" \
    "${sets[@]}" --set "name=$tag" >"$work/$tag.log" 2>&1; then
    echo "$tag failed:" >&2
    tail -3 "$work/$tag.log" >&2
    [[ -s $work/$tag/result.json ]] || return 0
  fi
  local load1
  load1=$(cut -d' ' -f1 /proc/loadavg)
  /usr/bin/python3 "$here/result_row.py" "$work/$tag/result.json" "lead=$first" "${columns[@]}" \
    "load1=$load1" | tee -a "$OUT"
}

# The crack-cube sweeps: crack_sweep_header KEY, and crack_sweep_row TAG KEY=VALUE SET... runs
# examples/crack_cube.json with REPLICAS, SIZE_MM and T_END_US and the overrides SET..., its
# row led by VALUE.
crack_sweep_header() { sweep_header "$1"; }
crack_sweep_row() {
  local tag=$1 first=$2
  shift 2
  sweep_row crack_cube "crack_$tag" "${first#*=}" "replicas=$REPLICAS" "scene.size_mm=$SIZE_MM" \
    "run.t_end_us=$T_END_US" "$@"
}
