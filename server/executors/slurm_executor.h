#pragma once
// `slurm`: each job becomes one sbatch job (slurm_script.h) running `brisance run` in its spool
// folder, which must be on a file system the compute nodes share. The service follows it with
// squeue, reads progress.json while it runs, cancels it with scancel (SIGUSR1 first, so the run
// stops cleanly with its partial result), and once Slurm is done with it takes the final state from sacct (or scontrol
// when there is no accounting) and the result from result.json. The Slurm job id is stored as
// the run's handle: a service that stops leaves the job running and the next one follows it.
#include <filesystem>
#include <string>
#include <vector>

#include "server/executors/executor.h"
#include "server/executors/job_spool.h"

namespace brisance::server {

struct SlurmExecutorOptions {
  std::filesystem::path binary;  ///< brisance, at a path the compute nodes see
  std::filesystem::path spool;   ///< shared with the compute nodes
  std::string partition;         ///< empty: the cluster's default
  std::vector<std::string> sbatch_args;
  std::vector<std::string> srun_args = {"--mpi=pmix"};  ///< for jobs with ranks > 1
  bool keep_spool = false;
  double poll_s = 5;          ///< squeue interval
  double kill_after_s = 60;   ///< after scancel --signal=INT, a plain scancel follows
  double command_timeout_s = 60;
};

class SlurmExecutor : public Executor {
 public:
  explicit SlurmExecutor(SlurmExecutorOptions options);
  const char* name() const override { return "slurm"; }
  void check(const nlohmann::json& job) const override;
  ExecutionOutcome run(const JobRecord& job, const ExecutionContext& ctx) override;
  bool reattaches() const override { return true; }
  bool stops_at_once() const override { return true; }
  void cleanup(const JobRecord& job, JobState final_state) override;

  /// --job-name of a job's Slurm job: names the spool too, so two services never mix.
  std::string slurm_name(std::int64_t id) const;

 private:
  struct FinalState {
    std::string state;  ///< COMPLETED, FAILED, ...; empty when Slurm no longer knows
    std::optional<int> exit_code;
    int signal = 0;
  };
  /// The job's state in squeue; "" when squeue no longer lists it; nullopt when squeue failed.
  std::optional<std::string> queue_state(const std::string& slurm_id) const;
  FinalState final_state(const std::string& slurm_id) const;
  /// A Slurm job of this name that is still pending or running (left by a service that died
  /// between sbatch and storing its id).
  std::string find_by_name(const std::string& name) const;
  std::string submit(const JobRecord& job, const nlohmann::json& spec, int threads,
                     const ExecutionContext& ctx, std::string& error) const;

  SlurmExecutorOptions options_;
  JobSpool spool_;
  std::string tag_;
  bool mpi_ = false;  ///< the binary splits a run over MPI ranks (as this host sees it)
};

}  // namespace brisance::server
