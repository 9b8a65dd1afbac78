// The disk scene (Paper I's FEM disks): one triangular layer held in its plane, loaded by the
// borehole pressure at once, and its end-face measures (radial cracks at the mantle, crushed
// zone). The three-pressure comparison with Paper I is the Slow test at the end.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <numbers>

#include "engine/api/disk_analysis.h"
#include "engine/api/load_factory.h"
#include "engine/api/run_job.h"
#include "engine/common/error.h"
#include "engine/io/job_schema.h"
#include "engine/kernel/stable_timestep.h"
#include "engine/scene/scene_builder.h"
#include "scene_fixtures.h"

namespace brisance {
namespace {

using json = nlohmann::json;
constexpr double kPi = std::numbers::pi;

json disk_scene(double diameter_mm, double hole_mm, double d_mm) {
  json s = test::default_scene();
  s["kind"] = "disk";
  s["diameter_mm"] = diameter_mm;
  s["hole_diameter_mm"] = hole_mm;
  s["particle_diameter_mm"] = d_mm;
  s["packing"] = "fcc";
  return s;
}

TEST(DiskScene, OneTriangularLayerInTheAnnulus) {
  const double D = 40, H = 6, d = 1;
  SceneSummary summary;
  const Model m = build_scene(disk_scene(D, H, d), Material{}, 1, &summary);
  const ParticleStore& p = m.particles;
  ASSERT_GT(p.size(), 100u);
  std::vector<int> beams_of(p.size(), 0);
  for (std::size_t b = 0; b < m.beams.size(); ++b) {
    ++beams_of[m.beams.i[b]];
    ++beams_of[m.beams.j[b]];
    EXPECT_NEAR(m.beams.rest_length[b], d * 1e-3, 1e-9);  // six neighbours at one diameter
    EXPECT_NEAR(m.beams.az[b], 0.0, 1e-12);               // all in the plane
  }
  int interior = 0, six = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    EXPECT_DOUBLE_EQ(p.pz[i], 0.5e-3 * d);
    const double rho = std::hypot(p.px[i], p.py[i]);
    EXPECT_GE(rho, 0.5e-3 * (H + d) - 1e-12);
    EXPECT_LE(rho, 0.5e-3 * (D - d) + 1e-12);
    if (rho > 0.5e-3 * H + 2e-3 * d && rho < 0.5e-3 * D - 2e-3 * d) {
      ++interior;
      six += beams_of[i] == 6;
    }
  }
  EXPECT_EQ(six, interior);
  // Site density of the triangular lattice, 2/(√3 d²), over the centres' annulus.
  const double expect = 2 / (std::sqrt(3.0) * d * d) * kPi * (std::pow(0.5 * (D - d), 2) - std::pow(0.5 * (H + d), 2));
  EXPECT_NEAR(static_cast<double>(p.size()), expect, 0.02 * expect);
  const SceneEstimate e = estimate_scene(disk_scene(D, H, d));
  EXPECT_NEAR(static_cast<double>(e.particles), static_cast<double>(p.size()), 0.03 * p.size());
  EXPECT_NEAR(static_cast<double>(e.beams), static_cast<double>(m.beams.size()), 0.05 * m.beams.size());
  // Only the rims see contacts at first: the faces of a held slab are not free surfaces.
  EXPECT_LT(summary.free_surface_particles, p.size() / 3);
}

TEST(DiskScene, RefusesWhatOneLayerCannotBe) {
  json s = disk_scene(40, 6, 1);
  s["packing"] = "random";
  try {
    build_scene(s, Material{}, 1);
    FAIL() << "random packing accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.pointer(), "/scene/packing");
  }
  s = disk_scene(40, 40, 1);
  EXPECT_THROW(build_scene(s, Material{}, 1), InputError);
  json job = {{"scene", disk_scene(40, 0, 1)}, {"load", {{"kind", "borehole"}}}};
  try {
    validate_job(job);
    FAIL() << "borehole without a hole accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.pointer(), "/load/kind");
  }
  job["scene"]["hole_diameter_mm"] = 6;
  job["scene"]["quiet_mantle"] = true;
  EXPECT_NO_THROW(validate_job(job));
}

json small_disk_job(double P_MPa, double t_end_us) {
  return {{"name", "small disk"},
          {"scene", {{"kind", "disk"}, {"diameter_mm", 40}, {"hole_diameter_mm", 6},
                     {"particle_diameter_mm", 1}, {"packing", "fcc"}, {"quiet_mantle", true}}},
          {"load", {{"kind", "borehole"}, {"P_peak_MPa", P_MPa}}},
          {"run", {{"t_end_us", t_end_us}}},
          {"analysis", {{"fit", "none"}}}};
}

// The constraint keeps the slab flat even when something pushes it out of plane: here an
// initial out-of-plane velocity and spin on every particle, and the blast itself.
TEST(DiskScene, HeldInItsPlane) {
  const json job = validate_job(small_disk_job(85, 1));
  Material mat;
  Model model = build_scene(job["scene"], mat, 1);
  for (std::size_t i = 0; i < model.particles.size(); ++i) {
    model.particles.vz[i] = (i % 2 ? 1.0 : -1.0);
    model.particles.wx[i] = 3.0;
    model.particles.wy[i] = -2.0;
  }
  Adjacency adj;
  adj.build(model.particles.size(), model.beams);
  const ContactParameters cp = ContactParameters::from(mat, 1e-3);
  SimulationSettings settings;
  settings.dt_s = 0.5 * stable_timestep(model, adj, cp.stiffness_N_m, cp.damping_ratio).dt_crit_s;
  Simulation sim(model, settings);
  add_job_loads(job, model, sim);
  const double z0 = model.particles.pz[0];
  for (int k = 0; k < 300; ++k) sim.step();
  EXPECT_GT(sim.broken_beams(), 0u);
  double max_dz = 0, max_vz = 0, max_w_inplane = 0, max_wz = 0, max_vxy = 0;
  for (std::size_t i = 0; i < model.particles.size(); ++i) {
    max_dz = std::max(max_dz, std::abs(model.particles.pz[i] - z0));
    max_vz = std::max(max_vz, std::abs(model.particles.vz[i]));
    max_w_inplane = std::max({max_w_inplane, std::abs(model.particles.wx[i]), std::abs(model.particles.wy[i])});
    max_wz = std::max(max_wz, std::abs(model.particles.wz[i]));
    max_vxy = std::max(max_vxy, std::hypot(model.particles.vx[i], model.particles.vy[i]));
  }
  // The first step's drift used the initial v_z: at most dt·1 m/s, then nothing more.
  EXPECT_LE(max_dz, settings.dt_s * 1.0 * (1 + 1e-9));
  EXPECT_EQ(max_vz, 0.0);
  EXPECT_EQ(max_w_inplane, 0.0);
  EXPECT_GT(max_vxy, 0.0);  // in-plane motion is free
  EXPECT_GT(max_wz, 0.0);   // and so is rotation about z
  // The removed kinetic energy is booked (negative work), so the balance still closes.
  EXPECT_LT(sim.energy().balance_error, 0.1);
}

// 20 MPa: a Ø40 mm disk is too small for the lab pressures (85 MPa breaks it through).
TEST(DiskScene, SmallBlastThroughRunJob) {
  const json r = run_job(small_disk_job(20, 12));
  ASSERT_EQ(r["status"], "succeeded");
  ASSERT_TRUE(r.contains("disk"));
  const json& d = r["disk"];
  EXPECT_GT(r["broken_beams"].get<std::uint64_t>(), 0u);
  EXPECT_GE(d["crushed_zone_diameter_mm"].get<double>(), 6.0);
  EXPECT_LT(d["crushed_zone_diameter_mm"].get<double>(), 40.0);
  EXPECT_GE(d["radial_cracks_at_mantle"].get<int>(), 0);
  EXPECT_EQ(r["replicas"][0]["disk"], d);
  // The pressure acts at once on the whole wall: its work is there from the first µs.
  EXPECT_GT(r["energy"]["external_work_J"].get<double>(), 0.0);
  std::printf("[small disk 20 MPa, 12 us] %llu particles, %llu broken, crushed %.2f mm, "
              "%d radial cracks at the mantle\n",
              static_cast<unsigned long long>(r["scene"]["particles"].get<std::uint64_t>()),
              static_cast<unsigned long long>(r["broken_beams"].get<std::uint64_t>()),
              d["crushed_zone_diameter_mm"].get<double>(), d["radial_cracks_at_mantle"].get<int>());
}

// The measures on damage drawn by hand: three straight radial cuts and a broken core.
TEST(DiskAnalysis, CountsCutsAndCrushedZoneOfKnownDamage) {
  const double D = 60, H = 6, d = 1;
  Model m = build_scene(disk_scene(D, H, d), Material{}, 1);
  const std::vector<BeamEnds> initial = beam_ends(m.beams);
  const std::vector<double> x0 = m.particles.px, y0 = m.particles.py;
  const DiskGeometry g{0.5e-3 * D, 0.5e-3 * H, 1e-3 * d};
  auto wrap = [](double a) { return std::remainder(a, 2 * kPi); };
  const double cuts[] = {0.3, 0.3 + 2 * kPi / 3, 0.3 + 4 * kPi / 3};
  const double core_m = 8e-3;  // crushed radius drawn: 8 mm → diameter 16 mm
  for (std::size_t b = 0; b < m.beams.size(); ++b) {
    const std::uint32_t i = m.beams.i[b], j = m.beams.j[b];
    const double mx = 0.5 * (x0[i] + x0[j]), my = 0.5 * (y0[i] + y0[j]);
    if (std::hypot(mx, my) < core_m) m.beams.intact[b] = 0;
    for (double c : cuts) {
      const double a = wrap(std::atan2(y0[i], x0[i]) - c), e = wrap(std::atan2(y0[j], x0[j]) - c);
      if (a * e < 0 && std::abs(a) < 1 && std::abs(e) < 1) m.beams.intact[b] = 0;
    }
  }
  m.beams.compact();
  const DiskMeasures got = measure_disk(x0, y0, initial, m.beams, g);
  EXPECT_EQ(got.radial_cracks_at_mantle, 3);
  EXPECT_FALSE(got.saturated);
  EXPECT_LE(got.cracked_sectors, 9);
  EXPECT_NEAR(got.crushed_zone_diameter_m, 2 * core_m, 2e-3 * d);
  // Intact disk: nothing.
  const Model fresh = build_scene(disk_scene(D, H, d), Material{}, 1);
  const DiskMeasures none = measure_disk(x0, y0, initial, fresh.beams, g);
  EXPECT_EQ(none.radial_cracks_at_mantle, 0);
  EXPECT_DOUBLE_EQ(none.crushed_zone_diameter_m, 2 * g.hole_radius_m);
}

// Paper I's FEM disks at 35 / 85 / 166 MPa: more radial cracks at the mantle and a larger
// crushed zone with pressure (Tables 4–5: crushed zone 12 / 14 / 36 mm, 5 / 15 / 30 crack tips
// at the periphery). The full example, so minutes.
TEST(DiskSlow, ThreePressuresOrderAsPaperI) {
  std::ifstream in(std::string(BRISANCE_SOURCE_DIR) + "/examples/disk.json");
  json job = json::parse(in);
  job.erase("output");
  job["analysis"] = {{"fit", "none"}};
  std::vector<double> crushed, cracks;
  for (double P : {35.0, 85.0, 166.0}) {
    job["load"]["P_peak_MPa"] = P;
    RunControl c;
    c.threads = 2;
    const json r = run_job(job, c);
    ASSERT_EQ(r["status"], "succeeded");
    crushed.push_back(r["disk"]["crushed_zone_diameter_mm"].get<double>());
    cracks.push_back(r["disk"]["radial_cracks_at_mantle"].get<int>());
    std::printf("[disk %g MPa] crushed zone %.1f mm, %g radial cracks at the mantle, %llu broken, "
                "%.0f s\n", P, crushed.back(), cracks.back(),
                static_cast<unsigned long long>(r["broken_beams"].get<std::uint64_t>()),
                r["timing"]["wall_s"].get<double>());
  }
  EXPECT_LE(crushed[0], crushed[1]);
  EXPECT_LT(crushed[0], crushed[2]);
  EXPECT_LE(cracks[0], cracks[2]);
}

}  // namespace
}  // namespace brisance
