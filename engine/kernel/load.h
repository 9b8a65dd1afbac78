#pragma once
// A load adds external forces (and torques) at a time t, and keeps the work it has done.
// Implementations live in engine/loads/.
#include "engine/model/particle_store.h"

namespace brisance {

class Load {
 public:
  virtual ~Load() = default;
  /// Adds this load's forces at time t_s to the particles' force/torque accumulators.
  virtual void apply(double t_s, ParticleStore& p) = 0;
  /// Work done on the particles so far, J (trapezoidal in time over the applied forces).
  virtual double work_J() const = 0;
};

}  // namespace brisance
