#pragma once
// Which steps something happens at, when it was asked for in simulated time: the step nearest
// each time (the run's steps are at k·dt), so a snapshot asked for at 5 µs is taken within half
// a step of 5 µs, whatever dt is.
#include <algorithm>
#include <cmath>
#include <cstdint>

namespace brisance {

/// The step whose time is nearest t_s.
inline std::uint64_t step_at(double t_s, double dt_s) {
  return static_cast<std::uint64_t>(std::llround(t_s / dt_s));
}

/// Steps nearest k·every (k = 0, 1, ...) up to `last`, and `last` itself when asked.
class EverySchedule {
 public:
  EverySchedule() = default;
  EverySchedule(double every_s, double dt_s, std::uint64_t last, bool include_last)
      : every_s_(every_s), dt_s_(dt_s), last_(last), include_last_(include_last) {}
  bool enabled() const { return every_s_ > 0; }
  /// True if `step` is one of the steps; call with non-decreasing steps.
  bool due(std::uint64_t step) {
    if (!enabled()) return false;
    if (include_last_ && step == last_) return true;
    while (step_at(k_ * every_s_, dt_s_) < step) ++k_;
    return step_at(k_ * every_s_, dt_s_) == step;
  }
  /// Continue after a checkpoint taken at `step`.
  void resume_after(std::uint64_t step) {
    if (!enabled()) return;
    k_ = static_cast<std::uint64_t>(std::max(0.0, std::floor(step * dt_s_ / every_s_) - 1));
    while (step_at(k_ * every_s_, dt_s_) <= step) ++k_;
  }

 private:
  double every_s_ = 0, dt_s_ = 1;
  std::uint64_t last_ = 0;
  bool include_last_ = false;
  std::uint64_t k_ = 0;
};

}  // namespace brisance
