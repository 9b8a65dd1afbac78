#pragma once
// Co-rotational Euler–Bernoulli beams (DESIGN §3.2, seed Eq. 2.27). Deformation is measured in
// the frame of the current chord and of each particle's orientation, so rigid motions of an
// intact block produce no strain. For small motions the forces equal K·r of Eq. 2.27.
#include <cstdint>
#include <vector>

#include "engine/model/model.h"

namespace brisance {

/// Deformation of one beam, in the co-rotated frame.
struct BeamDeformation {
  double length = 0;     ///< current chord length L, m
  Vec3 e;                ///< unit chord i → j
  Vec3 theta_i, theta_j; ///< end bending rotations relative to the chord (⊥ e), rad
  double twist = 0;      ///< rotation of end j relative to end i about the rest axis, rad
};

BeamDeformation beam_deformation(const ParticleStore& p, const BeamStore& b, std::size_t k);

/// Beam stiffness constants (Eq. 2.27 names), with the beam's stiffness factor applied.
struct BeamStiffness {
  double axial;    ///< α = EA/L0, N/m
  double bending;  ///< EI/L0, N·m (η = 4 EI/L0, ω = 2 EI/L0)
  double torsion;  ///< ζ = G Ic/L0, N·m
};
inline BeamStiffness beam_stiffness(const BeamSection& s, double L0, double factor) {
  return {factor * s.E_Pa * s.area() / L0, factor * s.E_Pa * s.I() / L0,
          factor * s.G_Pa * s.Ic() / L0};
}

/// Loads exerted by one beam: force on end i (end j gets the opposite) and torques on both ends.
struct BeamLoads {
  Vec3 force_i, torque_i, torque_j;
  double energy_J = 0;
};
BeamLoads beam_loads(const BeamDeformation& d, double L0, const BeamStiffness& k);

/// Fracture measure of DESIGN §3.3: (L − L0)/L0 + k_b |θi − θj|.
inline double fracture_measure(const BeamDeformation& d, double L0, double bending_factor) {
  return (d.length - L0) / L0 + bending_factor * norm(d.theta_i - d.theta_j);
}

/// Per-beam results of one force pass, gathered per particle afterwards.
struct BeamResults {
  std::vector<double> fx, fy, fz;        ///< force on end i
  std::vector<double> tix, tiy, tiz;     ///< torque on end i
  std::vector<double> tjx, tjy, tjz;     ///< torque on end j
  void resize(std::size_t n);
  static constexpr std::size_t bytes_per_beam() { return 9 * sizeof(double); }
};

struct BeamPassStats {
  std::uint64_t newly_broken = 0;
  double broken_energy_J = 0;  ///< elastic energy the newly broken beams held when they broke
};

/// Computes every intact beam's loads into `out`, and breaks (irreversibly) the beams whose
/// fracture measure exceeds the material's threshold. Broken beams get zero loads.
BeamPassStats compute_beam_pass(Model& m, BeamResults& out, bool allow_fracture);

/// Elastic energy stored in the intact beams, J.
double beam_elastic_energy(const Model& m);

/// Adds the gathered beam loads to the particles' force/torque (which this overwrites), and
/// tags particles that have lost a beam.
void gather_beam_loads(Model& m, const Adjacency& adj, const BeamResults& r);

/// The linear stiffness operator of all intact beams around the rest state: y = K x, with x
/// and y holding 6 values per particle (ux, uy, uz, θx, θy, θz).
void apply_linear_stiffness(const Model& m, const Adjacency& adj, const std::vector<double>& x,
                            std::vector<double>& y);

}  // namespace brisance
