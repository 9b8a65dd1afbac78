// Beam-level verification: the co-rotational forces against Eq. 2.27, a clamped chain against
// Euler–Bernoulli cantilever theory, and the fracture threshold.
#include <Eigen/Dense>
#include <cmath>
#include <random>
#include <sstream>

#include "engine/api/verification.h"
#include "engine/kernel/beam_forces.h"
#include "engine/kernel/run_loop.h"
#include "engine/kernel/stable_timestep.h"
#include "engine/loads/point_force.h"
#include "engine/verify/cases.h"
#include "engine/verify/test_models.h"

namespace brisance::verify {

namespace {

Vec3 unit(Vec3 v) { return (1.0 / norm(v)) * v; }

/// Eq. 2.27 in the beam's local frame (x along the chord).
Eigen::Matrix<double, 12, 12> stiffness_matrix_eq_2_27(const BeamStiffness& k, double L) {
  const double a = k.axial, b = 12 * k.bending / (L * L), g = 6 * k.bending / L,
               z = k.torsion, h = 4 * k.bending, w = 2 * k.bending;
  Eigen::Matrix<double, 12, 12> K;
  K << a, 0, 0, 0, 0, 0, -a, 0, 0, 0, 0, 0,
       0, b, 0, 0, 0, g, 0, -b, 0, 0, 0, g,
       0, 0, b, 0, -g, 0, 0, 0, -b, 0, -g, 0,
       0, 0, 0, z, 0, 0, 0, 0, 0, -z, 0, 0,
       0, 0, -g, 0, h, 0, 0, 0, g, 0, w, 0,
       0, g, 0, 0, 0, h, 0, -g, 0, 0, 0, w,
       -a, 0, 0, 0, 0, 0, a, 0, 0, 0, 0, 0,
       0, -b, 0, 0, 0, -g, 0, b, 0, 0, 0, -g,
       0, 0, -b, 0, g, 0, 0, 0, b, 0, g, 0,
       0, 0, 0, -z, 0, 0, 0, 0, 0, z, 0, 0,
       0, 0, -g, 0, w, 0, 0, 0, g, 0, h, 0,
       0, g, 0, 0, 0, w, 0, -g, 0, 0, 0, h;
  return K;
}

}  // namespace

VerificationResult stiffness_matrix() {
  VerificationResult r = started("stiffness_matrix", "max |F_corot − (−K·r)| / |K·r| over 200 random small motions");
  std::mt19937_64 rng(7);
  std::normal_distribution<double> gauss(0.0, 1.0);
  const double d = 1e-4, amp = 1e-7;
  double worst = 0;
  for (int trial = 0; trial < 200; ++trial) {
    const Vec3 e = unit({gauss(rng), gauss(rng), gauss(rng)});
    Model m = two_particles(e, d, reference_material());
    const BeamStiffness k = beam_stiffness(m.section, d, 1.0);
    // Local frame: x along the chord.
    const Vec3 ey = unit(cross(e, std::abs(e.x) < 0.9 ? Vec3{1, 0, 0} : Vec3{0, 1, 0}));
    const Vec3 ez = cross(e, ey);
    Eigen::Matrix3d T;
    T << e.x, e.y, e.z, ey.x, ey.y, ey.z, ez.x, ez.y, ez.z;
    Vec3 u[2], th[2];
    Eigen::Matrix<double, 12, 1> r_local;
    for (int end = 0; end < 2; ++end) {
      u[end] = (amp * d) * Vec3{gauss(rng), gauss(rng), gauss(rng)};
      th[end] = amp * Vec3{gauss(rng), gauss(rng), gauss(rng)};
      m.particles.set_position(end, m.particles.position(end) + u[end]);
      m.particles.set_orientation(end, quat_from_rotation_vector(th[end]));
      r_local.segment<3>(6 * end) = T * Eigen::Vector3d(u[end].x, u[end].y, u[end].z);
      r_local.segment<3>(6 * end + 3) = T * Eigen::Vector3d(th[end].x, th[end].y, th[end].z);
    }
    const Eigen::Matrix<double, 12, 1> f_local = stiffness_matrix_eq_2_27(k, d) * r_local;
    const BeamLoads l = beam_loads(beam_deformation(m.particles, m.beams, 0), d, k);
    const Vec3 got[4] = {l.force_i, l.torque_i, -l.force_i, l.torque_j};
    double diff2 = 0, ref2 = 0;
    for (int blk = 0; blk < 4; ++blk) {
      const Eigen::Vector3d ref = -(T.transpose() * f_local.segment<3>(3 * blk));
      // Torques divided by the length so both halves of the vector are in newtons.
      const double scale = (blk % 2 == 1) ? 1.0 / d : 1.0;
      const Eigen::Vector3d g(got[blk].x, got[blk].y, got[blk].z);
      diff2 += (scale * (g - ref)).squaredNorm();
      ref2 += (scale * ref).squaredNorm();
    }
    worst = std::max(worst, std::sqrt(diff2 / ref2));
  }
  conclude(r, worst, 0, worst, 1e-6, worst <= 1e-6);
  r.note = "motions of 1e-7 (relative); residual is the co-rotational O(amplitude) nonlinearity";
  return r;
}

VerificationResult cantilever() {
  VerificationResult r = started("cantilever", "tip deflection / (PL³/3EI) − 1 (and rotation / (PL²/2EI) − 1)");
  const std::size_t n = 11;
  const double d = 1e-3;
  Material mat = reference_material();
  Model m = chain(n, d, mat);
  m.particles.inv_mass[0] = 0;  // clamped root: no translation, no rotation
  m.particles.inv_inertia[0] = 0;
  const double L = (n - 1) * d;
  const double EI = m.section.E_Pa * m.section.I();
  const double P = 1e-5 * 3 * EI / (L * L);  // tip deflection 1e-5 L: deep in the linear range
  const double mass = 1.0 / m.particles.inv_mass[1];
  // Fundamental mode of the lumped chain ≈ continuous beam: ω1 = 3.516 √(EI/(μ L⁴)).
  const double omega1 = 3.516 * std::sqrt(EI / ((mass / d) * std::pow(L, 4)));
  m.material.damping_per_s = 1.4 * omega1;  // decays every mode at rate 0.7 ω1
  Adjacency adj;
  adj.build(m.particles.size(), m.beams);
  const StableTimestep st = stable_timestep(m, adj, 0.0);
  Simulation sim(m, {.dt_s = 0.5 * st.dt_crit_s, .fracture = false, .contacts = false});
  sim.add_load(std::make_unique<PointForces>(std::vector<std::uint32_t>{std::uint32_t(n - 1)},
                                             [P](double, std::size_t) { return Vec3{0, P, 0}; }));
  sim.start();
  double last = 0;
  for (int block = 0; block < 200; ++block) {
    for (int s = 0; s < 1000; ++s) sim.step();
    const double y = m.particles.py[n - 1];
    if (block > 5 && std::abs(y - last) < 1e-9 * std::abs(y)) break;
    last = y;
  }
  const double defl = m.particles.py[n - 1];
  // End rotation about z of the tip particle: small angle = 2 q_z.
  const double rot = 2.0 * m.particles.qz[n - 1] / m.particles.qw[n - 1];
  const double defl_ref = P * L * L * L / (3 * EI);
  const double rot_ref = P * L * L / (2 * EI);
  const double e1 = defl / defl_ref - 1, e2 = rot / rot_ref - 1;
  const double err = std::max(std::abs(e1), std::abs(e2));
  conclude(r, defl / defl_ref, 1.0, err, 5e-3, err <= 5e-3);
  std::ostringstream note;
  note << "10 beams, clamped root; rotation ratio " << rot / rot_ref << "; " << sim.steps()
       << " steps of dynamic relaxation";
  r.note = note.str();
  return r;
}

VerificationResult fracture_threshold() {
  VerificationResult r = started("fracture_threshold", "critical strain found by bisection / ε_crit");
  const double d = 1e-4;
  Material mat = reference_material();
  const Vec3 e = unit({0.3, -0.5, 0.8});
  auto breaks = [&](double strain, double bend_rad) {
    Model m = two_particles(e, d, mat);
    m.particles.set_position(1, ((1.0 + strain) * d) * e);
    const Vec3 axis = unit(cross(e, {1, 0, 0}));
    m.particles.set_orientation(0, quat_from_rotation_vector(bend_rad * axis));
    BeamResults out;
    compute_beam_pass(m, out, true);
    const bool broke = !m.beams.intact[0];
    // Irreversible: back at rest, the beam must stay broken.
    m.particles.set_position(1, d * e);
    m.particles.set_orientation(0, {});
    compute_beam_pass(m, out, true);
    return std::pair{broke, broke && !m.beams.intact[0]};
  };
  const double eps = mat.strain_threshold;
  const bool below = !breaks(0.99 * eps, 0).first;
  const auto above = breaks(1.01 * eps, 0);
  // Bending part: k_b |θi − θj| alone; sin θ ≈ θ to 1e-8 at these angles.
  const bool bend_below = !breaks(0, 0.99 * eps / mat.bending_factor).first;
  const bool bend_above = breaks(0, 1.01 * eps / mat.bending_factor).first;
  double lo = 0.5 * eps, hi = 1.5 * eps;
  for (int it = 0; it < 50; ++it) {
    const double mid = 0.5 * (lo + hi);
    (breaks(mid, 0).first ? hi : lo) = mid;
  }
  const double ratio = 0.5 * (lo + hi) / eps;
  conclude(r, ratio, 1.0, std::abs(ratio - 1.0), 1e-6,
           below && above.first && above.second && bend_below && bend_above &&
               std::abs(ratio - 1.0) <= 1e-6);
  std::ostringstream note;
  note << "0.99ε " << (below ? "intact" : "BROKE") << ", 1.01ε " << (above.first ? "broke" : "INTACT")
       << (above.second ? " and stayed broken" : " and HEALED") << "; bending 0.99 "
       << (bend_below ? "intact" : "BROKE") << ", 1.01 " << (bend_above ? "broke" : "INTACT");
  r.note = note.str();
  return r;
}

}  // namespace brisance::verify
