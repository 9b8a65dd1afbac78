#pragma once
// Builds the executor `brisance serve --executor NAME` asks for.
#include <memory>
#include <string>
#include <vector>

#include "server/engine_hooks.h"
#include "server/executors/executor.h"

namespace brisance::server {

struct ExecutorOptions {
  std::string kind = "local";  ///< thread, local or slurm
  std::string spool;           ///< empty: DB.spool next to the database
  std::string binary;          ///< brisance for child runs; empty: this executable
  bool keep_spool = false;
  std::string partition;                 ///< slurm
  std::vector<std::string> sbatch_args;  ///< slurm
  std::vector<std::string> srun_args;    ///< slurm, ranked jobs; empty: --mpi=pmix
  double slurm_poll_s = 5;               ///< slurm
  double stop_grace_s = 10;              ///< local: the service's --grace (a stopping child's time)
};

/// Throws InputError("--executor", ...) for an unknown kind or, for slurm, no sbatch on PATH;
/// InputError("--spool", ...) when the spool folder cannot be created.
std::unique_ptr<Executor> make_executor(const ExecutorOptions& options, const std::string& db_path,
                                        RunFunction in_process_run);

/// The running executable (/proc/self/exe).
std::string this_executable();

}  // namespace brisance::server
