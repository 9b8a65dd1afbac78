#pragma once
// Progress and cancellation of the work before a run starts (scene building: packing, beams,
// sort, stable time step), which takes minutes for the largest scenes. Each stage calls poll()
// between pieces of its work, from the thread that started the build and never from inside a
// parallel region, so the observer needs no locking. poll() throws Cancelled as soon as the cancel
// flag is set, and passes (stage, done fraction) on to the observer at most once per interval.
#include <atomic>
#include <chrono>
#include <functional>
#include <stdexcept>
#include <string>

namespace brisance {

/// A stage stopped because its monitor's cancel flag was set.
class Cancelled : public std::runtime_error {
 public:
  explicit Cancelled(const std::string& stage) : std::runtime_error("cancelled during " + stage) {}
};

class StageMonitor {
 public:
  using Observer = std::function<void(const char* stage, double fraction)>;

  /// A monitor that never cancels and reports nothing.
  StageMonitor() = default;
  StageMonitor(const std::atomic<bool>* cancel, Observer observer, double interval_s = 1.0)
      : cancel_(cancel), observer_(std::move(observer)), interval_s_(interval_s) {}

  /// `fraction` in [0, 1]: how much of `stage` is done. Throws Cancelled when asked to stop.
  void poll(const char* stage, double fraction) const {
    if (cancel_ && cancel_->load(std::memory_order_relaxed)) throw Cancelled(stage);
    if (!observer_) return;
    const auto now = std::chrono::steady_clock::now();
    if (reported_ && std::chrono::duration<double>(now - last_).count() < interval_s_) return;
    reported_ = true;
    last_ = now;
    observer_(stage, fraction);
  }

 private:
  const std::atomic<bool>* cancel_ = nullptr;
  Observer observer_;
  double interval_s_ = 1.0;
  mutable bool reported_ = false;
  mutable std::chrono::steady_clock::time_point last_{};
};

/// Seconds since construction (stage timings in results).
class Stopwatch {
 public:
  double seconds() const {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0_).count();
  }
  /// Seconds since construction or the last lap, and restarts.
  double lap() {
    const auto now = std::chrono::steady_clock::now();
    const double s = std::chrono::duration<double>(now - t0_).count();
    t0_ = now;
    return s;
  }

 private:
  std::chrono::steady_clock::time_point t0_ = std::chrono::steady_clock::now();
};

}  // namespace brisance
