#pragma once
// How a job's process ended, and what that makes of the job: the one place that turns exit
// statuses, signals, Slurm states, result.json and stderr into succeeded / failed / cancelled /
// re-queued with a reason a user can act on. Shared by the local and the Slurm executor.
#include <cstdint>
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "server/executors/executor.h"

namespace brisance::server {

struct RunEnding {
  std::optional<int> exit_code;  ///< when it exited (for Slurm: ExitCode's first number)
  int signal = 0;                ///< when a signal ended it
  double max_rss_bytes = 0;      ///< peak resident memory; 0: unknown
  std::string stderr_line;       ///< the telling line of its stderr (job_spool.h)
  std::optional<nlohmann::json> result;  ///< result.json, when it wrote one
  bool cancel_sent = false;      ///< the service asked it to stop for a DELETE
  bool stop_sent = false;        ///< the service asked it to stop because the service stops
  bool killed_after_timeout = false;  ///< it ignored the request and was killed
  std::uint64_t memory_limit_bytes = 0;
  std::string slurm_state;       ///< "COMPLETED", "OUT_OF_MEMORY", ...; empty when not Slurm
  std::string where;             ///< where to look for more, e.g. "SPOOL/job-7/stderr.txt"
};

ExecutionOutcome job_outcome(const RunEnding& e);

/// `brisance run`'s exit status when it stopped on SIGTERM/SIGINT after writing a checkpoint.
constexpr int kExitInterrupted = 4;

}  // namespace brisance::server
