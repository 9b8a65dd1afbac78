#include "server/service_app.h"

#include <chrono>
#include <csignal>
#include <cstdio>
#include <stdexcept>

#include <httplib.h>
#include <pthread.h>

namespace brisance::server {

ServiceApp::ServiceApp(ServeOptions options, EngineHooks engine)
    : options_(std::move(options)), engine_(std::move(engine)) {}

ServiceApp::~ServiceApp() { stop(); }

int ServiceApp::start() {
  lock_ = std::make_unique<InstanceLock>(options_.db_path);
  store_ = std::make_unique<Store>(StoreOptions{options_.db_path});
  recovery_ = store_->recover_interrupted(options_.max_attempts);

  WorkerOptions wo;
  wo.workers = options_.workers;
  wo.threads_per_job = options_.threads_per_job;
  wo.progress_save_interval_s = options_.progress_save_interval_s;
  workers_ = std::make_unique<WorkerPool>(*store_, engine_.run, wo);
  service_ = std::make_unique<JobService>(*store_, *workers_, engine_,
                                          ServiceLimits{options_.max_queue, options_.max_particles});

  http_ = std::make_unique<httplib::Server>();
  int n = options_.http_threads;
  http_->new_task_queue = [n] { return new httplib::ThreadPool(static_cast<std::size_t>(n)); };
  // Clients such as wrk keep connections open; httplib's default of 5 requests per connection
  // would spend most of the time reconnecting.
  http_->set_keep_alive_max_count(1000);
  // Without TCP_NODELAY, Nagle's algorithm and delayed ACKs hold each small response ~40 ms.
  http_->set_tcp_nodelay(true);
  // httplib's default socket options add SO_REUSEPORT, which lets a second server bind the same
  // port and silently take half the connections; keep only SO_REUSEADDR (quick restarts).
  http_->set_socket_options([](socket_t sock) {
    int yes = 1;
    setsockopt(sock, SOL_SOCKET, SO_REUSEADDR, reinterpret_cast<const void*>(&yes), sizeof(yes));
  });
  http_->set_keep_alive_timeout(2);
  http_->set_read_timeout(10);
  http_->set_write_timeout(10);
  HttpOptions ho{options_.token, options_.max_body_bytes};
  routes_ = register_routes(*http_, *service_, counters_, ho);

  if (options_.port == 0) {
    port_ = http_->bind_to_any_port(options_.host);
  } else {
    port_ = http_->bind_to_port(options_.host, options_.port) ? options_.port : -1;
  }
  if (port_ <= 0)
    throw std::runtime_error("cannot listen on " + options_.host + ":" +
                             std::to_string(options_.port));
  workers_->start();
  listener_ = std::thread([this] { http_->listen_after_bind(); });
  // stop() is a no-op on a server that has not entered its accept loop yet; wait for it.
  for (int i = 0; i < 5000 && !http_->is_running(); ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  return port_;
}

void ServiceApp::stop() {
  if (stopped_ || !http_) return;
  stopped_ = true;
  http_->stop();
  if (listener_.joinable()) listener_.join();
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
  if (r.requeued || r.failed || r.cancelled)
    std::fprintf(stderr,
                 "brisance serve: recovered interrupted jobs: %d re-queued, %d failed (out of "
                 "attempts), %d cancelled\n",
                 r.requeued, r.failed, r.cancelled);
  std::printf("brisance serve: listening on http://%s:%d (db %s, %d worker%s)\n",
              options.host.c_str(), port, options.db_path.c_str(), options.workers,
              options.workers == 1 ? "" : "s");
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
