// Borehole wall pressure: selection of the wall, total force, front arrival, stemming,
// post-peak pressure and the work it does.
#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "engine/common/error.h"
#include "engine/kernel/simulation.h"
#include "engine/loads/borehole_pressure.h"
#include "engine/loads/trivino_mohanty.h"
#include "engine/scene/scene_builder.h"
#include "engine/verify/test_models.h"
#include "tests/loads/load_fixtures.h"

namespace brisance {
namespace {

constexpr double kR = 5e-3, kD = 1e-3;    // hole radius, particle diameter
constexpr int kTheta = 32, kLayers = 40;  // 40 mm long

struct RingScene {
  ParticleStore p;
  std::vector<std::uint32_t> inner, outer;
  RingScene() {
    inner = test::add_rings(p, kR + 0.5 * kD, kTheta, kLayers, kD);
    outer = test::add_rings(p, kR + 3.5 * kD, 2 * kTheta, kLayers, kD);
  }
};

BoreholeSettings ring_settings() {
  BoreholeSettings s;
  s.hole_radius_m = kR;
  s.stemming_m = 10e-3;
  s.vod_m_s = 7300;
  s.pulse_duration_s = 1e-6;
  return s;
}

Vec3 force(const ParticleStore& p, std::uint32_t i) { return {p.fx[i], p.fy[i], p.fz[i]}; }
Vec3 radial(const ParticleStore& p, std::uint32_t i) {
  const double r = std::hypot(p.px[i], p.py[i]);
  return {p.px[i] / r, p.py[i] / r, 0};
}

TEST(BoreholePressure, WallIsTheFirstLayerAlongTheChargeNotTheStemming) {
  RingScene sc;
  const BoreholePressure load(sc.p, ring_settings(), RectangularPulse(1e6, 1e-6), 1e6);
  const std::set<std::uint32_t> wall(load.wall_particles().begin(), load.wall_particles().end());
  // Charge: z from 0 to 40 − 10 = 30 mm: the 30 layers with centres at 0.5 … 29.5 mm.
  EXPECT_EQ(wall.size(), static_cast<std::size_t>(30 * kTheta));
  for (std::uint32_t i : sc.inner) EXPECT_EQ(wall.count(i) == 1, sc.p.pz[i] < 30e-3) << sc.p.pz[i];
  for (std::uint32_t i : sc.outer) EXPECT_EQ(wall.count(i), 0u);
  EXPECT_NEAR(load.z_charge_end_m(), 30e-3, 1e-15);
  EXPECT_NEAR(load.wall_area_m2(), 2 * M_PI * kR * 30e-3, 1e-15);
}

TEST(BoreholePressure, TotalRadialForceIsPressureTimesWallArea) {
  RingScene sc;
  const double P = 85e6;
  BoreholeSettings s = ring_settings();
  s.pulse_duration_s = 1.0;  // constant pressure, all of the wall loaded after 30 mm / VOD
  BoreholePressure load(sc.p, s, RectangularPulse(P, 1.0), P);
  test::clear_forces(sc.p);
  load.apply(1e-3, sc.p);
  double radial_sum = 0;
  Vec3 net;
  for (std::uint32_t i = 0; i < sc.p.size(); ++i) {
    radial_sum += dot(force(sc.p, i), radial(sc.p, i));
    net += force(sc.p, i);
    // Every force is radial.
    EXPECT_NEAR(norm(force(sc.p, i) - dot(force(sc.p, i), radial(sc.p, i)) * radial(sc.p, i)), 0.0,
                1e-9);
  }
  const double expected = P * 2 * M_PI * kR * 30e-3;
  EXPECT_NEAR(radial_sum / expected, 1.0, 1e-12);
  EXPECT_LT(norm(net), 1e-10 * expected);  // full rings: the forces cancel
  // One particle's share is the equal tributary area.
  EXPECT_NEAR(dot(force(sc.p, sc.inner[0]), radial(sc.p, sc.inner[0])),
              P * load.tributary_area_m2(), 1e-9 * P * load.tributary_area_m2());
}

TEST(BoreholePressure, FrontArrivesAtVodAndEachHeightIsLoadedForThePulseDuration) {
  RingScene sc;
  const BoreholeSettings s = ring_settings();
  BoreholePressure load(sc.p, s, RectangularPulse(1e6, 1e-6), 1e6);
  for (double t = 0; t < 6e-6; t += 0.05e-6) {
    test::clear_forces(sc.p);
    load.apply(t, sc.p);
    for (std::uint32_t i : sc.inner) {
      const double t_arr = sc.p.pz[i] / s.vod_m_s;  // rear face at z = 0
      const bool loaded = sc.p.pz[i] < 30e-3 && t >= t_arr && t < t_arr + s.pulse_duration_s;
      const double fr = dot(force(sc.p, i), radial(sc.p, i));
      if (std::abs(t - t_arr) < 1e-12 || std::abs(t - t_arr - s.pulse_duration_s) < 1e-12) continue;
      if (loaded)
        EXPECT_GT(fr, 0) << "z " << sc.p.pz[i] << " t " << t;
      else
        EXPECT_EQ(fr, 0) << "z " << sc.p.pz[i] << " t " << t;
    }
  }
  EXPECT_NEAR(load.arrival_time_s(14.6e-3), 2e-6, 1e-15);
  EXPECT_NEAR(load.arrival_time_s(35e-3), 30e-3 / 7300, 1e-15);  // clamped to the charge end
}

TEST(BoreholePressure, StemmingIsNeverLoaded) {
  RingScene sc;
  BoreholeSettings s = ring_settings();
  s.post_fraction = 0.05;
  s.post_scope = PostPeakScope::borehole_wall;
  BoreholePressure load(sc.p, s, TrivinoMohanty(), 85e6);
  for (double t = 0; t < 50e-6; t += 0.1e-6) {
    test::clear_forces(sc.p);
    load.apply(t, sc.p);
    for (std::uint32_t i = 0; i < sc.p.size(); ++i)
      if (sc.p.pz[i] > 30e-3 || std::hypot(sc.p.px[i], sc.p.py[i]) > kR + kD) {
        ASSERT_EQ(norm(force(sc.p, i)), 0.0) << "z " << sc.p.pz[i] << " t " << t;
      }
  }
}

TEST(BoreholePressure, PostPeakPushesAllParticlesOutwardForItsDuration) {
  RingScene sc;
  BoreholeSettings s = ring_settings();
  s.post_fraction = 0.02;
  s.post_duration_s = 30e-6;
  const double P = 85e6, P_post = 0.02 * P;
  BoreholePressure load(sc.p, s, RectangularPulse(P, 1e-6), P);
  // Particle in the outer ring, 20 mm up: front at 20/7300 s, pulse ends 1 µs later.
  std::uint32_t probe = sc.outer[0];
  for (std::uint32_t i : sc.outer)
    if (std::abs(sc.p.pz[i] - 20.5e-3) < 1e-9) {
      probe = i;
      break;
    }
  const double t0 = sc.p.pz[probe] / s.vod_m_s + s.pulse_duration_s;
  const double area = M_PI * 0.25 * kD * kD;
  for (double t : {t0 - 0.1e-6, t0 + 0.1e-6, t0 + 29.9e-6, t0 + 30.1e-6}) {
    test::clear_forces(sc.p);
    load.apply(t, sc.p);
    const bool on = t > t0 && t < t0 + s.post_duration_s;
    EXPECT_NEAR(dot(force(sc.p, probe), radial(sc.p, probe)), on ? P_post * area : 0.0,
                1e-9 * P_post * area)
        << t;
  }
  // The stemming region is pushed too, timed by the charge end (fresh load: time runs forward).
  BoreholePressure again(sc.p, s, RectangularPulse(P, 1e-6), P);
  std::uint32_t top = sc.outer.back();
  test::clear_forces(sc.p);
  again.apply(30e-3 / s.vod_m_s + 1e-6 + 1e-6, sc.p);
  EXPECT_NEAR(dot(force(sc.p, top), radial(sc.p, top)), P_post * area, 1e-9 * P_post * area);
}

TEST(BoreholePressure, PostPeakOnTheWallOnlyWhenAsked) {
  RingScene sc;
  BoreholeSettings s = ring_settings();
  s.post_fraction = 0.06;
  s.post_scope = PostPeakScope::borehole_wall;
  const double P = 35e6;
  BoreholePressure load(sc.p, s, RectangularPulse(P, 1e-6), P);
  test::clear_forces(sc.p);
  const double t = 30e-3 / s.vod_m_s + 2e-6;  // the whole wall is in its post-peak phase
  load.apply(t, sc.p);
  double wall_sum = 0, elsewhere = 0;
  for (std::uint32_t i = 0; i < sc.p.size(); ++i) {
    const double fr = dot(force(sc.p, i), radial(sc.p, i));
    (std::hypot(sc.p.px[i], sc.p.py[i]) < kR + kD ? wall_sum : elsewhere) += fr;
  }
  EXPECT_NEAR(wall_sum / (0.06 * P * load.wall_area_m2()), 1.0, 1e-12);
  EXPECT_EQ(elsewhere, 0.0);
}

TEST(BoreholePressure, WorkEqualsKineticEnergyOfFreeWallParticles) {
  // Free particles (no beams, no contacts, no damping) pushed by the load through the real
  // Simulation: the trapezoidal work must equal the kinetic energy once the forces are off.
  Model m;
  m.material = verify::reference_material();
  test::add_rings(m.particles, kR + 0.5 * kD, kTheta, kLayers, kD);
  verify::set_section(m, kD);
  BoreholeSettings s = ring_settings();
  s.post_fraction = 0.01;
  s.post_duration_s = 5e-6;
  Simulation sim(m, {.dt_s = 2e-8, .fracture = false, .contacts = false});
  auto load = std::make_unique<BoreholePressure>(m.particles, s, TrivinoMohanty(), 85e6);
  const BoreholePressure* view = load.get();
  sim.add_load(std::move(load));
  sim.start();
  while (sim.time_s() < 14e-6) sim.step();
  const double ke = test::kinetic_energy_J(m.particles);
  EXPECT_GT(view->work_J(), 0);
  EXPECT_NEAR(view->work_J() / ke, 1.0, 1e-9);
  EXPECT_LT(sim.energy().balance_error, 1e-9);
}

TEST(BoreholePressure, FindsTheWallOfABuiltCylinder) {
  const nlohmann::json scene = {{"kind", "cylinder"},          {"size_mm", {1, 1, 1}},
                                {"particle_diameter_mm", 1.0}, {"particle_diameter_2_mm", 0.0},
                                {"fraction_2", 0.0},           {"packing", "fcc"},
                                {"bond_tolerance", 0.05},      {"beam_width_factor", 1.0},
                                {"diameter_mm", 24.0},         {"length_mm", 12.0},
                                {"hole_diameter_mm", 6.0}};
  const Model m = build_scene(scene, verify::reference_material(), 1, nullptr);
  BoreholeSettings s;
  s.hole_radius_m = 3e-3;
  s.stemming_m = 2e-3;
  s.z_rear_m = 0;
  s.z_front_m = 12e-3;
  const double P = 1e6;
  s.pulse_duration_s = 1;
  BoreholePressure load(m.particles, s, RectangularPulse(P, 1), P);
  ParticleStore p = m.particles;
  test::clear_forces(p);
  load.apply(1e-3, p);
  ASSERT_GT(load.wall_particles().size(), 20u);
  double radial_sum = 0;
  for (std::uint32_t i : load.wall_particles()) {
    const double rho = std::hypot(p.px[i], p.py[i]);
    EXPECT_LT(rho, 3e-3 + 1e-3);
    EXPECT_GE(rho, 3e-3 + 0.5e-3 - 1e-9);  // spheres lie wholly outside the hole
    radial_sum += dot(force(p, i), radial(p, i));
  }
  // Every particle touching the hole (surface within a tenth of a diameter) is a wall particle.
  const std::set<std::uint32_t> wall(load.wall_particles().begin(), load.wall_particles().end());
  for (std::uint32_t i = 0; i < p.size(); ++i)
    if (std::hypot(p.px[i], p.py[i]) - p.radius[i] < 3e-3 + 0.1e-3 && p.pz[i] <= 10e-3) {
      EXPECT_EQ(wall.count(i), 1u);
    }
  EXPECT_NEAR(radial_sum / (P * 2 * M_PI * 3e-3 * (10e-3)), 1.0, 1e-9);
}

TEST(BoreholePressure, RejectsBadSettingsNamingTheField) {
  RingScene sc;
  auto field_of = [&](BoreholeSettings s) {
    try {
      BoreholePressure b(sc.p, s, RectangularPulse(1e6), 1e6);
    } catch (const InputError& e) {
      return e.pointer();
    }
    return std::string("no error");
  };
  BoreholeSettings s = ring_settings();
  s.vod_m_s = 0;
  EXPECT_EQ(field_of(s), "/load/vod_m_s");
  s = ring_settings();
  s.stemming_m = 50e-3;
  EXPECT_EQ(field_of(s), "/load/stemming_m");
  s = ring_settings();
  s.hole_radius_m = 20e-3;  // no particle near that wall
  EXPECT_EQ(field_of(s), "/load/hole_radius_m");
  s = ring_settings();
  s.post_fraction = 2;
  EXPECT_EQ(field_of(s), "/load/post_fraction");
}

}  // namespace
}  // namespace brisance
