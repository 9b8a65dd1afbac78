#pragma once
// `local`: each job runs as its own child process, `brisance run spec.json --out
// SPOOL/job-<id>/run --resume`, so a crash, a signal or running out of memory ends that job and
// not the service. Progress comes from the child's progress.json; DELETE sends SIGUSR1 (cancel,
// partial result), a stopping service SIGTERM (the run writes a checkpoint, the job is re-queued
// and its next run continues from it); the exit status, stderr and result.json give the job's
// state and reason (run_ending.h).
#include <filesystem>
#include <string>
#include <vector>

#include "server/executors/executor.h"
#include "server/executors/job_spool.h"

namespace brisance::server {

struct LocalExecutorOptions {
  std::filesystem::path binary;  ///< the brisance executable
  std::filesystem::path spool;
  bool keep_spool = false;       ///< keep the folders of succeeded and cancelled jobs too
  double poll_s = 0.2;           ///< how often progress, cancel and stop are looked at
  double cancel_kill_after_s = 2;  ///< a child still running this long after SIGUSR1 (DELETE) is killed
  /// A stopping service: a child still running this long after SIGTERM (time to write its
  /// checkpoint) is killed; the service's --grace.
  double stop_kill_after_s = 10;
  /// Launcher for jobs with resources.ranks > 1; the rank count and the brisance command follow.
  std::vector<std::string> mpi_launcher = {"mpirun", "-np"};
};

class LocalExecutor : public Executor {
 public:
  explicit LocalExecutor(LocalExecutorOptions options);
  const char* name() const override { return "local"; }
  void check(const nlohmann::json& job) const override;
  ExecutionOutcome run(const JobRecord& job, const ExecutionContext& ctx) override;
  bool stops_at_once() const override { return true; }
  void cleanup(const JobRecord& job, JobState final_state) override;

  /// The command line of a job's run (for the log and the tests).
  std::vector<std::string> command(const JobRecord& job, const nlohmann::json& spec, int threads,
                                   bool concurrent_replicas = false) const;

 private:
  LocalExecutorOptions options_;
  JobSpool spool_;
  bool mpi_ = false;  ///< the binary splits a run over MPI ranks
};

}  // namespace brisance::server
