#pragma once
// The job's `resources` (schemas/job.schema.json): how many processes and threads a run gets and
// how long it may take, read once from the validated job; and its memory limit in bytes.
#include <cstdint>
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

namespace brisance::server {

struct JobResources {
  int ranks = 1;             ///< MPI ranks (processes)
  int threads_per_rank = 0;  ///< OpenMP threads per rank; 0: the service's --threads
  std::optional<double> time_limit_min;  ///< Slurm --time; none (0 in the job): the partition's limit

  /// threads_per_rank, else `service_threads`.
  int threads(int service_threads) const { return threads_per_rank > 0 ? threads_per_rank : service_threads; }
};

/// Defaults for a job without `resources`.
JobResources job_resources(const nlohmann::json& validated_job);

/// limits.memory_fraction × this machine's physical RAM, in bytes; 0 when RAM is unknown.
std::uint64_t memory_limit_bytes(const nlohmann::json& validated_job);
/// This machine's physical RAM in bytes (0 when unknown).
std::uint64_t physical_ram_bytes();

/// Whether `binary --version` says it was built with MPI ("... MPI ..."): only such a build
/// splits one run over ranks; any other would run `ranks` copies of the whole job.
bool runs_mpi(const std::string& binary);
/// Throws InputError at /resources/ranks when the job asks for ranks and `mpi` is false.
void check_ranks(const nlohmann::json& validated_job, bool mpi, const std::string& binary);

}  // namespace brisance::server
