// The beams' frequency bound against the exact largest eigenvalue of M^(-1/2) K M^(-1/2) from a
// dense solve of small scenes (FCC, random packing with weak beams, a clamped particle, default
// beam width), and the stable time step's use of it: Lanczos is skipped only when the contact
// mode is stiffer than the bound.
#include <gtest/gtest.h>

#include <cmath>

#include <Eigen/Eigenvalues>

#include "engine/kernel/beam_forces.h"
#include "engine/kernel/frequency_bound.h"
#include "engine/kernel/stable_timestep.h"
#include "engine/scene/scene_builder.h"
#include "engine/verify/test_models.h"

namespace {

using namespace brisance;

/// ω_max of the beams by a dense eigen-solve of the operator Lanczos iterates on.
double exact_omega_rad_s(const Model& m, const Adjacency& adj) {
  const std::size_t n = m.particles.size(), dof = 6 * n;
  std::vector<double> s(dof), x(dof, 0.0), y;
  for (std::size_t i = 0; i < n; ++i)
    for (int a = 0; a < 6; ++a)
      s[6 * i + a] = std::sqrt(a < 3 ? m.particles.inv_mass[i] : m.particles.inv_inertia[i]);
  Eigen::MatrixXd A(dof, dof);
  for (std::size_t c = 0; c < dof; ++c) {
    x[c] = s[c];
    apply_linear_stiffness(m, adj, x, y);
    x[c] = 0;
    for (std::size_t r = 0; r < dof; ++r) A(r, c) = s[r] * y[r];
  }
  const Eigen::MatrixXd sym = 0.5 * (A + A.transpose());
  return std::sqrt(Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(sym, Eigen::EigenvaluesOnly)
                       .eigenvalues()
                       .maxCoeff());
}

Model random_box(double width_factor) {
  Material mat = verify::reference_material();
  mat.weak_fraction = 0.2;
  mat.weak_stiffness_factor = 0.1;
  const nlohmann::json scene = {{"kind", "box"},
                                {"size_mm", {0.5, 0.5, 0.5}},
                                {"particle_diameter_mm", 0.1},
                                {"particle_diameter_2_mm", 0.0},
                                {"fraction_2", 0.0},
                                {"packing", "random"},
                                {"bond_tolerance", 0.1},
                                {"beam_width_factor", width_factor},
                                {"diameter_mm", 140.0},
                                {"length_mm", 280.0},
                                {"hole_diameter_mm", 0.0}};
  return build_scene(scene, mat, 7);
}

void expect_bounds(const Model& m, const char* what) {
  SCOPED_TRACE(what);
  Adjacency adj;
  adj.build(m.particles.size(), m.beams);
  const double exact = exact_omega_rad_s(m, adj), bound = beam_frequency_bound_rad_s(m, adj);
  EXPECT_GE(bound, exact * (1 - 1e-12)) << "bound " << bound << " below exact " << exact;
  // Tight enough to be worth having: a bound far above ω_max would shrink every time step.
  EXPECT_LT(bound, 1.5 * exact) << "bound " << bound << ", exact " << exact;
}

TEST(FrequencyBound, BoundsTheExactOmegaOfSmallScenes) {
  const Material mat = verify::reference_material();
  expect_bounds(verify::fcc_block(2, 2, 2, 1e-4, mat), "FCC, w = d");
  expect_bounds(random_box(0.6), "random packing, w = 0.6 d, weak beams");
  expect_bounds(random_box(1.0), "random packing, w = d, weak beams");
  Model clamped = random_box(0.6);
  clamped.particles.inv_mass[3] = clamped.particles.inv_inertia[3] = 0;
  expect_bounds(clamped, "one particle clamped");
  expect_bounds(verify::two_particles(Vec3{0.6, 0.0, 0.8}, 1e-4, mat), "two particles");
}

TEST(FrequencyBound, StableTimestepSkipsLanczosOnlyBelowTheContactMode) {
  const Model m = random_box(0.6);
  Adjacency adj;
  adj.build(m.particles.size(), m.beams);
  // Without contacts the beams set the step: Lanczos runs and stays below the bound.
  const StableTimestep beams_only = stable_timestep(m, adj, 0.0);
  EXPECT_GT(beams_only.lanczos_iterations, 0);
  EXPECT_LE(beams_only.omega_beams_rad_s, beams_only.omega_beams_bound_rad_s);
  EXPECT_DOUBLE_EQ(beams_only.dt_crit_s, 2.0 / beams_only.omega_beams_rad_s);
  // A contact spring stiff enough that its mode lies above the bound: no Lanczos needed.
  const double m_min = 1.0 / *std::max_element(m.particles.inv_mass.begin(),
                                                m.particles.inv_mass.end());
  const double k_stiff = 1.01 * std::pow(beams_only.omega_beams_bound_rad_s, 2) * m_min / 12.0;
  const StableTimestep contact_bound = stable_timestep(m, adj, k_stiff);
  EXPECT_EQ(contact_bound.lanczos_iterations, 0);
  EXPECT_DOUBLE_EQ(contact_bound.dt_crit_s, 2.0 / contact_bound.omega_contact_rad_s);
  // Just below the bound Lanczos is needed again, though its estimate may still lose.
  const StableTimestep between = stable_timestep(m, adj, k_stiff / 1.03);
  EXPECT_GT(between.lanczos_iterations, 0);
  EXPECT_DOUBLE_EQ(between.dt_crit_s,
                   2.0 / std::max(between.omega_beams_rad_s, between.omega_contact_rad_s));
}

}  // namespace
