#include "server/executors/make_executor.h"

#include <unistd.h>

#include <filesystem>

#include "engine/common/error.h"
#include "server/executors/child_process.h"
#include "server/executors/local_executor.h"
#include "server/executors/slurm_executor.h"
#include "server/executors/thread_executor.h"

namespace brisance::server {

std::string this_executable() {
  std::error_code ec;
  auto p = std::filesystem::read_symlink("/proc/self/exe", ec);
  return ec ? std::string("brisance") : p.string();
}

std::unique_ptr<Executor> make_executor(const ExecutorOptions& o, const std::string& db_path,
                                        RunFunction in_process_run) {
  if (o.kind == "thread") return std::make_unique<ThreadExecutor>(std::move(in_process_run));
  const std::string spool = o.spool.empty() ? db_path + ".spool" : o.spool;
  const std::string binary = o.binary.empty() ? this_executable() : o.binary;
  if (o.kind != "local" && o.kind != "slurm")
    throw InputError("--executor", "'" + o.kind + "' is not one of local, slurm, thread");
  std::error_code ec;
  std::filesystem::create_directories(spool, ec);
  if (ec || !std::filesystem::is_directory(spool))
    throw InputError("--spool", "cannot create " + spool + (ec ? ": " + ec.message() : ""));
  if (o.kind == "local") {
    LocalExecutorOptions lo;
    lo.binary = binary;
    lo.spool = spool;
    lo.keep_spool = o.keep_spool;
    lo.stop_kill_after_s = o.stop_grace_s;
    return std::make_unique<LocalExecutor>(lo);
  }
  CommandResult probe = run_command({"sbatch", "--version"}, 30);
  if (!probe.ok()) throw InputError("--executor", "slurm needs sbatch on PATH: " + probe.err);
  SlurmExecutorOptions so;
  so.binary = binary;
  so.spool = spool;
  so.partition = o.partition;
  so.sbatch_args = o.sbatch_args;
  if (!o.srun_args.empty()) so.srun_args = o.srun_args;
  so.keep_spool = o.keep_spool;
  so.poll_s = o.slurm_poll_s;
  return std::make_unique<SlurmExecutor>(so);
}

}  // namespace brisance::server
