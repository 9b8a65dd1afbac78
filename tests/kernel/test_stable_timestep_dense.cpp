// The critical time step's ω_max (Lanczos on the matrix-free stiffness operator) against a dense
// eigensolution of M^(-1/2) K M^(-1/2), with K assembled here from Eq. 2.27 and the inputs
// (E, ν, w, L, the beams' stiffness factors) and M from the spheres' radii and density: no
// kernel constant enters the reference.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <Eigen/Eigenvalues>
#include <random>

#include "engine/kernel/beam_forces.h"
#include "engine/kernel/stable_timestep.h"
#include "engine/verify/reference_beam.h"
#include "engine/verify/test_models.h"

namespace {

using namespace brisance;

Eigen::Vector3d position(const ParticleStore& p, std::uint32_t i) {
  return {p.px[i], p.py[i], p.pz[i]};
}

/// K (6 per particle: u, θ) of the intact beams around the rest state.
Eigen::MatrixXd assembled_stiffness(const Model& m) {
  const std::size_t n = m.particles.size();
  Eigen::MatrixXd K = Eigen::MatrixXd::Zero(6 * n, 6 * n);
  for (std::size_t k = 0; k < m.beams.size(); ++k) {
    if (!m.beams.intact[k]) continue;
    const std::uint32_t i = m.beams.i[k], j = m.beams.j[k];
    const Eigen::Vector3d chord = position(m.particles, j) - position(m.particles, i);
    const double L = chord.norm();
    const verify::ReferenceBeam rb = verify::reference_beam(
        m.material.E_Pa, m.material.nu, m.section.width_m, L, m.beams.stiffness_factor[k]);
    const Eigen::Matrix<double, 12, 12> Kb = verify::global_stiffness_eq_2_27(rb, L, chord / L);
    const std::size_t at[2] = {6 * i, 6 * j};
    for (int a = 0; a < 2; ++a)
      for (int b = 0; b < 2; ++b) K.block<6, 6>(at[a], at[b]) += Kb.block<6, 6>(6 * a, 6 * b);
  }
  return K;
}

/// Square root of the inverse mass (3 per particle) and inertia (3 per particle).
Eigen::VectorXd inverse_sqrt_mass(const Model& m) {
  const ParticleStore& p = m.particles;
  Eigen::VectorXd s(6 * p.size());
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double rho = m.material.density_kg_m3;
    for (int a = 0; a < 3; ++a) {
      s[6 * i + a] = 1 / std::sqrt(verify::sphere_mass_kg(p.radius[i], rho));
      s[6 * i + 3 + a] = 1 / std::sqrt(verify::sphere_inertia_kg_m2(p.radius[i], rho));
    }
  }
  return s;
}

double dense_omega_max(const Model& m) {
  const Eigen::VectorXd s = inverse_sqrt_mass(m);
  const Eigen::MatrixXd A = s.asDiagonal() * assembled_stiffness(m) * s.asDiagonal();
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(A, Eigen::EigenvaluesOnly);
  return std::sqrt(es.eigenvalues().maxCoeff());
}

/// Weak beams (10 % at a tenth of the stiffness) make the spectrum less regular.
Model block(int cells) {
  Material mat = verify::reference_material();
  mat.weak_fraction = 0.1;
  return verify::fcc_block(cells, cells, cells, 1e-4, mat, 3);
}

TEST(StableTimestepDense, MatrixFreeOperatorIsTheAssembledMatrix) {
  const Model m = block(3);
  Adjacency adj;
  adj.build(m.particles.size(), m.beams);
  const Eigen::MatrixXd K = assembled_stiffness(m);
  std::mt19937_64 rng(5);
  std::normal_distribution<double> g(0, 1);
  std::vector<double> x(6 * m.particles.size()), y;
  for (std::size_t k = 0; k < x.size(); ++k) x[k] = (k % 6 < 3 ? 1e-9 : 1e-5) * g(rng);
  apply_linear_stiffness(m, adj, x, y);
  const Eigen::VectorXd ref = K * Eigen::Map<const Eigen::VectorXd>(x.data(), x.size());
  const Eigen::VectorXd got = Eigen::Map<const Eigen::VectorXd>(y.data(), y.size());
  EXPECT_LT((got - ref).norm(), 1e-12 * ref.norm());
}

TEST(StableTimestepDense, LanczosOmegaMaxMatchesDenseEigensolver) {
  for (const int cells : {3, 4}) {  // 63 and 172 particles
    const Model m = block(cells);
    SCOPED_TRACE(std::to_string(m.particles.size()) + " particles");
    ASSERT_GT(m.particles.size(), 50u);
    Adjacency adj;
    adj.build(m.particles.size(), m.beams);
    const StableTimestep st = stable_timestep(m, adj, 0.0);
    const double dense = dense_omega_max(m);
    // Lanczos converges on the extreme eigenvalue first; on these blocks it reaches machine
    // precision (1e-14 measured) well inside its 80 iterations.
    EXPECT_NEAR(st.omega_beams_rad_s / dense, 1.0, 1e-12);
    EXPECT_NEAR(st.dt_crit_s * dense, 2.0, 2e-12);
    std::printf("%zu particles: Lanczos %.17g, dense %.17g rad/s (rel. diff %.2g), %d iterations\n",
                m.particles.size(), st.omega_beams_rad_s, dense, st.omega_beams_rad_s / dense - 1,
                st.lanczos_iterations);
  }
}

}  // namespace
