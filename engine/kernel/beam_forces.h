#pragma once
// Co-rotational Euler–Bernoulli beams (DESIGN §3.2, seed Eq. 2.27). Deformation is measured in
// the frame of the current chord and of each particle's orientation, so rigid motions of an
// intact block produce no strain. For small motions the forces equal K·r of Eq. 2.27.
#include <cmath>
#include <cstdint>
#include <vector>

#include "engine/common/exact_sum.h"
#include "engine/model/model.h"

namespace brisance {

/// Deformation of one beam, in the co-rotated frame.
struct BeamDeformation {
  double length = 0;     ///< current chord length L, m
  Vec3 e;                ///< unit chord i → j
  Vec3 theta_i, theta_j; ///< end bending rotations relative to the chord (⊥ e), rad
  double twist = 0;      ///< rotation of end j relative to end i about the rest axis, rad
};

/// Deformation of a beam from its chord d = x_j − x_i, `root` = √(d·d), its ends' orientations
/// and its rest chord direction a0 (body frame). Branch- and call-free, so the chunked beam
/// loop can vectorize it (the square root is taken outside: std::sqrt keeps a libm call for
/// errno that blocks vectorization).
inline BeamDeformation beam_deformation_from_root(const Vec3& d, double root, const Quat& qi,
                                                  const Quat& qj, const Vec3& a0) {
  BeamDeformation out;
  const double inv_len = 1.0 / root;
  out.length = dot(d, d) * inv_len;
  out.e = inv_len * d;
  // Each end's arm is the rest chord carried by its particle's rotation; its deviation from
  // the current chord is that end's bending rotation (sin of the angle, ⊥ e).
  out.theta_i = cross(out.e, rotate(qi, a0));
  out.theta_j = cross(out.e, rotate(qj, a0));
  // Twist: the twist part of j's rotation relative to i (q_rel = q_i* q_j) about the rest
  // axis, as 2 tan(φ/2) = φ (1 + φ²/12): exact to 1e-7 relative for any intact beam (|φ| is
  // far below 1e-3 before the beam breaks) and free of the atan2 in the hot loop. The ratio
  // does not change when q_rel is replaced by −q_rel.
  const double rel_w = qi.w * qj.w + qi.x * qj.x + qi.y * qj.y + qi.z * qj.z;
  const Vec3 vi{qi.x, qi.y, qi.z}, vj{qj.x, qj.y, qj.z};
  const Vec3 rel_v = qi.w * vj - qj.w * vi - cross(vi, vj);
  out.twist = 2.0 * dot(rel_v, a0) / rel_w;
  return out;
}

inline BeamDeformation beam_deformation(const Vec3& d, const Quat& qi, const Quat& qj,
                                        const Vec3& a0) {
  return beam_deformation_from_root(d, std::sqrt(dot(d, d)), qi, qj, a0);
}

/// Deformation of beam k from the particles' current positions and orientations.
inline BeamDeformation beam_deformation(const ParticleStore& p, const BeamStore& b, std::size_t k) {
  const std::uint32_t i = b.i[k], j = b.j[k];
  return beam_deformation(Vec3{p.px[j] - p.px[i], p.py[j] - p.py[i], p.pz[j] - p.pz[i]},
                          p.orientation(i), p.orientation(j), Vec3{b.ax[k], b.ay[k], b.az[k]});
}

/// Beam stiffness constants (Eq. 2.27 names), with the beam's stiffness factor applied.
struct BeamStiffness {
  double axial;    ///< α = EA/L0, N/m
  double bending;  ///< EI/L0, N·m (η = 4 EI/L0, ω = 2 EI/L0)
  double torsion;  ///< ζ = G Ic/L0, N·m
};
inline BeamStiffness beam_stiffness(const BeamSection& s, double L0, double factor) {
  const double f = factor / L0;
  return {f * s.E_Pa * s.area(), f * s.E_Pa * s.I(), f * s.G_Pa * s.Ic()};
}

/// Fracture test of DESIGN §3.3, (L − L0)/L0 + k_b |θi − θj| > ε_crit, without the square
/// root: the bending term is compared squared once the strain alone is below the threshold.
/// Branch-free (both terms always evaluated), so it vectorizes.
inline bool breaks(const BeamDeformation& d, double L0, double bending_factor, double eps_crit) {
  const double margin = eps_crit - (d.length - L0) / L0;
  const Vec3 dt = d.theta_i - d.theta_j;
  return (margin < 0) | (bending_factor * bending_factor * dot(dt, dt) > margin * margin);
}

/// Loads exerted by one beam: force on end i (end j gets the opposite) and torques on both ends.
struct BeamLoads {
  Vec3 force_i, torque_i, torque_j;
};
inline BeamLoads beam_loads(const BeamDeformation& d, double L0, const BeamStiffness& k) {
  const double N = k.axial * (d.length - L0);  // tension positive: pulls i toward j
  const Vec3 Mi = k.bending * (4.0 * d.theta_i + 2.0 * d.theta_j);
  const Vec3 Mj = k.bending * (2.0 * d.theta_i + 4.0 * d.theta_j);
  const double T = k.torsion * d.twist;
  BeamLoads out;
  // Shear pair V = (Mi + Mj)/L balances the end moments exactly (angular momentum is kept).
  out.force_i = N * d.e - (1.0 / d.length) * cross(Mi + Mj, d.e);
  out.torque_i = T * d.e - Mi;
  out.torque_j = -T * d.e - Mj;
  return out;
}

/// Power of beam loads `l` on its ends i (force_i, torque_i) and j (−force_i, torque_j), W.
inline double beam_power_W(const ParticleStore& p, std::uint32_t i, std::uint32_t j,
                           const BeamLoads& l) {
  return l.force_i.x * (p.vx[i] - p.vx[j]) + l.force_i.y * (p.vy[i] - p.vy[j]) +
         l.force_i.z * (p.vz[i] - p.vz[j]) + l.torque_i.x * p.wx[i] + l.torque_i.y * p.wy[i] +
         l.torque_i.z * p.wz[i] + l.torque_j.x * p.wx[j] + l.torque_j.y * p.wy[j] +
         l.torque_j.z * p.wz[j];
}

/// Elastic energy of the beam: ½αΔL² + (EI/L0)(2θi² + 2θi·θj + 2θj²) + ½ζφ².
inline double beam_energy_J(const BeamDeformation& d, double L0, const BeamStiffness& k) {
  const double stretch = d.length - L0;
  return 0.5 * k.axial * stretch * stretch +
         2.0 * k.bending *
             (dot(d.theta_i, d.theta_i) + dot(d.theta_i, d.theta_j) + dot(d.theta_j, d.theta_j)) +
         0.5 * k.torsion * d.twist * d.twist;
}

/// Per-beam results of the reference pass compute_beam_pass (the step itself stores none).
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
  /// Contact energy ½ k_n δ² that the newly broken pairs hold at once because they overlap:
  /// the contact takes over where the beam left, so this energy enters the model at the break.
  double contact_onset_J = 0;
  /// Power F·v + T·ω the newly broken beams' loads would deliver to their ends at the break
  /// (velocities at the half step). A beam that breaks at x_{n+1} pushed only during the first
  /// half of the last step, so its booked energy is U(x_{n+1}) + ½Δt·P: without that term
  /// every break creates ½Δt·|P| (an O(Δt) balance error that grew to 10 % in mild expansions).
  double broken_power_W = 0;
  /// With beam_pass's sum_elastic_energy: the elastic energy of the owned beams that hold, J
  /// (what owned_beam_elastic_energy gives after the pass).
  double elastic_energy_J = 0;
  BeamPassStats& operator+=(const BeamPassStats& o) {
    newly_broken += o.newly_broken;
    broken_energy_J += o.broken_energy_J;
    contact_onset_J += o.contact_onset_J;
    broken_power_W += o.broken_power_W;
    elastic_energy_J += o.elastic_energy_J;
    return *this;
  }
};

