#pragma once
// Shared by the service tests: a temporary directory, a real in-process server on an
// OS-assigned loopback port (stopped by a scope guard), the real httplib client, and a
// stand-in simulation whose length the job itself sets.
#include <chrono>
#include <csignal>
#include <filesystem>
#include <functional>
#include <memory>
#include <random>
#include <string>
#include <thread>

#include <gtest/gtest.h>
#include <httplib.h>
#include <nlohmann/json.hpp>

#include "server/engine_hooks.h"
#include "server/service_app.h"

namespace brisance::server::testing {

/// A client that still sends its body after the server answered and closed (a refused request)
/// gets EPIPE, not a signal that ends the whole test executable; the service does the same
/// (service_app.cpp), but the in-process servers here do not run its main.
inline const bool kSigpipeIgnored = (std::signal(SIGPIPE, SIG_IGN), true);

/// A fresh directory under the system temp dir, removed at scope exit.
class TempDir {
 public:
  TempDir() {
    std::random_device rd;
    path_ = std::filesystem::temp_directory_path() /
            ("brisance_server_test_" + std::to_string(rd()) + std::to_string(rd()));
    std::filesystem::create_directories(path_);
  }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  std::string file(const std::string& name) const { return (path_ / name).string(); }

 private:
  std::filesystem::path path_;
};

/// Stand-in for run_job: 20 progress steps of `run.t_end_us` milliseconds each, stopping at the
/// first step after cancel; the result's fit.alpha is 1 + seed/10 so queries can tell jobs apart.
inline nlohmann::json fake_run(const nlohmann::json& job, const RunControl& control) {
  double step_ms = job.at("run").at("t_end_us").get<double>();
  double t_end_us = step_ms;
  for (int i = 0; i < 20; ++i) {
    if (control.cancel && control.cancel->load())
      throw RunCancelled("cancelled at step " + std::to_string(i),
                         {{"status", "cancelled"}, {"error", "cancelled"}});
    std::this_thread::sleep_for(std::chrono::duration<double, std::milli>(step_ms));
    Progress p;
    p.fraction = (i + 1) / 20.0;
    p.t_end_us = t_end_us;
    p.simulated_us = t_end_us * p.fraction;
    p.eta_s = (19 - i) * step_ms / 1000;
    p.particle_steps_per_s = 1e6;
    if (control.on_progress) control.on_progress(p);
  }
  double seed = job.value("seed", 1.0);
  return {{"fragments",
           {{"count", 3},
            {"largest_mass_fraction", 0.5},
            {"n_s", {{1, 10}, {2, 4}, {4, 1}}},
            {"mpf", {{0.1, 0.2}, {0.2, 0.6}, {0.4, 1.0}}}}},
          {"fit",
           {{"selected", "eq3_1"}, {"alpha", 1 + seed / 10}, {"alpha_err", 0.05},
            {"beta", 0.5}, {"beta_err", 0.1}, {"r2", 0.99}}},
          {"timing", {{"wall_s", 20 * step_ms / 1000}, {"steps", 100}, {"particle_steps_per_s", 1e6}}}};
}

/// The real engine's validation, hashing, fits and plots, with the simulation replaced.
inline EngineHooks fake_engine() {
  EngineHooks h = engine_hooks();
  h.run = fake_run;
  return h;
}

/// A valid job for the real schema; `step_ms` sets the stand-in's run length (20 steps).
inline nlohmann::json small_job(int seed = 1, double step_ms = 1) {
  return {{"name", "service test " + std::to_string(seed)},
          {"seed", seed},
          {"scene", {{"kind", "box"}, {"size_mm", {1.0, 1.0, 1.0}}, {"particle_diameter_mm", 0.1},
                     {"packing", "fcc"}}},
          {"load", {{"kind", "expansion"}}},
          {"run", {{"t_end_us", step_ms}}}};
}

/// A real server on 127.0.0.1 with an OS-assigned port; stopped when it leaves scope.
class TestServer {
 public:
  explicit TestServer(const std::string& db_path, EngineHooks hooks = fake_engine(),
                      std::function<void(ServeOptions&)> tweak = {}) {
    ServeOptions o;
    o.db_path = db_path;
    o.port = 0;
    o.workers = 1;
    o.shutdown_grace_s = 0;
    o.progress_save_interval_s = 0.05;
    o.executor.kind = "thread";  // the stand-in run function runs in this process
    if (tweak) tweak(o);
    app_ = std::make_unique<ServiceApp>(o, std::move(hooks));
    port_ = app_->start();
  }
  ~TestServer() { app_->stop(); }
  int port() const { return port_; }
  ServiceApp& app() { return *app_; }
  std::unique_ptr<httplib::Client> client() const {
    auto c = std::make_unique<httplib::Client>("127.0.0.1", port_);
    c->set_read_timeout(30);
    c->set_write_timeout(30);
    c->set_connection_timeout(5);
    return c;
  }

 private:
  std::unique_ptr<ServiceApp> app_;
  int port_ = 0;
};

/// Polls `cond` every 20 ms for at most `timeout`; true when it held.
inline bool eventually(const std::function<bool()>& cond,
                       std::chrono::milliseconds timeout = std::chrono::seconds(30)) {
  auto end = std::chrono::steady_clock::now() + timeout;
  while (std::chrono::steady_clock::now() < end) {
    if (cond()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return cond();
}

/// GET a JSON document; fails the test (and returns null) on a transport error.
inline nlohmann::json get_json(httplib::Client& c, const std::string& path, int* status = nullptr) {
  auto res = c.Get(path.c_str());
  EXPECT_TRUE(res) << "GET " << path << ": " << httplib::to_string(res.error());
  if (!res) return nullptr;
  if (status) *status = res->status;
  return nlohmann::json::parse(res->body, nullptr, false);
}

inline std::string job_state(httplib::Client& c, std::int64_t id) {
  auto j = get_json(c, "/v1/jobs/" + std::to_string(id));
  return j.is_object() && j.contains("state") ? j["state"].get<std::string>() : "";
}

}  // namespace brisance::server::testing
