// Beam-level verification: the co-rotational forces against Eq. 2.27, a clamped chain against
// Euler–Bernoulli cantilever theory, and the fracture threshold.
#include <Eigen/Dense>
#include <array>
#include <cmath>
#include <random>
#include <sstream>

#include "engine/api/verification.h"
#include "engine/kernel/beam_forces.h"
#include "engine/kernel/run_loop.h"
#include "engine/kernel/stable_timestep.h"
#include "engine/loads/point_force.h"
#include "engine/verify/cases.h"
#include "engine/verify/reference_beam.h"
#include "engine/verify/test_models.h"

namespace brisance::verify {

namespace {

Vec3 unit(Vec3 v) { return (1.0 / norm(v)) * v; }

Eigen::Vector3d eig(const Vec3& v) { return {v.x, v.y, v.z}; }

/// |got − ref| / |ref| over the 12 load components of one beam, torques divided by the length so
/// both halves are in newtons.
double relative_difference(const Vec3 (&got)[4], const Eigen::Matrix<double, 12, 1>& ref,
                           double L) {
  double diff2 = 0, ref2 = 0;
  for (int blk = 0; blk < 4; ++blk) {
    const double scale = (blk % 2 == 1) ? 1.0 / L : 1.0;
    diff2 += (scale * (eig(got[blk]) - ref.segment<3>(3 * blk))).squaredNorm();
    ref2 += (scale * ref.segment<3>(3 * blk)).squaredNorm();
  }
  return std::sqrt(diff2 / ref2);
}

}  // namespace

VerificationResult stiffness_matrix() {
  VerificationResult r = started(
      "stiffness_matrix",
      "max |F − (−K·r)| / |K·r|, K of Eq. 2.27 from E, ν, w, L; the step's chunked beam pass and "
      "beam_loads, 200 random small motions");
  std::mt19937_64 rng(7);
  std::normal_distribution<double> gauss(0.0, 1.0);
  const double d = 1e-4, amp = 1e-7;
  const Material mat = reference_material();
  // two_particles makes a beam of width w = d and rest length L = d.
  const ReferenceBeam k = reference_beam(mat.E_Pa, mat.nu, d, d);
  double worst_pass = 0, worst_loads = 0;
  for (int trial = 0; trial < 200; ++trial) {
    const Vec3 e = unit({gauss(rng), gauss(rng), gauss(rng)});
    Model m = two_particles(e, d, mat);
    Eigen::Matrix<double, 12, 1> r_global;
    for (int end = 0; end < 2; ++end) {
      const Vec3 u = (amp * d) * Vec3{gauss(rng), gauss(rng), gauss(rng)};
      const Vec3 th = amp * Vec3{gauss(rng), gauss(rng), gauss(rng)};
      m.particles.set_position(end, m.particles.position(end) + u);
      m.particles.set_orientation(end, quat_from_rotation_vector(th));
      r_global.segment<3>(6 * end) = eig(u);
      r_global.segment<3>(6 * end + 3) = eig(th);
    }
    const Eigen::Matrix<double, 12, 1> ref = -(global_stiffness_eq_2_27(k, d, eig(e)) * r_global);
    // The step's own beam pass (owner blocks, 32-lane chunks) writes per-particle sums: with
    // one beam, particle 0 holds (force_i, torque_i) and particle 1 (−force_i, torque_j).
    Adjacency adj;
    adj.build(m.particles.size(), m.beams);
    beam_pass(m, adj, false);
    const ParticleStore& p = m.particles;
    const Vec3 pass[4] = {{p.fx[0], p.fy[0], p.fz[0]}, {p.tx[0], p.ty[0], p.tz[0]},
                          {p.fx[1], p.fy[1], p.fz[1]}, {p.tx[1], p.ty[1], p.tz[1]}};
    worst_pass = std::max(worst_pass, relative_difference(pass, ref, d));
    const BeamLoads l =
        beam_loads(beam_deformation(m.particles, m.beams, 0), d, beam_stiffness(m.section, d, 1.0));
    const Vec3 loads[4] = {l.force_i, l.torque_i, -l.force_i, l.torque_j};
    worst_loads = std::max(worst_loads, relative_difference(loads, ref, d));
  }
  const double worst = std::max(worst_pass, worst_loads);
  conclude(r, worst, 0, worst, 1e-6, worst <= 1e-6);
  std::ostringstream note;
  note << "beam pass " << worst_pass << ", beam_loads " << worst_loads
       << "; motions of 1e-7 (relative): the residual is the co-rotational O(amplitude) "
          "nonlinearity";
  r.note = note.str();
  return r;
}

namespace {

/// A constant torque on one particle (the cantilever's twist); its work is not booked.
class TipTorque : public Load {
 public:
  TipTorque(std::uint32_t particle, Vec3 torque_Nm) : particle_(particle), torque_(torque_Nm) {}
  void apply(double, ParticleStore& p) override {
    p.tx[particle_] += torque_.x;
    p.ty[particle_] += torque_.y;
    p.tz[particle_] += torque_.z;
  }
  double work_J() const override { return 0; }
  // Nothing apply() changes: the torque is fixed and its work is not booked.
  void save_state(StateWriter&) const override {}
  void restore_state(StateReader&) override {}

