// The quiet mantle on a thin cylinder (disk) with a short borehole pulse: with a free mantle
// the wave's energy stays in the specimen, with the quiet mantle it leaves.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "engine/kernel/simulation.h"
#include "engine/kernel/stable_timestep.h"
#include "engine/loads/borehole_pressure.h"
#include "engine/loads/quiet_boundary.h"
#include "engine/loads/trivino_mohanty.h"
#include "engine/scene/scene_builder.h"
#include "engine/verify/test_models.h"

namespace brisance {
namespace {

struct MantleRun {
  double input_J = 0, absorbed_J = 0, left_J = 0;
};

MantleRun run_disk(bool quiet) {
  const double R = 10e-3, Rh = 1e-3, L = 2e-3, d = 0.5e-3;
  const nlohmann::json scene = {{"kind", "cylinder"},
                                {"size_mm", {1, 1, 1}},
                                {"particle_diameter_mm", d * 1e3},
                                {"particle_diameter_2_mm", 0.0},
                                {"fraction_2", 0.0},
                                {"packing", "fcc"},
                                {"bond_tolerance", 0.05},
                                {"beam_width_factor", 1.0},
                                {"diameter_mm", 2 * R * 1e3},
                                {"length_mm", L * 1e3},
                                {"hole_diameter_mm", 2 * Rh * 1e3}};
  Model m = build_scene(scene, verify::reference_material(), 1, nullptr);
  const double c = lattice_p_wave_speed_m_s(m);
  double mass = 0;
  for (std::size_t i = 0; i < m.particles.size(); ++i) mass += m.particles.mass(i);
  Adjacency adj;
  adj.build(m.particles.size(), m.beams);
  Simulation sim(
      m,
      {.dt_s = 0.5 * stable_timestep(m, adj, 0.0).dt_crit_s, .fracture = false, .contacts = false});
  BoreholeSettings b;
  b.hole_radius_m = Rh;
  b.stemming_m = 0;
  b.vod_m_s = 1e9;  // the whole wall at once: a cylindrical wave
  b.pulse_duration_s = 0.5e-6;
  auto bore =
      std::make_unique<BoreholePressure>(m.particles, b, RectangularPulse(1e6, 0.5e-6), 1e6);
  const BoreholePressure* bore_view = bore.get();
  sim.add_load(std::move(bore));
  const QuietBoundary* q_view = nullptr;
  if (quiet) {
    QuietMantleSettings s;
    s.outer_radius_m = R;
    s.length_m = L;
    s.impedance.bulk_density_kg_m3 = mass / (M_PI * (R * R - Rh * Rh) * L);
    s.impedance.p_wave_speed_m_s = c;
    auto q = std::make_unique<QuietBoundary>(QuietBoundary::mantle(m.particles, s));
    q_view = q.get();
    sim.add_load(std::move(q));
  }
  sim.start();
  // Long enough for the wave to reach the mantle and, when reflected, cross back to the hole.
  const double t_end = 3 * (R - Rh) / c;
  while (sim.time_s() < t_end) sim.step();
  MantleRun r;
  r.input_J = bore_view->work_J();
  r.absorbed_J = q_view ? -q_view->work_J() : 0.0;
  r.left_J = sim.energy().mechanical_J();
  std::printf(
      "[quiet mantle] %s: input %.3e J, absorbed %.3e J, left in the disk %.3e J (%.1f %%); %zu "
      "particles, "
      "%llu steps\n",
      quiet ? "quiet" : "free", r.input_J, r.absorbed_J, r.left_J, 100 * r.left_J / r.input_J,
      m.particles.size(), static_cast<unsigned long long>(sim.steps()));
  return r;
}

TEST(QuietBoundary, MantleLetsTheCylindricalWaveLeave) {
  const MantleRun free_run = run_disk(false), quiet_run = run_disk(true);
  EXPECT_GT(free_run.left_J / free_run.input_J, 0.95);  // no loss without the boundary
  EXPECT_LT(quiet_run.left_J / quiet_run.input_J, 0.25);
  EXPECT_NEAR((quiet_run.left_J + quiet_run.absorbed_J) / quiet_run.input_J, 1.0, 0.02);
}

}  // namespace
}  // namespace brisance
