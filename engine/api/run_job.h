#pragma once
// The one entry point that runs a job, shared by `brisance run` and the job service.
#include <atomic>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>

#include <nlohmann/json.hpp>

#include "engine/common/error.h"
#include "engine/io/checkpoint.h"
#include "engine/model/model.h"

namespace brisance {
class RankSplit;
}

namespace brisance {

struct Progress {
  double fraction = 0;            ///< 0–1
  /// What runs: "run" while stepping; while the scene is built its stage ("packing", "beams",
  /// "sort", "finish", "timestep"), with stage_fraction the stage's done share (0–1).
  std::string stage = "run";
  double stage_fraction = 0;
  double simulated_us = 0;
  double t_end_us = 0;
  double particle_steps_per_s = 0;
  double simulated_us_per_s = 0;  ///< simulated µs per wall second of this replica's stepping
  double dt_over_dt_crit = 0;     ///< dt_s / dt_crit_s (run.dt_safety)
  std::uint64_t broken_beams = 0;
  std::uint64_t step = 0;
  double eta_s = 0;               ///< wall seconds left, estimated
  int replica = 0;                ///< 0-based replica being run
};

enum class EventLevel { info, warning };

struct RunControl {
  int threads = 0;                         ///< 0: OpenMP default
  double progress_interval_s = 1.0;        ///< wall seconds between on_progress calls
  /// Called one call at a time, from a thread running the job.
  std::function<void(const Progress&)> on_progress;
  /// Several replicas left and several threads on one process: run that many replicas at once
  /// (one OpenMP task each, a share of the threads each) instead of one after another with all
  /// the threads. Every output but the timings is the same either way; the peak memory is that
  /// many replicas' (the work estimate's memory_bytes is one replica's). Runs with scheduled
  /// checkpoints (run.checkpoint_every_us / _wall_s) and split runs go one after another.
  bool concurrent_replicas = false;
  /// Checked every progress check while stepping and between pieces of the scene build.
  const std::atomic<bool>* cancel = nullptr;
  /// The run's folder (engine/api/run_files.h): history.csv, progress.json, checkpoint.bin
  /// (run.checkpoint_every_us, run.checkpoint_every_wall_s, and on `interrupt`), the VTK
  /// snapshots (output.vtk_*: DIR/vtk/step_<n>.vtp, DIR/snapshots.pvd). Empty: no files are
  /// written (the history is still in the result).
  std::string output_dir;
  /// Set when the run is shared by several MPI ranks (engine/apps passes engine/parallel's);
  /// then rank 0 alone returns the result (the others an empty object) and reports progress.
  RankSplit* ranks = nullptr;
  /// False: no VTK snapshots even when the job's output asks for them (the job service).
  bool snapshots = true;
  /// Set from a signal handler (SIGTERM, SIGINT): after the current step a checkpoint is
  /// written to output_dir and the run stops (RunInterrupted). Checked every step.
  const std::atomic<bool>* interrupt = nullptr;
  /// Log lines worth keeping (checkpoint written, snapshot written, resumed from, warnings);
  /// one call at a time.
  std::function<void(EventLevel, const std::string&)> on_event;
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

/// Stopped through RunControl::interrupt; `checkpoint_written` says whether `brisance resume`
/// can continue it (false without an output folder or when writing the checkpoint failed).
class RunInterrupted : public RunFailure {
 public:
  RunInterrupted(const std::string& reason, nlohmann::json result, bool checkpoint_written)
      : RunFailure(reason, std::move(result)), checkpoint_written_(checkpoint_written) {}
  bool checkpoint_written() const { return checkpoint_written_; }

 private:
  bool checkpoint_written_;
};

/// The validated job's "material" object (GPa, 1/µs) as the engine's SI Material.
Material material_from_job(const nlohmann::json& material);

/// Validates `job` (schemas/job.schema.json), fills defaults, builds the scene, runs it and
/// returns the result document (schemas/result.schema.json). Throws InputError for a bad job
/// (nothing is run), RunFailure when the run itself fails.
nlohmann::json run_job(const nlohmann::json& job, const RunControl& control = {});

/// Continues the run whose checkpoint is `dir`/checkpoint.bin (the job is inside it; the
/// results go to `dir`, whatever control.output_dir says) to the result the run would have
/// given without the stop: same state_hash, energies and history. InputError when there is no
/// usable checkpoint (missing, damaged, another format, or the scene rebuilt from the job
/// differs from the one checkpointed); RunFailure as run_job.
nlohmann::json resume_job(const std::filesystem::path& dir, RunControl control = {});
/// The same with the checkpoint already read (read_run_checkpoint), e.g. to look at its job first.
nlohmann::json resume_job(CheckpointContents checkpoint, const std::filesystem::path& dir,
                          RunControl control = {});
/// Reads `dir`/checkpoint.bin; InputError naming the file when it is missing or unusable.
CheckpointContents read_run_checkpoint(const std::filesystem::path& dir);

}  // namespace brisance
