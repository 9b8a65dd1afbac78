#pragma once
// What `brisance run` and `brisance resume` share around the run itself: the run log, signals
// (SIGINT and SIGTERM: a checkpoint, then a clean stop; SIGUSR1: cancel), the result file, the
// summary and the exit code (0 completed, 3 failed or cancelled, 4 interrupted with a
// checkpoint to resume from).
#include <filesystem>
#include <functional>
#include <string>

#include <nlohmann/json.hpp>

#include "engine/api/run_job.h"

namespace brisance {

inline constexpr int kExitInterrupted = 4;

struct SessionOptions {
  std::filesystem::path out_dir;
  int threads = 0;
  bool concurrent_replicas = false;  ///< RunControl::concurrent_replicas
  bool quiet = false;
  bool append_log = false;   ///< a resumed run continues the log
  bool snapshots = true;     ///< false: no VTK snapshots whatever the job asks
  std::string command;       ///< "run" or "resume", for the log's header
  nlohmann::json job;        ///< validated
  /// Several MPI ranks (null: one process): every rank runs `body`, rank 0 alone logs and
  /// writes; the others return the same exit code quietly.
  RankSplit* split = nullptr;
};

/// Runs `body` (run_job or resume_job with the control it is given) inside the session.
int run_session(int argc, char** argv, const SessionOptions& options,
                const std::function<nlohmann::json(const RunControl&)>& body);

/// The summary lines printed after a run (also used when `run --resume` finds the run done).
std::string summary_text(const nlohmann::json& result, const std::filesystem::path& written);

}  // namespace brisance
