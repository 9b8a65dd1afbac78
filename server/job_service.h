#pragma once
// The rules of the job service, independent of HTTP: what a valid submission is, the queue
// bound, idempotency, cancellation, which documents a job in which state can give. Routes call
// these and only translate to and from HTTP. Errors are ApiError (status + JSON body).
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "server/engine_hooks.h"
#include "server/store.h"
#include "server/worker_pool.h"

namespace brisance::server {

struct ServiceLimits {
  std::int64_t max_queue = 1000;  ///< queued jobs; beyond it POST /jobs answers 503
  /// Scenes estimated above this many particles are refused at submission (0: no limit
  /// beyond the job's own limits.max_particles).
  std::uint64_t max_particles = 0;
  /// The per-job budget, checked at submission against engine/api/work_estimate.h (0: none).
  double max_particle_steps = 0;  ///< particles × time steps × replicas
  double max_job_memory_bytes = 0;  ///< peak of one replica
  int max_replicas = 0;
  int max_list_limit = 1000;
};

struct Submission {
  JobRecord job;
  bool created = false;  ///< false: an Idempotency-Key returned an existing job
};

/// A job and, while it runs here, its live progress.
struct JobStatus {
  JobRecord job;
  std::optional<LiveProgress> live;
};

class JobService {
 public:
  JobService(Store& store, WorkerPool& workers, EngineHooks engine, ServiceLimits limits);

  /// Parses and validates `body`, stores the job queued. 400 malformed/invalid, 409 key reused
  /// for a different job, 503 queue full.
  Submission submit(const std::string& body, const std::optional<std::string>& idempotency_key);
  JobStatus status(std::int64_t id);  ///< 404 when unknown
  std::vector<JobRecord> list(const std::optional<std::string>& state, std::int64_t after_id,
                              int limit);
  /// DELETE: queued → cancelled now; running → asked to stop. Returns the job afterwards.
  /// 409 when it has already finished.
  JobRecord cancel(std::int64_t id);

  /// The result document (404 unknown; 409 not succeeded, with the state and error).
  nlohmann::json result(std::int64_t id);
  std::string fsd_csv(std::int64_t id);
  std::string mpf_csv(std::int64_t id);
  std::string plot_svg(std::int64_t id);

  nlohmann::json query_results(const std::multimap<std::string, std::string>& params);
  /// Prometheus text exposition for /metrics.
  std::string metrics_text();
  /// 200 when the store answers; throws otherwise.
  nlohmann::json health();

 private:
  /// 400 when the job is beyond the per-job budget in ServiceLimits.
  void check_budget(const nlohmann::json& job);

  Store& store_;
  WorkerPool& workers_;
  EngineHooks engine_;
  ServiceLimits limits_;
};

}  // namespace brisance::server
