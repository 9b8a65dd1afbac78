#pragma once
// Where and how a claimed job runs. The worker pool claims jobs from the store and hands each to
// the service's one executor, which blocks the worker thread until the run ends, the user
// cancels it or the service stops. Executors: `thread` (run_job inside the service process),
// `local` (a child `brisance run` per job), `slurm` (an sbatch job per job).
#include <atomic>
#include <cstdint>
#include <functional>
#include <string>

#include <nlohmann/json.hpp>

#include "engine/api/run_job.h"
#include "server/job_record.h"

namespace brisance::server {

/// What a worker gives an executor for one run.
struct ExecutionContext {
  int threads = 0;  ///< the service's --threads (0: OpenMP default); a job's resources may override
  bool concurrent_replicas = false;  ///< the service's --concurrent-replicas (RunControl)
  const std::atomic<bool>* cancel = nullptr;  ///< set by DELETE: stop, report cancelled
  const std::atomic<bool>* stop = nullptr;    ///< set when the service stops: hand the job back
  /// Set when either of the above is: what an in-process run_job polls.
  const std::atomic<bool>* halt = nullptr;
  std::function<void(const Progress&)> on_progress;
  /// Stores the executor's handle of the run (a Slurm job id) so a later service can follow it.
  std::function<void(const std::string& ref)> record_ref;
};

struct ExecutionOutcome {
  enum class Kind {
    succeeded,  ///< `result` is the result document
    failed,     ///< the job itself failed; `result` is the partial result or null
    cancelled,  ///< stopped at the user's request; `result` as for failed
    requeue,    ///< stopped by the service or from outside, not the job's fault: run it again
                ///< (from its checkpoint when it left one), without spending an attempt
    detached,   ///< the service stops but the run goes on elsewhere (Slurm): leave it running
  };
  Kind kind = Kind::failed;
  nlohmann::json result;
  std::string reason;
};

class Executor {
 public:
  virtual ~Executor() = default;
  /// "thread", "local" or "slurm": stored with each run.
  virtual const char* name() const = 0;
  /// Refuses, at submission, a job this executor cannot run; throws InputError(pointer, ...).
  virtual void check(const nlohmann::json& /*validated_job*/) const {}
  /// Runs `job` (or, when job.executor_ref is set, follows the run an earlier service started)
  /// until it ends or `ctx` asks it to stop. Exceptions count as a failure of the service.
  virtual ExecutionOutcome run(const JobRecord& job, const ExecutionContext& ctx) = 0;
  /// True when a run outlives the service (Slurm): a job left running with a stored handle is
  /// followed again at the next start instead of being re-queued.
  virtual bool reattaches() const { return false; }
  /// True when a stopping service should ask its runs to stop at once, not after --grace:
  /// the run checkpoints and continues later (local), or goes on without the service (Slurm).
  /// The executor then bounds the stop itself.
  virtual bool stops_at_once() const { return false; }
  /// The job reached a final state and is stored: its working files may go.
  virtual void cleanup(const JobRecord& /*job*/, JobState /*final_state*/) {}
};

}  // namespace brisance::server
