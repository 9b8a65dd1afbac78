#pragma once
// Shared by the hostile-client tests (label `hostile`): a real `brisance serve` process, raw
// clients, timed requests, and a line per measured value ("[ measure ] ...") so a run shows the
// numbers behind each limit, also when it is pointed at an older binary.
#include <chrono>
#include <cstdio>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "raw_client.h"
#include "server_process.h"
#include "server_test_support.h"

namespace brisance::server::testing {

inline void measure(const std::string& what, double value, const std::string& unit) {
  std::printf("[ measure  ] %s = %.4g %s\n", what.c_str(), value, unit.c_str());
  std::fflush(stdout);
}

using SteadyClock = std::chrono::steady_clock;
inline double seconds_since(SteadyClock::time_point t0) {
  return std::chrono::duration<double>(SteadyClock::now() - t0).count();
}

struct TimedResponse {
  int status = 0;  ///< 0: no answer in time
  double seconds = 0;
  RawResponse response;
};

/// One request on a fresh connection (Connection: close), answered within `timeout_s`.
inline TimedResponse timed_request(int port, const std::string& method, const std::string& target,
                                   const std::string& headers = "", const std::string& body = "",
                                   double timeout_s = 5) {
  TimedResponse t;
  const auto t0 = SteadyClock::now();
  RawClient c(port);
  if (c.connected() &&
      c.send(raw_request(method, target, headers + "Connection: close\r\n", body), timeout_s)) {
    if (auto r = c.read_response(timeout_s, method != "HEAD")) {
      t.status = r->status;
      t.response = std::move(*r);
    }
  }
  t.seconds = seconds_since(t0);
  return t;
}

/// A client that sends a request line and then one header byte every `interval_ms`, never
/// finishing its headers, until stopped (or the server closes on it).
class Trickler {
 public:
  Trickler(int port, int interval_ms, const std::string& auth_header = "")
      : client_(port), thread_([this, interval_ms, auth_header] {
          if (!client_.send("GET /healthz HTTP/1.1\r\nHost: x\r\n" + auth_header + "X-Slow: ", 1))
            return;
          while (!stop_) {
            if (!client_.send("a", 1)) {
              closed_ = true;
              return;
            }
            for (int waited = 0; waited < interval_ms && !stop_; waited += 10)
              std::this_thread::sleep_for(std::chrono::milliseconds(10));
          }
        }) {}
  ~Trickler() {
    stop_ = true;
    thread_.join();
  }
  bool closed_by_server() {
    return closed_ || (client_.readable() && client_.wait_closed(0.1));
  }
  RawClient& client() { return client_; }

 private:
  RawClient client_;
  std::atomic<bool> stop_{false};
  std::atomic<bool> closed_{false};
  std::thread thread_;
};

inline std::string auth(const std::string& token) {
  return "Authorization: Bearer " + token + "\r\n";
}

/// A job for the real engine: a box of `size_mm` with 0.1 mm particles, running `t_end_us`.
inline nlohmann::json real_job(double size_mm, double t_end_us, int seed = 1) {
  return {{"name", "hostile " + std::to_string(seed)},
          {"seed", seed},
          {"scene", {{"kind", "box"}, {"size_mm", {size_mm, size_mm, size_mm}},
                     {"particle_diameter_mm", 0.1}, {"packing", "fcc"}}},
          {"load", {{"kind", "expansion"}}},
          {"run", {{"t_end_us", t_end_us}}}};
}

}  // namespace brisance::server::testing
