#include "server/executors/job_resources.h"

#include <unistd.h>

#include "engine/common/error.h"
#include "server/executors/child_process.h"

namespace brisance::server {

JobResources job_resources(const nlohmann::json& job) {
  JobResources r;
  if (!job.contains("resources") || !job["resources"].is_object()) return r;
  const nlohmann::json& res = job["resources"];
  r.ranks = res.value("ranks", 1);
  r.threads_per_rank = res.value("threads_per_rank", 0);
  if (res.contains("time_limit_min") && res["time_limit_min"].is_number() && res["time_limit_min"].get<double>() > 0)
    r.time_limit_min = res["time_limit_min"].get<double>();
  return r;
}

std::uint64_t physical_ram_bytes() {
  const long pages = sysconf(_SC_PHYS_PAGES), page = sysconf(_SC_PAGE_SIZE);
  return pages > 0 && page > 0 ? static_cast<std::uint64_t>(pages) * static_cast<std::uint64_t>(page) : 0;
}

std::uint64_t memory_limit_bytes(const nlohmann::json& job) {
  double fraction = 0.8;
  if (job.contains("/limits/memory_fraction"_json_pointer) && job["limits"]["memory_fraction"].is_number())
    fraction = job["limits"]["memory_fraction"].get<double>();
  return static_cast<std::uint64_t>(fraction * static_cast<double>(physical_ram_bytes()));
}

bool runs_mpi(const std::string& binary) {
  CommandResult r = run_command({binary, "--version"}, 30);
  return r.ok() && r.out.find("MPI") != std::string::npos;
}

void check_ranks(const nlohmann::json& job, bool mpi, const std::string& binary) {
  const int ranks = job_resources(job).ranks;
  if (ranks > 1 && !mpi)
    throw InputError("/resources/ranks", "ranks = " + std::to_string(ranks) + " needs a brisance built with MPI; " +
                                             binary + " is not (its --version names no MPI); use ranks = 1");
}

}  // namespace brisance::server
