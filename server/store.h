#pragma once
// The SQLite store: jobs and results. WAL mode, one writer connection (serialised by a mutex),
// a small pool of reader connections, busy_timeout on all, versioned migrations at open.
#include <condition_variable>
#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "server/job_record.h"
#include "server/result_columns.h"
#include "server/results_query.h"
#include "server/sqlite_db.h"

namespace brisance::server {

struct StoreOptions {
  std::string path;
  int busy_timeout_ms = 10000;
  int reader_connections = 4;
};

struct NewJob {
  std::string name;
  std::string spec_json;
  std::string spec_hash;
  std::string scene_kind;
  std::optional<std::int64_t> seed;
  std::optional<double> t_end_us;
  std::optional<std::string> idempotency_key;
};

struct InsertOutcome {
  enum class Kind { created, existing, key_conflict, queue_full } kind;
  std::int64_t id = 0;  ///< the new or the existing job (0 for queue_full)
};

enum class CancelOutcome { cancelled, requested, already_final, not_found };

struct RecoveryReport {
  int requeued = 0;
  int failed = 0;     ///< ran out of attempts
  int cancelled = 0;  ///< cancel had been requested before the crash
  /// Still running under the executor that outlives the service: to be followed again.
  std::vector<JobRecord> reattach;
  /// Running under an executor that outlives the service, but not the one this service uses:
  /// left alone (running them here would run them twice).
  int left_elsewhere = 0;
};

class Store {
 public:
  explicit Store(StoreOptions options);
  ~Store();

  /// The latest migration applied (PRAGMA user_version).
  int schema_version();
  static int latest_schema_version();

  /// Inserts a queued job unless `max_queued` jobs are already queued. With an idempotency key
  /// already used, returns that job (`existing`), or `key_conflict` if its spec hash differs.
  /// Count and insert happen in one write transaction.
  InsertOutcome insert_job(const NewJob& job, std::int64_t max_queued);

  std::optional<JobRecord> find_job(std::int64_t id);
  /// Jobs with id > after_id (ascending), optionally only in `state`.
  std::vector<JobRecord> list_jobs(std::optional<JobState> state, std::int64_t after_id, int limit);

  /// Atomically moves the oldest queued job to running under `executor` and counts the attempt.
  std::optional<JobRecord> claim_next(const std::string& executor = "thread");
  /// Records the executor's handle of a running job's run (e.g. the Slurm job id).
  void set_executor_ref(std::int64_t id, const std::string& ref);
  void save_progress(std::int64_t id, double progress, double simulated_us,
                     std::optional<double> eta_s, std::optional<double> particle_steps_per_s);
  /// Stores the result row and marks the job succeeded, in one transaction. Returns false (and
  /// stores nothing) if the job is not running any more (e.g. it already has a result).
  bool finish_succeeded(std::int64_t id, const nlohmann::json& result, double run_s);
  /// Marks a running job failed or cancelled; `partial` is what the run produced (may be null).
  void finish_unsuccessful(std::int64_t id, JobState state, const std::string& reason,
                           const nlohmann::json& partial, double run_s);
  /// A running job goes back to the queue without spending an attempt (graceful shutdown).
  void requeue_running(std::int64_t id);

  /// queued → cancelled at once; running → cancel_requested (the worker stops it).
  CancelOutcome request_cancel(std::int64_t id);

  /// At start-up, for jobs left `running` by a dead process:
  /// - those with a handle from `reattaching_executor` (one whose runs outlive the service, i.e.
  ///   Slurm) stay running and are returned in `reattach`; those with another executor's handle
  ///   stay as they are (`left_elsewhere`);
  /// - the rest are cancelled if cancel had been requested, else re-queued. A run in its own
  ///   process or on Slurm gets its attempt back (the service's death was not its doing); an
  ///   in-process ("thread") run does not, and after `max_attempts` such runs the job is failed.
  RecoveryReport recover_interrupted(int max_attempts, const std::string& reattaching_executor = "");

  std::map<std::string, std::int64_t> count_by_state();
  std::int64_t count_queued();
  struct Totals {
    double run_s = 0;
    double particle_steps = 0;
    std::int64_t results = 0;
  };
  Totals totals();

  /// The stored result document of a succeeded job, or the partial one of a failed/cancelled.
  std::optional<std::string> result_json(std::int64_t id);
  std::optional<std::string> partial_json(std::int64_t id);
  std::int64_t result_rows_for(std::int64_t id);

  /// Rows matching `q`: the queryable columns of each result (not the full document).
  nlohmann::json query_results(const ResultQuery& q);

 private:
  /// A reader connection borrowed from the pool for one query.
  class ReaderLease {
   public:
    ReaderLease(Store& store, std::unique_ptr<Connection> c) : store_(store), c_(std::move(c)) {}
    ~ReaderLease();
    ReaderLease(const ReaderLease&) = delete;
    ReaderLease& operator=(const ReaderLease&) = delete;
    Connection* operator->() { return c_.get(); }

   private:
    Store& store_;
    std::unique_ptr<Connection> c_;
  };
  ReaderLease reader();
  void migrate();

  StoreOptions options_;
  std::mutex write_mutex_;
  std::unique_ptr<Connection> writer_;
  std::mutex readers_mutex_;
  std::condition_variable readers_cv_;
  std::vector<std::unique_ptr<Connection>> idle_readers_;
  int open_readers_ = 0;
};

}  // namespace brisance::server
