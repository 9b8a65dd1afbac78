#pragma once
// The spool: one folder per job, SPOOL/job-<id>/, shared by the service and the job's process
// (for Slurm, a file system both the service and the compute nodes see). It holds
//   spec.json      the validated job, as stored
//   stdout.txt, stderr.txt   the run's output, appended to by every attempt
//   lock           flock'ed by the running child (held past a service crash)
//   run.sh         Slurm only: the generated job script
//   run/           `brisance run --out`: result.json (the result, or a partial one on failure),
//                  progress.json (engine/api/run_files.h) and the run's other files
//                  (checkpoint, log, history), which a re-queued job's next run continues from
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

namespace brisance::server {

class JobSpool {
 public:
  /// Creates `root` if needed; throws std::runtime_error naming it when that fails.
  explicit JobSpool(std::filesystem::path root);

  const std::filesystem::path& root() const { return root_; }
  std::filesystem::path job_dir(std::int64_t id) const;
  /// The run's --out folder, job_dir/run.
  std::filesystem::path run_dir(std::int64_t id) const;
  /// Creates the job's folder and writes spec.json (atomically); returns the folder. A folder
  /// that held another spec loses its run folder first (nothing of it is resumed).
  std::filesystem::path prepare(std::int64_t id, const std::string& spec_json) const;

  /// result.json of the job's folder when it is a succeeded run of exactly this job
  /// (provenance.job_hash == spec_hash): a run that finished while no service watched it.
  std::optional<nlohmann::json> finished_result(std::int64_t id, const std::string& spec_hash) const;
  /// result.json parsed, whatever its status; nullopt when missing or unreadable.
  std::optional<nlohmann::json> result(std::int64_t id) const;
  /// Removes a result.json an earlier attempt left (a stale partial one).
  void forget_result(std::int64_t id) const;
  /// The most telling line of the run's stderr (the last error line, else the last line).
  std::string stderr_reason(std::int64_t id) const;
  /// Appends a separator naming the attempt to stdout.txt and stderr.txt.
  void mark_attempt(std::int64_t id, int attempt, const std::string& what) const;

  void remove(std::int64_t id) const;

 private:
  std::filesystem::path root_;
};

/// The last error line of `text` ("error: …", "run failed: …", "internal error: …",
/// "terminate called …", "slurmstepd: error: …"), else its last non-empty line; at most 400
/// characters.
std::string telling_line(const std::string& text);

/// An exclusive flock on DIR/lock. The local executor takes it before starting a child and
/// hands the descriptor to the child, so a child left over from a crashed service keeps its
/// folder until it has exited (e.g. after writing its checkpoint).
class SpoolLock {
 public:
  explicit SpoolLock(const std::filesystem::path& dir);
  ~SpoolLock();
  SpoolLock(const SpoolLock&) = delete;
  SpoolLock& operator=(const SpoolLock&) = delete;
  /// Tries for at most `seconds`; true once held.
  bool acquire(double seconds);
  int fd() const { return fd_; }

 private:
  int fd_ = -1;
};

}  // namespace brisance::server