struct BondDampingSums;

/// What the owner's phase of the beam pass hands to the j end's block for one crossing beam
/// (Adjacency::crossing_slot): the loads on j and the lane state, so the j side applies the
/// owner's very numbers instead of computing the beam a second time.
struct CrossingLoads {
  double fx, fy, fz;  ///< force on end i (j gets −f)
  double tx, ty, tz;  ///< torque on end j
  std::int32_t state;  ///< BeamLaneState
  std::uint32_t j;     ///< the j end (in the padding: the j side needs no beam lookup)
};
/// Buffers the beam pass reuses from step to step (one per simulation).
struct BeamPassScratch {
  std::vector<CrossingLoads> crossing;  ///< one per Adjacency::incoming entry
};

/// BeamPassStats of a whole pass: each block's sums (one fixed order within the block) added
/// exactly, so a pass whose blocks are spread over ranks adds up to the same bits. Converts to
/// the rounded BeamPassStats.
struct BeamPassTotals {
  std::uint64_t newly_broken = 0;
  ExactSum broken_energy_J, contact_onset_J, broken_power_W;
  /// Each owner block's sum added exactly: the bits of owned_beam_elastic_energy.
  ExactSum elastic_energy_J;
  BeamPassTotals& operator+=(const BeamPassStats& s) {
    newly_broken += s.newly_broken;
    broken_energy_J += s.broken_energy_J;
    contact_onset_J += s.contact_onset_J;
    broken_power_W += s.broken_power_W;
    elastic_energy_J += s.elastic_energy_J;
    return *this;
  }
  operator BeamPassStats() const {
    return {newly_broken, broken_energy_J.value(), contact_onset_J.value(),
            broken_power_W.value(), elastic_energy_J.value()};
  }
};

