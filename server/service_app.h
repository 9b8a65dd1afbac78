#pragma once
// The assembled service: store, workers, rules and the HTTP listener, with a start/stop life
// cycle that tests drive in-process and `brisance serve` drives from signals.
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "server/engine_hooks.h"
#include "server/fit_runner.h"
#include "server/fit_service.h"
#include "server/http/http_server.h"
#include "server/http/router.h"
#include "server/executors/make_executor.h"
#include "server/instance_lock.h"
#include "server/job_service.h"
#include "server/routes.h"
#include "server/store.h"
#include "server/worker_pool.h"

namespace brisance::server {

struct ServeOptions {
  std::string db_path;
  std::string host = "127.0.0.1";
  int port = 8080;                 ///< 0: let the OS pick (see ServiceApp::port)
  int workers = 1;
  int threads_per_job = 0;
  bool concurrent_replicas = false;  ///< RunControl::concurrent_replicas for every job
  std::int64_t max_queue = 1000;
  std::uint64_t max_particles = 5'000'000;  ///< per job, estimated at submission; 0: no cap
  /// The per-job budget, estimated at submission (engine/api/work_estimate.h); 0: no cap.
  double max_particle_steps = 1e12;  ///< particles × time steps × replicas
  /// Peak memory of one job; 0: 80 % of physical RAM shared by the workers.
  double max_job_memory_bytes = 0;
  int max_replicas = 32;
  std::optional<std::string> token;
  /// Serve on a non-loopback address without a token (otherwise start() refuses).
  bool allow_public_without_token = false;
  HttpLimits http;                 ///< body, header, timeout, connection and thread limits
  FitLimits fits;                  ///< POST /v1/fits: rows, time, memory, concurrency
  double shutdown_grace_s = 10;    ///< SIGTERM: how long running jobs may take to finish
  int max_attempts = 3;            ///< runs interrupted by a dying process before "failed"
  double progress_save_interval_s = 1.0;
  /// Where jobs run: `local` child processes by default (make_executor.h).
  ExecutorOptions executor;
};

class ServiceApp {
 public:
  ServiceApp(ServeOptions options, EngineHooks engine);
  ~ServiceApp();
  ServiceApp(const ServiceApp&) = delete;
  ServiceApp& operator=(const ServiceApp&) = delete;

  /// Locks the database against a second service, opens the store (migrating it), re-queues
  /// interrupted jobs, binds, starts the workers and the listener. Returns the bound port.
  /// Throws StoreError, InputError("--host") for a public address without a token, or
  /// std::runtime_error when it cannot listen.
  int start();
  /// Stops accepting requests (closing every connection within about 0.3 s), stops running
  /// fits, lets running jobs finish for the grace period, re-queues the rest. Idempotent.
  void stop();

  int port() const { return port_; }
  const std::vector<RouteSpec>& routes() const { return router_.routes(); }
  const RecoveryReport& recovery() const { return recovery_; }
  Store& store() { return *store_; }

 private:
  ServeOptions options_;
  EngineHooks engine_;
  std::unique_ptr<InstanceLock> lock_;
  std::unique_ptr<Store> store_;
  std::unique_ptr<Executor> executor_;
  std::unique_ptr<WorkerPool> workers_;
  std::unique_ptr<JobService> service_;
  std::unique_ptr<FitRunner> fit_runner_;
  std::unique_ptr<FitService> fit_service_;
  Router router_;
  HttpCounters counters_;
  std::unique_ptr<HttpServer> http_;
  RecoveryReport recovery_;
  int port_ = -1;
  bool stopped_ = false;
};

/// `brisance serve`: runs until SIGTERM or SIGINT, then stops as ServiceApp::stop does.
/// Prints "listening on http://HOST:PORT" on stdout once requests are accepted. Returns 0.
int run_service(const ServeOptions& options);

}  // namespace brisance::server
