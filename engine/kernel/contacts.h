#pragma once
// Contacts between particles that are not joined by an intact beam (DESIGN §3.4): a linear
// normal spring with a dashpot tuned to the restitution coefficient, and a regularized Coulomb
// friction. Only contact candidates (particles that lost a beam or sit on a free surface) are
// searched; each candidate gathers the force on itself from each neighbour, so no force is
// scattered and the sums are in a fixed order.
#include <cstdint>
#include <vector>

#include "engine/kernel/cell_list.h"
#include "engine/model/model.h"

namespace brisance {

struct ContactParameters {
  double stiffness_N_m = 0;   ///< k_n
  double damping_ratio = 0;   ///< ζ, from the restitution coefficient
  double friction = 0;        ///< μ
  /// ζ of a linear spring–dashpot that rebounds with coefficient e: ζ = −ln e / √(π² + ln² e).
  static double damping_ratio_for_restitution(double e);
  static ContactParameters from(const Material& m, double d_min_m);
};

struct ContactStepStats {
  double dissipated_power_W = 0;  ///< dashpot + friction power at this step
  std::size_t active_pairs = 0;   ///< overlapping, unbonded pairs (each counted once)
  ContactStepStats& operator+=(const ContactStepStats& o) {
    dissipated_power_W += o.dissipated_power_W;
    active_pairs += o.active_pairs;
    return *this;
  }
};

class Contacts {
 public:
  Contacts(const ContactParameters& params, double skin_m) : params_(params), skin_m_(skin_m) {}

  /// Adds contact forces and torques to the particles' accumulators. Rebuilds the candidate
  /// list and Verlet neighbour list when the candidate set changed or a candidate moved more
  /// than half the skin. Candidates are only ever added when beams break, so the (serial) count
  /// of tagged particles is redone only when `beams_broke` says this step broke some.
  ContactStepStats add_forces(Model& m, const Adjacency& adj, bool beams_broke = true);

  /// Elastic energy in the current overlaps, J.
  double elastic_energy(const Model& m, const Adjacency& adj) const;

  std::size_t candidates() const { return members_.size(); }
  const ContactParameters& parameters() const { return params_; }
  std::uint64_t rebuilds() const { return rebuilds_; }

 private:
  bool needs_rebuild(const ParticleStore& p, bool beams_broke) const;
  void rebuild(const ParticleStore& p);
  static bool bonded(const Model& m, const Adjacency& adj, std::uint32_t i, std::uint32_t j);

  ContactParameters params_;
  double skin_m_;
  std::vector<std::uint32_t> members_;
  std::vector<double> ref_x_, ref_y_, ref_z_;  ///< member positions at the last build
  std::vector<std::uint32_t> nbr_offset_, nbr_;
  CellList cells_;
  std::uint64_t rebuilds_ = 0;
  std::size_t tagged_at_build_ = SIZE_MAX;
};

}  // namespace brisance
