#pragma once
// The one entry point that runs a job, shared by `brisance run` and the job service.
#include <atomic>
#include <cstdint>
#include <functional>
#include <string>

#include <nlohmann/json.hpp>

#include "engine/common/error.h"
#include "engine/model/model.h"

namespace brisance {
class RankSplit;
}

namespace brisance {

struct Progress {
  double fraction = 0;            ///< 0–1
  double simulated_us = 0;
  double t_end_us = 0;
  double particle_steps_per_s = 0;
  std::uint64_t broken_beams = 0;
  std::uint64_t step = 0;
  double eta_s = 0;               ///< wall seconds left, estimated
  int replica = 0;                ///< 0-based replica being run
};

struct RunControl {
  int threads = 0;                         ///< 0: OpenMP default
  double progress_interval_s = 1.0;        ///< wall seconds between on_progress calls
  std::function<void(const Progress&)> on_progress;  ///< called from the running thread
  const std::atomic<bool>* cancel = nullptr;         ///< checked every progress check
  /// Directory for the job's VTK snapshots (output.vtk_times_us, output.vtk_final): DIR/vtk/
  /// step_<n>.vtp and DIR/snapshots.pvd. Empty: no snapshots are written (the job service).
  std::string output_dir;
  /// Set when the run is shared by several MPI ranks (engine/apps passes engine/parallel's);
  /// then rank 0 alone returns the result (the others an empty object) and reports progress.
  RankSplit* ranks = nullptr;
};

/// The run failed (instability, NaN, energy blow-up, cancellation); `result` holds what was
/// produced up to the failure, with `status` and `error` set.
class RunFailure : public RunError {
 public:
  RunFailure(const std::string& reason, nlohmann::json result)
      : RunError(reason), result_(std::move(result)) {}
  const nlohmann::json& result() const { return result_; }

 private:
  nlohmann::json result_;
};

/// Cancelled through RunControl::cancel.
class RunCancelled : public RunFailure {
 public:
  using RunFailure::RunFailure;
};

/// The validated job's "material" object (GPa, 1/µs) as the engine's SI Material.
Material material_from_job(const nlohmann::json& material);

/// Validates `job` (schemas/job.schema.json), fills defaults, builds the scene, runs it and
/// returns the result document (schemas/result.schema.json). Throws InputError for a bad job
/// (nothing is run), RunFailure when the run itself fails.
nlohmann::json run_job(const nlohmann::json& job, const RunControl& control = {});

}  // namespace brisance
