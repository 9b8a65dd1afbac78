#!/bin/bash
# Stand-in for `brisance run SPEC --out DIR ...` in the executor tests: does what the job's name
# says, so every way a run can end is reachable in a fraction of a second.
spec="$2"
dir="$4"
mkdir -p "$dir"
name=$(grep -o '"name":"[^"]*"' "$spec" | head -1 | cut -d'"' -f4)
case "$name" in
  crash)
    echo "about to dereference a null pointer" >&2
    kill -SEGV $$ ;;
  killed)
    kill -KILL $$ ;;
  fail)
    echo '{"status":"failed","error":"energy balance error 0.5 above run.max_energy_error"}' > "$dir/result.json"
    echo "run failed: energy balance error 0.5 above run.max_energy_error" >&2
    exit 3 ;;
  bad)
    echo "error: /scene/size_mm: must be positive" >&2
    exit 2 ;;
  no-result)
    exit 0 ;;
  odd-exit)
    echo "something unexpected" >&2
    exit 7 ;;
  fds)
    # Which descriptors the child holds beyond stdin/out/err (the lock must be one, no others).
    ls /proc/$$/fd > "$dir/fds.txt"
    exit 7 ;;
  sleep)
    # Waits for a signal like a real run: SIGINT/SIGTERM → exit 4 (a checkpoint written),
    # SIGUSR1 → cancelled with a partial result, exit 3.
    trap 'echo "stopped by signal" >&2; exit 4' INT TERM
    cancelled() {
      echo '{"status":"cancelled","error":"cancelled"}' > "$dir/result.json"
      echo "run cancelled" >&2
      exit 3
    }
    trap cancelled USR1
    echo '{"fraction":0.5,"simulated_us":1,"t_end_us":2,"eta_s":1,"step":7}' > "$dir/progress.json"
    for i in $(seq 1 600); do sleep 0.05; done
    exit 0 ;;
  stubborn)
    trap '' INT TERM USR1
    echo '{"fraction":0.5,"step":1}' > "$dir/progress.json"
    for i in $(seq 1 600); do sleep 0.05; done
    exit 0 ;;
  *)
    echo "fake_brisance.sh: no behaviour for job name '$name'" >&2
    exit 9 ;;
esac
