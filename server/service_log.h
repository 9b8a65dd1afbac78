#pragma once
// The service's log lines (stderr, one line each, "brisance serve: ..."; the journal under
// systemd) and the steady clock its workers and executors time things with.
#include <chrono>
#include <cstdio>
#include <string>

namespace brisance::server {

using SteadyClock = std::chrono::steady_clock;

inline double seconds_since(SteadyClock::time_point t0) {
  return std::chrono::duration<double>(SteadyClock::now() - t0).count();
}

inline void log_line(const std::string& s) { std::fprintf(stderr, "brisance serve: %s\n", s.c_str()); }

}  // namespace brisance::server
