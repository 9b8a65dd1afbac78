# Shared by crack_p0_sweep.sh and crack_resolution_sweep.sh; sourced, not run. The sourcing
# script sets `here` (its folder), REPLICAS, SIZE_MM, T_END_US, THREADS and OUT, and the array
# `columns`: the result fields of its rows (crack_result_row.py names), which also head its CSV.

# crack_sweep_setup BUILD_DIR: sets root and cli (exits 2 when the CLI is not built), exports a
# passive OpenMP wait policy and makes the scratch folder `work`, removed on exit.
crack_sweep_setup() {
  root=$(cd "$here/../.." && pwd)
  local build=${1:-$root/build}
  cli=${BRISANCE:-$build/engine/brisance}
  [[ -x $cli ]] || { echo "needs $cli: cmake --build $build --target brisance (or set BRISANCE)" >&2; exit 2; }
  export OMP_WAIT_POLICY=${OMP_WAIT_POLICY:-passive}
  work=$(mktemp -d)
  trap 'rm -rf "$work"' EXIT
}

# crack_sweep_header KEY: starts $OUT with the header KEY,<columns>.
crack_sweep_header() {
  local IFS=,
  echo "$1,${columns[*]}" >"$OUT"
}

# crack_sweep_row TAG KEY=VALUE SET...: runs examples/crack_cube.json as job crack_TAG with the
# sweep's REPLICAS, SIZE_MM, T_END_US and THREADS and the --set overrides SET..., then appends
# the row VALUE,<columns> to $OUT (and prints it). A failed run is reported on stderr (TAG with
# its first _ read as =, then the log's last lines) and adds no row. With row_uptime=1 each row
# is followed by the load average on stderr.
crack_sweep_row() {
  local tag=$1 first=$2 set sets=()
  shift 2
  for set in "$@"; do sets+=(--set "$set"); done
  "$cli" run "$root/examples/crack_cube.json" --out "$work/$tag" --threads "$THREADS" \
    --set "replicas=$REPLICAS" --set "scene.size_mm=$SIZE_MM" --set "run.t_end_us=$T_END_US" \
    "${sets[@]}" --set "name=crack_$tag" >"$work/$tag.log" 2>&1 ||
    { echo "${tag/_/=} failed:" >&2; tail -5 "$work/$tag.log" >&2; return 0; }
  /usr/bin/python3 "$here/crack_result_row.py" "$work/$tag/result.json" "$first" "${columns[@]}" |
    tee -a "$OUT"
  [[ ${row_uptime:-0} != 1 ]] || echo "  ($(uptime))" >&2
}
