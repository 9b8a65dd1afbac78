#pragma once
// Runs a fit (POST /v1/fits) in a forked child process, so that it can be given a wall-time and
// a memory limit and be stopped at once: a fit is CPU-bound library code without cancellation
// points, and a thread running it could neither be interrupted nor keep SIGTERM waiting less
// than the whole fit. The child shares nothing writable with the service; it sends its JSON
// answer (or its error) through a pipe and exits.
#include <atomic>
#include <functional>
#include <mutex>
#include <set>
#include <string>

#include <nlohmann/json.hpp>
#include <sys/types.h>

namespace brisance::server {

struct FitLimits {
  int max_concurrent = 2;           ///< fits running at once; more get 503 + Retry-After
  double timeout_s = 10;            ///< wall seconds per fit; beyond it the child is killed (422)
  std::size_t memory_bytes = 512u << 20;  ///< address space a fit may add (RLIMIT_AS)
  std::size_t max_rows = 5000;      ///< rows of a sieving table or an n(s) table (400 beyond)
};

class FitRunner {
 public:
  explicit FitRunner(FitLimits limits) : limits_(limits) {}
  ~FitRunner() { stop(); }
  FitRunner(const FitRunner&) = delete;
  FitRunner& operator=(const FitRunner&) = delete;

  /// Runs `fit` in a child and returns its document. An InputError in the child is thrown here
  /// as InputError (same pointer and message); an ApiError as that ApiError. Throws
  /// ApiError 503 (all slots busy, or stopping), 422 (over the time or memory limit) or 500.
  nlohmann::json run(const std::function<nlohmann::json()>& fit);

  /// Kills every running fit (their requests answer 503) and refuses new ones.
  void stop();

  const FitLimits& limits() const { return limits_; }

 private:
  FitLimits limits_;
  std::mutex mutex_;
  std::set<pid_t> children_;
  bool stopping_ = false;
};

}  // namespace brisance::server
