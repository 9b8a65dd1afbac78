#pragma once
// The engine functions the service calls, gathered so tests can replace the simulation with a
// fast stand-in while everything else (validation, HTTP, store) stays real. The service uses
// only these public engine entry points.
#include <cstdint>
#include <functional>
#include <string>

#include <nlohmann/json.hpp>

#include "engine/analysis/fit_api.h"
#include "engine/api/run_job.h"
#include "engine/api/work_estimate.h"

namespace brisance::server {

/// Runs one job; the executor of a worker. Same contract as brisance::run_job.
using RunFunction = std::function<nlohmann::json(const nlohmann::json& job, const RunControl&)>;

struct EngineHooks {
  /// Returns the job with defaults filled; throws InputError(pointer, message).
  std::function<nlohmann::json(const nlohmann::json& job)> validate;
  std::function<std::string(const nlohmann::json& job)> hash;
  RunFunction run;
  /// Fits a sieving table (CSV text) or an n(s) table with the POST /v1/fits options.
  /// Returns the `fit`/`regions` document.
  std::function<nlohmann::json(const std::string& csv_text, const analysis::FitOptions& options)>
      fit_sieve;
  std::function<nlohmann::json(const nlohmann::json& n_s, const analysis::FitOptions& options)>
      fit_ns;
  /// Particles the validated job's scene would hold, estimated without building it.
  std::function<std::uint64_t(const nlohmann::json& job)> estimate_particles;
  /// Particles, memory and particle-steps of the validated job (engine/api/work_estimate.h).
  std::function<WorkEstimate(const nlohmann::json& job)> estimate_work;
  /// SVG of n(s) and MPF for a result document.
  std::function<std::string(const nlohmann::json& result)> plot_svg;
};

/// The real engine: run_job on local threads (the "local" executor; Slurm would be another).
EngineHooks engine_hooks();

}  // namespace brisance::server
