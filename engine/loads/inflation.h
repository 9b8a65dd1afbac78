#pragma once
// Inflation (seed Paper II Fig. 4a–b): every particle is pushed radially away from the cylinder
// axis by a body force growing linearly in time, F = m · rate · (t − t_start) · r̂, r̂ the unit
// vector from the axis (parallel to z through (axis_x, axis_y)) to the particle's current
// position. It maximizes tension and avoids crushing. Work is integrated per particle with the
// trapezoidal rule; cost O(particles) per step.
#include <cstdint>
#include <vector>

#include "engine/kernel/load.h"
#include "engine/loads/work_meter.h"

namespace brisance {

struct InflationSettings {
  double axis_x_m = 0, axis_y_m = 0;
  double rate_m_per_s3 = 1e9;  ///< force per unit mass grows by this much per second, N/(kg·s)
  double t_start_s = 0;
};

class Inflation : public Load {
 public:
  /// Loads every particle off the axis. Throws InputError for a non-finite or negative rate.
  Inflation(const ParticleStore& p, const InflationSettings& s);
  void apply(double t_s, ParticleStore& p) override;
  double work_J() const override { return work_.work_J(); }
  ExactSum work() const override { return work_.work(); }
  void renumber(const ParticleRenumbering& r, const Model&) override {
    const std::vector<std::size_t> kept = r.apply(particles_);
    keep_entries(mass_kg_, kept);
    work_.keep(kept);
  }
  void save_state(StateWriter& out) const override { work_.save_state(out); }
  void restore_state(StateReader& in) override { work_.restore_state(in); }

 private:
  InflationSettings s_;
  std::vector<std::uint32_t> particles_;
  std::vector<double> mass_kg_;
  WorkMeter work_;
};

}  // namespace brisance
