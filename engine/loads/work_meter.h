#pragma once
// Work of a set of per-particle forces, integrated with the trapezoidal rule over each
// particle's displacement: W += ½(F_n + F_{n−1})·(x_n − x_{n−1}). With the kick–drift–kick
// leapfrog this is the discrete work that closes the energy balance (as in PointForces).
// The terms are added exactly (ExactSum), so the work of a load split over ranks is the same
// number whichever rank holds which slot.
#include <cstddef>
#include <vector>

#include "engine/common/exact_sum.h"
#include "engine/common/vec3.h"
#include "engine/model/renumbering.h"
#include "engine/kernel/state_io.h"

namespace brisance {

class WorkMeter {
 public:
  explicit WorkMeter(std::size_t slots = 0) { resize(slots); }
  void resize(std::size_t slots) {
    last_force_.assign(slots, Vec3{});
    last_position_.assign(slots, Vec3{});
    seen_.assign(slots, 0);
  }
  /// Records force f at position x for slot k (one call per slot per step, fixed order).
  void record(std::size_t k, Vec3 f, Vec3 x) {
    if (seen_[k]) work_.add(dot(0.5 * (f + last_force_[k]), x - last_position_[k]));
    last_force_[k] = f;
    last_position_[k] = x;
    seen_[k] = 1;
  }
  double work_J() const { return work_.value(); }
  const ExactSum& work() const { return work_; }
  /// Keeps the slots at `kept` (see ParticleRenumbering::apply), with their history.
  void keep(const std::vector<std::size_t>& kept) {
    keep_entries(last_force_, kept);
    keep_entries(last_position_, kept);
    keep_entries(seen_, kept);
  }
  void save_state(StateWriter& out) const {
    out.put(last_force_);
    out.put(last_position_);
    out.put(seen_);
    out.put(work_);
  }
  void restore_state(StateReader& in) {
    in.get(last_force_);
    in.get(last_position_);
    in.get(seen_);
    in.get(work_);
  }

 private:
  std::vector<Vec3> last_force_, last_position_;
  std::vector<unsigned char> seen_;
  ExactSum work_;
};

}  // namespace brisance
