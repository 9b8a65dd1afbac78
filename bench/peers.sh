#!/usr/bin/env bash
# Peers side by side: brisance (bench/drivers/peer_punch.cpp) and the Debian peers (LAMMPS, Yade)
# on the same FCC punch problem (size, steps, thread count), one invocation, with the ratio.
# The peer scripts live outside this repository, in ../shared/peers relative to the project
# root (override with PEERS_DIR); peers that are missing (script or binary) are skipped with a
# message.  Each peer prints one key=value line; this script prints them and a table.
#   bench/peers.sh [N_TARGET] [STEPS] [THREADS...]    e.g. bench/peers.sh 100000 200 1 2
#   env: BUILD (build dir, default build), PEERS ("lammps yade"), PEERS_DIR, BENCH_V0
# Prerequisites for the peers: apt-get install lammps yade time (Debian 12).
set -uo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
n=${1:-100000}
steps=${2:-200}
shift $(( $# > 2 ? 2 : $# ))
threads=${*:-1 2}
build=${BUILD:-$root/build}
peers_dir=${PEERS_DIR:-$root/../shared/peers}
peers=${PEERS:-lammps yade}
driver=$build/bench/peer_punch
[[ -x $driver ]] || { echo "needs $driver: cmake --build $build --target peer_punch" >&2; exit 2; }
export OMP_WAIT_POLICY=${OMP_WAIT_POLICY:-passive}

echo "# peers.sh n_target=$n steps=$steps threads=\"$threads\" $(date -u +%FT%TZ)"
echo "# uptime: $(uptime)"
declare -A rate cpu usps
# Simulated µs per wall second: particle-steps/s ÷ particles × dt (each code at its own dt).
sim_us() { awk -v l="$1" -v r="$2" 'BEGIN { n = l; sub(/.*[ "]n[=":] ?/, "", n); sub(/[ ,].*/, "", n); d = l; sub(/.*[ "]dt[=":] ?/, "", d); sub(/[ ,}].*/, "", d); if (n > 0 && d > 0) printf "%.3g", r / n * d * 1e6 }'; }
# particle-steps per CPU-second of the loop: on a shared machine this is the steadier figure.
per_cpu() { awk -v l="$1" 'BEGIN { n = l; sub(/.* n=/, "", n); sub(/ .*/, "", n); s = l; sub(/.* steps=/, "", s); sub(/ .*/, "", s); c = l; sub(/.* loop_cpu_s=/, "", c); sub(/ .*/, "", c); if (c > 0) printf "%.0f", n * s / c }'; }
lines=()
for t in $threads; do
  line=$("$driver" "$n" "$steps" "$t") || { echo "brisance failed (threads=$t)" >&2; continue; }
  echo "$line"; lines+=("$line")
  rate[brisance,$t]=$(grep -o 'psteps_per_s=[0-9.e+]*' <<< "$line" | cut -d= -f2)
  cpu[brisance,$t]=$(per_cpu "$line")
  usps[brisance,$t]=$(sim_us "$line" "${rate[brisance,$t]}")
  for p in $peers; do
    script=$peers_dir/$p/bench.sh
    bin=$([[ $p == lammps ]] && echo lmp || echo "$p")
    if [[ ! -x $script ]]; then
      echo "# $p: skipped, no peer script at $script (the peer scripts are not part of this repo)"
      continue
    fi
    if ! command -v "$bin" > /dev/null; then
      echo "# $p: skipped, '$bin' not installed (apt-get install $p)"
      continue
    fi
    pl=$("$script" "$n" "$t" "$steps") || { echo "# $p failed (threads=$t)"; continue; }
    echo "$pl"; lines+=("$pl")
    rate[$p,$t]=$(grep -o 'psteps_per_s=[0-9.e+]*' <<< "$pl" | cut -d= -f2)
    cpu[$p,$t]=$(per_cpu "$pl")
    usps[$p,$t]=$(sim_us "$pl" "${rate[$p,$t]}")
  done
done

echo
echo "| threads | code | particle-steps/s | brisance / code | particle-steps per CPU-s | brisance / code (CPU) | simulated µs per wall s | brisance / code (per µs) |"
echo "|---|---|---|---|---|---|---|---|"
for t in $threads; do
  b=${rate[brisance,$t]:-}
  [[ -n $b ]] || continue
  bc=${cpu[brisance,$t]:-}
  bu=${usps[brisance,$t]:-}
  echo "| $t | brisance | $b | 1 | $bc | 1 | $bu | 1 |"
  for p in $peers; do
    r=${rate[$p,$t]:-}
    [[ -n $r ]] || continue
    c=${cpu[$p,$t]:-}
    u=${usps[$p,$t]:-}
    echo "| $t | $p | $r | $(awk -v b="$b" -v r="$r" 'BEGIN { printf "%.1f", b / r }') | $c |" \
      "$(awk -v b="$bc" -v r="$c" 'BEGIN { if (r > 0) printf "%.1f", b / r }') | $u |" \
      "$(awk -v b="$bu" -v r="$u" 'BEGIN { if (r > 0) printf "%.1f", b / r }') |"
  done
done
echo "# uptime at end: $(uptime)"
