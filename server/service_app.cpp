#include "server/service_app.h"

#include <algorithm>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <stdexcept>

#include <pthread.h>
#include <unistd.h>

#include "engine/common/error.h"

namespace brisance::server {

ServiceApp::ServiceApp(ServeOptions options, EngineHooks engine)
    : options_(std::move(options)), engine_(std::move(engine)) {}

ServiceApp::~ServiceApp() { stop(); }

int ServiceApp::start() {
  lock_ = std::make_unique<InstanceLock>(options_.db_path);
  store_ = std::make_unique<Store>(StoreOptions{options_.db_path});
  ExecutorOptions eo = options_.executor;
  eo.stop_grace_s = options_.shutdown_grace_s;
  executor_ = make_executor(eo, options_.db_path, engine_.run);
  recovery_ = store_->recover_interrupted(options_.max_attempts,
                                          executor_->reattaches() ? executor_->name() : "");

  WorkerOptions wo;
  wo.workers = options_.workers;
  wo.threads_per_job = options_.threads_per_job;
  wo.concurrent_replicas = options_.concurrent_replicas;
  wo.progress_save_interval_s = options_.progress_save_interval_s;
  workers_ = std::make_unique<WorkerPool>(*store_, *executor_, wo);
  ServiceLimits limits;
  limits.max_queue = options_.max_queue;
  limits.max_particles = options_.max_particles;
  limits.max_particle_steps = options_.max_particle_steps;
  limits.max_replicas = options_.max_replicas;
  limits.max_job_memory_bytes = options_.max_job_memory_bytes;
  if (limits.max_job_memory_bytes <= 0) {
    const long pages = sysconf(_SC_PHYS_PAGES), page = sysconf(_SC_PAGE_SIZE);
    if (pages > 0 && page > 0)
      limits.max_job_memory_bytes =
          0.8 * static_cast<double>(pages) * static_cast<double>(page) /
          // Slurm jobs run on other machines: --workers there is how many are handed over.
          (options_.executor.kind == "slurm" ? 1 : std::max(1, options_.workers));
  }
  service_ = std::make_unique<JobService>(*store_, *workers_, engine_, limits);

  fit_runner_ = std::make_unique<FitRunner>(options_.fits);
  fit_service_ = std::make_unique<FitService>(engine_, *fit_runner_);

  http_ = std::make_unique<HttpServer>(
      options_.http, make_request_handler(router_, HttpOptions{options_.token}),
      [](int status, const std::string& code, const std::string& message) {
        return error_response(status, code, message);
      },
      [this](int status) { counters_.count(status); });
  register_routes(router_, *service_, *fit_service_, counters_, &http_->stats());
  port_ = http_->bind(options_.host, options_.port);
  if (!http_->bound_to_loopback() && !options_.token && !options_.allow_public_without_token)
    throw InputError("--host",
                     options_.host + " is reachable from other machines and no token is set, so "
                     "anyone who can reach port " + std::to_string(port_) +
                     " could submit jobs; set a token (--token-file FILE or BRISANCE_TOKEN), "
                     "listen on 127.0.0.1, or pass --allow-no-token (e.g. behind a proxy that "
                     "authenticates)");
  workers_->start(recovery_.reattach);
  http_->start();
  return port_;
}

void ServiceApp::stop() {
  if (stopped_ || !http_) return;
  stopped_ = true;
  // Fits first: their requests then answer at once and the HTTP drain below stays short.
  if (fit_runner_) fit_runner_->stop();
  http_->stop(0.3);
  if (workers_) workers_->shutdown(options_.shutdown_grace_s);
}

int run_service(const ServeOptions& options) {
  // Block the stop signals before any thread starts, so every thread inherits the mask and the
  // main thread alone receives them through sigwait (no async-signal-safety concerns).
  sigset_t stop_signals;
  sigemptyset(&stop_signals);
  sigaddset(&stop_signals, SIGTERM);
  sigaddset(&stop_signals, SIGINT);
  pthread_sigmask(SIG_BLOCK, &stop_signals, nullptr);
  std::signal(SIGPIPE, SIG_IGN);

  ServiceApp app(options, engine_hooks());
  int port = app.start();
  const RecoveryReport& r = app.recovery();
  if (r.requeued || r.failed || r.cancelled || !r.reattach.empty())
    std::fprintf(stderr,
                 "brisance serve: recovered interrupted jobs: %d re-queued, %d failed (out of "
                 "attempts), %d cancelled, %zu followed again\n",
                 r.requeued, r.failed, r.cancelled, r.reattach.size());
  if (r.left_elsewhere)
    std::fprintf(stderr,
                 "brisance serve: %d job(s) still run under another executor (Slurm); left alone: "
                 "start the service with that executor to follow them\n",
                 r.left_elsewhere);
  std::printf("brisance serve: listening on http://%s:%d (db %s, %d worker%s, executor %s)\n",
              options.host.c_str(), port, options.db_path.c_str(), options.workers,
              options.workers == 1 ? "" : "s", options.executor.kind.c_str());
  std::fflush(stdout);

  int sig = 0;
  sigwait(&stop_signals, &sig);
  std::fprintf(stderr, "brisance serve: %s received; stopping (running jobs get %.0f s)\n",
               sig == SIGTERM ? "SIGTERM" : "SIGINT", options.shutdown_grace_s);
  app.stop();
  std::fprintf(stderr, "brisance serve: stopped\n");
  return 0;
}

}  // namespace brisance::server
