#!/usr/bin/env bash
# Service throughput on loopback with wrk (Debian package `wrk`): GET /v1/results queries per
# second over a store of stored results, and POST /v1/jobs latency. Not a test: prints numbers.
#   bench/bench_service.sh [BRISANCE_BINARY] [DURATION_S]
set -euo pipefail
bin=${1:-build/engine/brisance}
duration=${2:-10}
command -v wrk > /dev/null || { echo "needs wrk: apt-get install wrk" >&2; exit 2; }
command -v sqlite3 > /dev/null || { echo "needs sqlite3: apt-get install sqlite3" >&2; exit 2; }
tmp=$(mktemp -d)
trap 'kill "$pid" 2> /dev/null || true; wait "$pid" 2> /dev/null || true; rm -rf "$tmp"' EXIT

# --workers 0: jobs are stored but not run, so simulations do not compete with the HTTP threads.
"$bin" serve --db "$tmp/bench.db" --port 0 --workers 0 --max-queue 10000000 --http-threads 8 \
  > "$tmp/serve.log" 2>&1 &
pid=$!
for _ in $(seq 300); do
  port=$(grep -o 'listening on http://127.0.0.1:[0-9]*' "$tmp/serve.log" | grep -o '[0-9]*$' || true)
  [[ -n "$port" ]] && break
  sleep 0.1
done
[[ -n "$port" ]] || { cat "$tmp/serve.log"; exit 1; }
base="http://127.0.0.1:$port"

# 2000 stored results with spread fit parameters, written straight into the store (the service
# would take hours to simulate them); jobs get a real row each so joins and links stay valid.
sqlite3 "$tmp/bench.db" <<'SQL'
.timeout 10000
WITH RECURSIVE n(i) AS (SELECT 1 UNION ALL SELECT i + 1 FROM n WHERE i < 2000)
INSERT INTO jobs (name, spec_json, spec_hash, scene_kind, seed, state, attempts, progress,
                  created_at, finished_at, run_s)
SELECT 'bench ' || i, '{}', printf('%016x', i), CASE i % 3 WHEN 0 THEN 'box' ELSE 'cylinder' END,
       i, 'succeeded', 1, 1, 0, 1, 1 FROM n;
INSERT INTO results (job_id, scene_kind, job_name, seed, spec_hash, fragment_count, fit_selected,
                     alpha, alpha_err, beta, r2, wall_s, particle_steps_per_s, result_json, created_at)
SELECT id, scene_kind, name, seed, spec_hash, 100 + seed % 50, 'eq3_1', 1.0 + (seed % 100) / 100.0,
       0.05, 0.5, 0.99, 1, 1e7, '{}', 0 FROM jobs WHERE name LIKE 'bench %';
SQL

echo "== GET /v1/results?scene=box&min_alpha=1.2&max_alpha=1.8&order=alpha&limit=20 (${duration}s, 4 threads, 8 connections)"
wrk -t4 -c8 -d"${duration}s" --latency "$base/v1/results?scene=box&min_alpha=1.2&max_alpha=1.8&order=alpha&limit=20"

echo "== GET /v1/jobs/1"
wrk -t4 -c8 -d"${duration}s" --latency "$base/v1/jobs/1"

# POST latency: each submission is validated and stored in one synchronous (fsync'd) write.
job='{"name":"bench post","scene":{"kind":"box","size_mm":[1,1,1]},"load":{"kind":"expansion"},"run":{"t_end_us":1}}'
cat > "$tmp/post.lua" <<LUA
wrk.method = "POST"
wrk.body = '$job'
wrk.headers["Content-Type"] = "application/json"
LUA
echo "== POST /v1/jobs (${duration}s, 2 threads, 4 connections)"
wrk -t2 -c4 -d"${duration}s" --latency -s "$tmp/post.lua" "$base/v1/jobs"
curl -s "$base/metrics" | grep -E '^brisance_(jobs|queue_length)' || true
