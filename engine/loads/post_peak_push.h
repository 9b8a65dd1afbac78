#pragma once
// The post-peak gas pressure of a borehole (DESIGN §3.6): P_post = post_fraction · P_peak acting
// after the pulse, for post_duration at each height. Where it acts is the post_scope:
//  - all_particles (the thesis's reading of Paper I, "a simplified post-peak pressure was
//    driving all the particles outwards with a constant pressure"): every particle is pushed
//    radially with P_post × its cross-section πr²;
//  - bonded_only: the same push, but only on particles that still hold an intact beam, so
//    debris already freed is not driven into the intact body;
//  - crack_faces (Paper I: the escaping gases concentrate in the opening cracks): P_post × πr²
//    on each face particle of an open crack connected to the hole, along the face normal,
//    pushing the two faces apart. A bond is open when its particles have separated by more
//    than twice the fracture strain ((L − L0)/L0 > 2 ε_crit: no intact beam holds that, so the
//    beam is broken and the faces have parted); a face particle has an open bond, its normal
//    is the sum of the unit vectors from its open bonds' partners; face particles joined by a
//    bond (open or not) belong to one crack surface, and the surfaces with a face particle at
//    the hole wall (within the wall depth) are the ones the gas reaches.
//  - borehole_wall: P_post on the wall particles only (handled by BoreholePressure itself).
// The sets are refreshed every time the load is applied while a window is open. Each scope's
// work is integrated with the trapezoidal rule per particle (WorkMeter), so it enters the energy
// balance; a particle entering or leaving the pushed set is recorded with zero force when off.
#include <cstdint>
#include <vector>

#include "engine/loads/work_meter.h"
#include "engine/model/model.h"

namespace brisance {

enum class PostPeakScope { all_particles, bonded_only, crack_faces, borehole_wall };

struct PostPeakRegion {
  double axis_x_m = 0, axis_y_m = 0;
  double hole_radius_m = 5e-3;
  double wall_depth_m = 0;  ///< a crack reaching this far from the wall reaches the hole
};

class PostPeakPush {
 public:
  /// `particles` with their window start times; `beams` (needed by bonded_only and
  /// crack_faces, borrowed: it must outlive the load) is read when applied; crack_faces takes
  /// its bonds (ends and rest lengths) now, before any beam breaks. `strain_threshold` is the
  /// material's ε_crit.
  PostPeakPush(const ParticleStore& p, PostPeakScope scope, double P_post_Pa,
               std::vector<std::uint32_t> particles, std::vector<double> start_s,
               double duration_s, const BeamStore* beams, double strain_threshold,
               const PostPeakRegion& region);
  void apply(double t_s, ParticleStore& p);
  double work_J() const { return work_.work_J(); }
  const ExactSum& work() const { return work_.work(); }
  /// Over ranks (see Load::renumber): scope all_particles keeps its particles under their new
  /// indices; bonded_only and crack_faces read the whole lattice's bonds and throw RunError.
  void renumber(const ParticleRenumbering& r, const Model& m);
  /// What apply() changes between steps: the work meter (the sets are recomputed from the
  /// positions and beams at every application); `closed` is saved by the owner.
  void save_work(StateWriter& out) const { work_.save_state(out); }
  void restore_work(StateReader& in, bool closed) {
    work_.restore_state(in);
    closed_ = closed;
  }
  bool closed() const { return closed_; }
  /// Particles pushed at the last application (diagnostics and tests).
  std::size_t pushed() const { return pushed_; }

 private:
  void refresh_bonded(const ParticleStore& p);
  void refresh_crack_faces(const ParticleStore& p);
  Vec3 radial_unit(const ParticleStore& p, std::uint32_t i) const;

  PostPeakScope scope_;
  double P_post_Pa_;
  std::vector<std::uint32_t> particles_;
  std::vector<double> start_s_, area_m2_;
  double duration_s_, end_s_ = 0;
  const BeamStore* beams_;
  PostPeakRegion region_;
  double opening_strain_;
  // crack_faces: the bonds as built.
  std::vector<std::uint32_t> bond_i_, bond_j_;
  std::vector<double> bond_L0_;
  // Per particle (index into the store): pushed now, and the push direction (crack_faces).
  std::vector<std::uint8_t> active_;
  std::vector<Vec3> normal_;
  std::vector<std::uint32_t> parent_;  ///< union–find scratch
  std::size_t pushed_ = 0;
  bool closed_ = false;
  WorkMeter work_;
};

}  // namespace brisance