 private:
  std::uint32_t particle_;
  Vec3 torque_;
};

}  // namespace

VerificationResult cantilever() {
  VerificationResult r = started(
      "cantilever",
      "clamped chain under a tip force and torque: deflection / (PL³/3EI), rotation / (PL²/2EI), "
      "extension / (NL/EA), twist / (TL/GJ), with EI, EA, GJ from E, ν, w");
  const std::size_t n = 11;
  const double d = 1e-3;
  const Material mat = reference_material();
  Model m = chain(n, d, mat);  // beams of width w = d
  m.particles.inv_mass[0] = 0;  // clamped root: no translation, no rotation
  m.particles.inv_inertia[0] = 0;
  const double L = (n - 1) * d;
  // The section's constants from the inputs (reference_beam.h), not from the kernel's section.
  const ReferenceBeam per_length = reference_beam(mat.E_Pa, mat.nu, d, 1.0);
  const double EI = per_length.bending_Nm, EA = per_length.axial_N_m, GJ = per_length.torsion_Nm;
  // Each load far inside the linear range, and small enough that the couplings stay far below
  // the tolerance: the axial force's P-δ term (N L²/EI ≈ 1e-5) and the shortening of the bent
  // chain (≈ 0.6 (1e-6)² L against an extension of 1e-8 L).
  const double P = 1e-6 * 3 * EI / (L * L);  // tip deflection 1e-6 L
  const double N = 1e-8 * EA;                // axial strain 1e-8
  const double T = 1e-6 * GJ / L;            // tip twist 1e-6 rad
  const double mass = 1.0 / m.particles.inv_mass[1];
  // Fundamental mode of the lumped chain ≈ continuous beam: ω1 = 3.516 √(EI/(μ L⁴)).
  const double omega1 = 3.516 * std::sqrt(EI / ((mass / d) * std::pow(L, 4)));
  // Mass-proportional damping decays every mode at c/2 = 0.7 ω1 (axial and torsional included).
  m.material.damping_per_s = 1.4 * omega1;
  Adjacency adj;
  adj.build(m.particles.size(), m.beams);
  const StableTimestep st = stable_timestep(m, adj, 0.0);
  Simulation sim(m, {.dt_s = 0.5 * st.dt_crit_s, .fracture = false, .contacts = false});
  const auto tip = static_cast<std::uint32_t>(n - 1);
  sim.add_load(std::make_unique<PointForces>(std::vector<std::uint32_t>{tip},
                                             [P, N](double, std::size_t) { return Vec3{N, P, 0}; }));
  sim.add_load(std::make_unique<TipTorque>(tip, Vec3{T, 0, 0}));
  const ParticleStore& p = m.particles;
  // Small end rotations of the tip particle: about z (bending) 2 q_z/q_w, about x (twist) 2 q_x/q_w.
  auto measure = [&] {
    return std::array<double, 4>{p.py[tip], 2.0 * p.qz[tip] / p.qw[tip], p.px[tip] - L,
                                 2.0 * p.qx[tip] / p.qw[tip]};
  };
  sim.start();
  std::array<double, 4> last = measure();
  for (int block = 0; block < 400; ++block) {
    for (int s = 0; s < 1000; ++s) sim.step();
    const std::array<double, 4> now = measure();
    bool settled = block > 5;
    // (plus a few ulp of the tip's x coordinate, which carries the 1e-10 m extension)
    for (int q = 0; q < 4; ++q)
      settled &= std::abs(now[q] - last[q]) < 1e-9 * std::abs(now[q]) + (q == 2 ? 4e-16 * L : 0);
    last = now;
    if (settled) break;
  }
  const std::array<double, 4> ref = {P * L * L * L / (3 * EI), P * L * L / (2 * EI), N * L / EA,
                                     T * L / GJ};
  double err = 0;
  std::ostringstream note;
  const char* names[4] = {"deflection", "rotation", "extension", "twist"};
  for (int q = 0; q < 4; ++q) {
    err = std::max(err, std::abs(last[q] / ref[q] - 1));
    note << names[q] << " " << last[q] / ref[q] << "; ";
  }
  conclude(r, last[0] / ref[0], 1.0, err, 5e-3, err <= 5e-3);
  note << "10 beams, clamped root, " << sim.steps() << " steps of dynamic relaxation";
  r.note = note.str();
  return r;
}

VerificationResult fracture_threshold() {
  VerificationResult r = started(
      "fracture_threshold",
      "critical strain found by bisection / ε_crit; bending thresholds with both ends rotated");
  const double d = 1e-4;
  const Material mat = reference_material();
  const Vec3 e = unit({0.3, -0.5, 0.8});
  const Vec3 axis = unit(cross(e, {1, 0, 0}));
  bool paths_agree = true;
  // Strain ε and end rotations θi, θj about one axis ⊥ e. Both the reference pass and the
  // step's chunked pass decide; the answer is theirs only if they agree.
  auto breaks = [&](double strain, double theta_i, double theta_j) {
    bool broke[2] = {false, false}, stayed[2] = {false, false};
    for (int path = 0; path < 2; ++path) {
      Model m = two_particles(e, d, mat);
      auto pose = [&](double s, double ti, double tj) {
        m.particles.set_position(1, ((1.0 + s) * d) * e);
        m.particles.set_orientation(0, quat_from_rotation_vector(ti * axis));
        m.particles.set_orientation(1, quat_from_rotation_vector(tj * axis));
      };
      Adjacency adj;
      adj.build(m.particles.size(), m.beams);
      BeamResults out;
      auto pass = [&] { path == 0 ? (void)compute_beam_pass(m, out, true) : (void)beam_pass(m, adj, true); };
      pose(strain, theta_i, theta_j);
      pass();
      broke[path] = !m.beams.intact[0];
      // Irreversible: back at rest, the beam must stay broken.
      pose(0, 0, 0);
      pass();
      stayed[path] = broke[path] && !m.beams.intact[0];
    }
    paths_agree &= broke[0] == broke[1] && stayed[0] == stayed[1];
    return std::pair{broke[0], stayed[0]};
  };
  const double eps = mat.strain_threshold, kb = mat.bending_factor;
  const bool below = !breaks(0.99 * eps, 0, 0).first;
  const auto above = breaks(1.01 * eps, 0, 0);
  // Bending enters as k_b |θi − θj| (sin θ ≈ θ to 1e-5 at these angles). Opposite end rotations
  // (single curvature) reach the threshold at θ = ε/(2 k_b); equal ones (double curvature, an
  // S-shape) have θi − θj = 0 and never break by bending, even at 3× that angle. A test built on
  // θi + θj would have the two cases the other way round.
  const double theta_c = eps / (2 * kb);
  const bool opposite_below = !breaks(0, 0.99 * theta_c, -0.99 * theta_c).first;
  const bool opposite_above = breaks(0, 1.01 * theta_c, -1.01 * theta_c).first;
  const bool equal_holds = !breaks(0, 3 * theta_c, 3 * theta_c).first;
  // One end alone: θi − θj = θi, the threshold at ε/k_b.
  const bool one_below = !breaks(0, 0.99 * 2 * theta_c, 0).first;
  const bool one_above = breaks(0, 0, 1.01 * 2 * theta_c).first;
  // Strain and bending add: half the strain and half the bending threshold together break.
  const bool combined_below = !breaks(0.49 * eps, 0.49 * theta_c, -0.49 * theta_c).first;
  const bool combined_above = breaks(0.51 * eps, 0.51 * theta_c, -0.51 * theta_c).first;
  double lo = 0.5 * eps, hi = 1.5 * eps;
  for (int it = 0; it < 50; ++it) {
    const double mid = 0.5 * (lo + hi);
    (breaks(mid, 0, 0).first ? hi : lo) = mid;
  }
  const double ratio = 0.5 * (lo + hi) / eps;
  const bool all = below && above.first && above.second && opposite_below && opposite_above &&
                   equal_holds && one_below && one_above && combined_below && combined_above &&
                   paths_agree;
  conclude(r, ratio, 1.0, std::abs(ratio - 1.0), 1e-6, all && std::abs(ratio - 1.0) <= 1e-6);
  auto word = [](bool ok) { return ok ? "ok" : "WRONG"; };
  std::ostringstream note;
  note << "0.99ε " << (below ? "intact" : "BROKE") << ", 1.01ε " << (above.first ? "broke" : "INTACT")
       << (above.second ? " and stayed broken" : " and HEALED") << "; bending ±θ at 0.99/1.01 "
       << word(opposite_below && opposite_above) << ", equal θ at 3× " << word(equal_holds)
       << ", one end " << word(one_below && one_above) << ", strain + bending "
       << word(combined_below && combined_above) << "; reference and chunked pass "
       << (paths_agree ? "agree" : "DISAGREE");
  r.note = note.str();
  return r;
}

}  // namespace brisance::verify