/// The step's beam pass over the owned particles (m.owned): computes every intact beam's loads,
/// breaks (irreversibly) the beams whose fracture measure exceeds the material's threshold, and
/// writes each particle's beam force and torque (overwriting p.f, p.t); tags particles that
/// have lost a beam. Beams are visited through `adj`'s owner blocks, so no per-beam results are
/// stored and the sums are the same for any thread count. `contact_stiffness_N_m` (0 when
/// contacts are off) prices the overlap of newly broken pairs. `adj` must have been built from
/// m.beams. A beam whose owner (i end) is a ghost here (its own rank decides and books the
/// break) is tested for fracture on j's side with the same arithmetic, so both ranks' copies
/// break at the same step; only the owner counts it in the totals.
/// With bond damping (m.material.bond_damping_per_s > 0) the loads include each beam's
/// dashpot at the particles' current velocities, and `damping`, when given, receives their
/// per-particle sums (resized to the particle count); undamped, it is not touched.
/// `scratch` holds the crossing beams' loads between the two phases (a local one when null).
/// `sum_elastic_energy` also sums the holding beams' elastic energy (BeamPassTotals), from the
/// chunks the pass has just read, for the energy account of the step.
BeamPassTotals beam_pass(Model& m, const Adjacency& adj, bool allow_fracture,
                         double contact_stiffness_N_m = 0, BondDampingSums* damping = nullptr,
                         BeamPassScratch* scratch = nullptr, bool sum_elastic_energy = false);

/// Reference form of the same pass (tests, verification): each intact beam's loads into `out`,
/// one entry per beam (bond damping included), breaking beams as beam_pass does. Broken beams
/// get zero loads.
BeamPassStats compute_beam_pass(Model& m, BeamResults& out, bool allow_fracture,
                                double contact_stiffness_N_m = 0);

/// Elastic energy stored in the intact beams, J.
double beam_elastic_energy(const Model& m);
/// The same over the beams owned by m.owned, summed per owner block and added exactly (the
/// same bits for any split of the blocks over ranks).
ExactSum owned_beam_elastic_energy(const Model& m, const Adjacency& adj);

/// Sets the particles' force/torque to the sum of the per-beam loads `r` (reference path for
/// compute_beam_pass), and tags particles that have lost a beam.
void gather_beam_loads(Model& m, const Adjacency& adj, const BeamResults& r);

/// The linear stiffness operator of all intact beams around the rest state: y = K x, with x
/// and y holding 6 values per particle (ux, uy, uz, θx, θy, θz).
void apply_linear_stiffness(const Model& m, const Adjacency& adj, const std::vector<double>& x,
                            std::vector<double>& y);

}  // namespace brisance
