#pragma once
// What the store knows about one job, and the job states.
#include <cstdint>
#include <optional>
#include <string>

namespace brisance::server {

enum class JobState { queued, running, succeeded, failed, cancelled };

const char* to_string(JobState s);
/// Parses "queued" … "cancelled"; nullopt for anything else.
std::optional<JobState> parse_job_state(const std::string& s);
inline bool is_final(JobState s) {
  return s == JobState::succeeded || s == JobState::failed || s == JobState::cancelled;
}

/// One row of `jobs` (without the stored result document).
struct JobRecord {
  std::int64_t id = 0;
  std::string name;
  std::string spec_json;  ///< the validated job, defaults filled
  std::string spec_hash;
  std::string scene_kind;
  std::optional<std::string> idempotency_key;
  JobState state = JobState::queued;
  int attempts = 0;
  bool cancel_requested = false;
  double progress = 0;  ///< 0–1
  double simulated_us = 0;
  std::optional<double> t_end_us;
  std::optional<double> eta_s;
  std::optional<double> particle_steps_per_s;
  std::optional<std::string> error;
  bool has_partial_result = false;
  double created_at_s = 0;  ///< Unix time, seconds
  std::optional<double> started_at_s;
  std::optional<double> finished_at_s;
  std::optional<double> run_s;
  /// The executor of the latest run ("thread", "local", "slurm") and its handle of that run
  /// (the Slurm job id), so a service started later knows what runs where.
  std::optional<std::string> executor;
  std::optional<std::string> executor_ref;
};

/// Unix time now, in seconds with sub-millisecond resolution.
double now_unix_s();
/// "2026-12-13T19:40:01.123Z"
std::string iso8601_utc(double unix_s);

}  // namespace brisance::server
