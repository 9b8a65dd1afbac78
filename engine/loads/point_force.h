#pragma once
// Constant (or ramped) forces on chosen particles; the work they do is integrated with the
// trapezoidal rule over the particles' displacements, matching the leapfrog's force timing.
#include <cstdint>
#include <functional>
#include <vector>

#include "engine/kernel/load.h"

namespace brisance {

class PointForces : public Load {
 public:
  /// `force_N(t_s, k)` gives the force on particles[k] at time t.
  PointForces(std::vector<std::uint32_t> particles, std::function<Vec3(double, std::size_t)> force_N);
  void apply(double t_s, ParticleStore& p) override;
  double work_J() const override { return work_J_; }
  void save_state(StateWriter& out) const override;
  void restore_state(StateReader& in) override;

 private:
  std::vector<std::uint32_t> particles_;
  std::function<Vec3(double, std::size_t)> force_N_;
  std::vector<Vec3> last_force_, last_position_;
  bool first_ = true;
  double work_J_ = 0;
};

}  // namespace brisance
