#pragma once
// The files of a run's output folder, by name, and the housekeeping around them.
//   result.json     the result document (written by the caller when the run ends)
//   log.txt         the run log (the CLI: command line, build, host, progress, events)
//   history.csv     the time series (engine/io/history.h)
//   fragments.csv   every fragment at the end (engine/api/fragment_table.h)
//   progress.json   the latest progress report, rewritten atomically (below)
//   checkpoint.bin  the state to resume from (engine/io/checkpoint.h); present only while the
//                   run is unfinished
//   snapshots.pvd, vtk/step_<n>.vtp   VTK snapshots (engine/io/vtk_writer.h)
#include <cstddef>
#include <filesystem>
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "engine/api/run_job.h"

namespace brisance::run_files {

inline constexpr const char* kResult = "result.json";
inline constexpr const char* kLog = "log.txt";
inline constexpr const char* kHistory = "history.csv";
inline constexpr const char* kFragments = "fragments.csv";
inline constexpr const char* kProgress = "progress.json";
inline constexpr const char* kCheckpoint = "checkpoint.bin";
inline constexpr const char* kPvd = "snapshots.pvd";
inline constexpr const char* kVtkDir = "vtk";

/// Removes what an earlier run left in `dir` (the files above except log.txt, which its writer
/// truncates, and vtk/step_*.vtp), so a new run's folder holds only its own files. Touches
/// nothing else. Returns the number of files removed.
std::size_t clear_outputs(const std::filesystem::path& dir);

/// progress.json: {"status": "running" | "completed" | "failed" | "interrupted" | "cancelled",
/// "updated_utc", "pid", "replica", "replicas", "step", "simulated_us", "t_end_us", "fraction",
/// "broken_beams", "particle_steps_per_s", "eta_s", "wall_s", "checkpoint": {"step", "t_us",
/// "written_utc"} or null}. Written atomically without fsync (a reader sees the old report or
/// the new one; a crash may lose the last second's).
void write_progress(const std::filesystem::path& dir, const nlohmann::json& progress);

/// The progress last written to `dir` (for a watcher outside the run's process: the job
/// service's executors), or nullopt when there is none yet or it cannot be read.
std::optional<Progress> read_progress(const std::filesystem::path& dir);

/// The result `dir` holds when it is the finished, succeeded run of the job with `job_hash`
/// (so `run --resume` and a resumed sweep need not run it again); nullopt otherwise.
std::optional<nlohmann::json> finished_result(const std::filesystem::path& dir, const std::string& job_hash);

}  // namespace brisance::run_files
