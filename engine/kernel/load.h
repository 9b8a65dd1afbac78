#pragma once
// A load adds external forces (and torques) at a time t, and keeps the work it has done.
// Implementations live in engine/loads/.
#include "engine/common/exact_sum.h"
#include "engine/model/model.h"
#include "engine/model/renumbering.h"
#include "engine/kernel/state_io.h"
#include "engine/model/particle_store.h"

namespace brisance {

class Load {
 public:
  virtual ~Load() = default;
  /// Adds this load's forces at time t_s to the particles' force/torque accumulators.
  virtual void apply(double t_s, ParticleStore& p) = 0;
  /// Work done on the particles so far, J (trapezoidal in time over the applied forces).
  virtual double work_J() const = 0;
  /// The same work as an exact sum of its terms, which is what a load split over ranks adds
  /// up across them; a load that can be split (renumber) overrides it with its exact sum.
  virtual ExactSum work() const { return ExactSum(work_J()); }
  /// For a run split over ranks: the load, built on the whole scene, keeps the particles `r`
  /// maps, under their new indices, and acts on `m` from now on (whose owned range it loads).
  /// Called again whenever the local layout changes. Settings computed from the whole scene
  /// (areas, counts, impedances) stay as they were. Throws RunError for a load that cannot be
  /// split.
  virtual void renumber(const ParticleRenumbering& r, const Model& m);
  /// What apply() changes (work, last forces and positions, closed windows), for a checkpoint.
  /// What the constructor derives from the scene is not saved: a resumed run constructs the
  /// load on the same freshly built scene, then restores this.
  virtual void save_state(StateWriter& out) const = 0;
  virtual void restore_state(StateReader& in) = 0;
};

}  // namespace brisance
