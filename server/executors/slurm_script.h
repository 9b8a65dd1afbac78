#pragma once
// The sbatch script the Slurm executor submits for one job: the job's resources as #SBATCH
// lines, the memory limit of a local run (limits.memory_fraction of the node's RAM), and one
// `brisance run` in the job's spool folder (under srun when the job asks for MPI ranks).
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace brisance::server {

struct SlurmScriptInput {
  std::int64_t job_id = 0;
  std::string job_name;     ///< the job's `name`, for the comment only
  std::string slurm_name;   ///< --job-name (how a restarted service finds the job again)
  std::string dir;          ///< the job's spool folder (absolute): spec.json, stdout/stderr
  std::string out_dir;      ///< `brisance run --out`
  std::string binary;       ///< brisance, as the compute nodes see it
  int ranks = 1;
  int threads = 1;          ///< OpenMP threads per rank = --cpus-per-task
  std::optional<double> time_limit_min;
  std::string partition;    ///< empty: the cluster's default partition
  std::vector<std::string> sbatch_args;  ///< the service's --sbatch-arg, verbatim
  /// srun options for ranked runs (the service's --srun-arg); the MPI plug-in by default, so
  /// Open MPI's ranks find each other (without one each would run the whole job alone).
  std::vector<std::string> srun_args = {"--mpi=pmix"};
  double memory_fraction = 0.8;
  std::vector<std::string> run_args;     ///< extra `brisance run` arguments (e.g. --resume)
};

std::string slurm_job_script(const SlurmScriptInput& in);

/// `word` quoted for bash (single quotes), e.g. a path with spaces.
std::string shell_quote(const std::string& word);

}  // namespace brisance::server
