// Crack-flank pressure, confinement and the returning waves of the crack cube.
#include <gtest/gtest.h>

#include <cmath>

#include "engine/common/error.h"
#include "engine/loads/crack_pressure.h"
#include "engine/verify/test_models.h"
#include "tests/loads/load_fixtures.h"

namespace brisance {
namespace {

constexpr double kD = 1e-4;

struct Cube {
  Model m = verify::fcc_block(6, 6, 6, kD, verify::reference_material());
  CrackCubeFaces faces;
  double crack_area_m2 = 0;
  Cube() {
    const ParticleStore& p = m.particles;
    const double a = kD * std::sqrt(2.0), side = 6 * a;
    // Edge crack in the mid-plane z = side/2 from the face x = 0, half way through in x,
    // the whole width in y: the layers just above and below form the flanks.
    const double zc = 0.5 * side;
    double zab = 1e300, zbe = -1e300;
    for (std::size_t i = 0; i < p.size(); ++i) {
      if (p.pz[i] > zc)
        zab = std::min(zab, p.pz[i]);
      else
        zbe = std::max(zbe, p.pz[i]);
    }
    for (std::uint32_t i = 0; i < p.size(); ++i) {
      if (p.px[i] > 0.5 * side) continue;
      if (std::abs(p.pz[i] - zab) < 1e-9) faces.flank_a.particles.push_back(i);
      if (std::abs(p.pz[i] - zbe) < 1e-9) faces.flank_b.particles.push_back(i);
    }
    crack_area_m2 = 0.5 * side * side;
    faces.flank_a.area_m2 = faces.flank_b.area_m2 = crack_area_m2;
    faces.flank_a.outward_normal = {0, 0, -1};  // the upper flank faces down into the gap
    faces.flank_b.outward_normal = {0, 0, 1};
    faces.top = box_face(p, 2, true, 0.25 * kD);
    faces.bottom = box_face(p, 2, false, 0.25 * kD);
    faces.front = box_face(p, 0, true, 0.25 * kD);  // ahead of the crack tip
    faces.rear = box_face(p, 0, false, 0.25 * kD);  // the crack mouth face
  }
};

Vec3 sum_force(const ParticleStore& p, const std::vector<std::uint32_t>& ids) {
  Vec3 s;
  for (std::uint32_t i : ids) s += Vec3{p.fx[i], p.fy[i], p.fz[i]};
  return s;
}

TEST(CrackPressure, BoxFaceSelectsOneLayerWithItsArea) {
  Cube c;
  const ParticleStore& p = c.m.particles;
  ASSERT_FALSE(c.faces.top.particles.empty());
  double zmax = -1e300;
  for (std::size_t i = 0; i < p.size(); ++i) zmax = std::max(zmax, p.pz[i]);
  for (std::uint32_t i : c.faces.top.particles) EXPECT_NEAR(p.pz[i], zmax, 1e-12);
  EXPECT_EQ(c.faces.top.outward_normal.z, 1.0);
  EXPECT_EQ(c.faces.bottom.outward_normal.z, -1.0);
  EXPECT_EQ(c.faces.rear.outward_normal.x, -1.0);
  EXPECT_GT(c.faces.top.area_m2, 0.8 * std::pow(6 * kD * std::sqrt(2.0), 2));
}

TEST(CrackPressure, FlanksArePushedApartWithPressureTimesCrackArea) {
  Cube c;
  CrackPressureSettings s;  // P_app 5 MPa for 8 µs, p0 = 0
  const std::vector<std::uint32_t> a = c.faces.flank_a.particles, b = c.faces.flank_b.particles;
  CrackPressure load(s, c.faces);
  ParticleStore& p = c.m.particles;
  test::clear_forces(p);
  load.apply(1e-6, p);
  const double F = s.P_app_Pa * c.crack_area_m2;
  const Vec3 fa = sum_force(p, a), fb = sum_force(p, b);
  EXPECT_NEAR(fa.z / F, 1.0, 1e-12);   // upper flank pushed up
  EXPECT_NEAR(fb.z / F, -1.0, 1e-12);  // lower flank pushed down
  EXPECT_EQ(fa.x, 0.0);
  EXPECT_EQ(fa.y, 0.0);
  // Nothing else is loaded with p0 = 0.
  Vec3 all = sum_force(p, c.faces.top.particles);
  EXPECT_EQ(norm(all), 0.0);
  // Off after 8 µs.
  test::clear_forces(p);
  load.apply(8e-6, p);
  EXPECT_EQ(norm(sum_force(p, a)), 0.0);
}

TEST(CrackPressure, ConfinementSignFollowsP0) {
  for (double p0 : {-0.2, 0.15}) {
    Cube c;
    CrackPressureSettings s;
    s.p0 = p0;
    const SurfaceFace top = c.faces.top, bottom = c.faces.bottom;
    CrackPressure load(s, c.faces);
    ParticleStore& p = c.m.particles;
    for (double t : {0.0, 5e-6, 50e-6}) {  // confinement acts for the whole run
      test::clear_forces(p);
      load.apply(t, p);
      // Tension-positive P_conf: the face force is P_conf · A · n_out.
      const double F = p0 * s.P_app_Pa * top.area_m2;
      EXPECT_NEAR(sum_force(p, top.particles).z / F, 1.0, 1e-12) << p0;
      EXPECT_NEAR(sum_force(p, bottom.particles).z / -F, 1.0, 1e-12) << p0;
    }
    EXPECT_EQ(load.P_conf_Pa(), p0 * s.P_app_Pa);
  }
}

TEST(CrackPressure, ReturningWavesActInTheirWindowsOnly) {
  Cube c;
  CrackPressureSettings s;
  s.returning_compressive = true;
  s.returning_tensile = true;
  const SurfaceFace front = c.faces.front, rear = c.faces.rear;
  CrackPressure load(s, c.faces);
  ParticleStore& p = c.m.particles;
  const double Ff = s.P_app_Pa * front.area_m2, Fr = s.P_app_Pa * rear.area_m2;
  // Time runs forward, as in a simulation (a closed window stays closed). Front face:
  // compression (force −x, into the cube) from 4 to 8 µs. Rear face: a compressive pulse
  // (force +x) for 0.5 µs from 4 µs. The crack-mouth face also holds flank particles; their
  // force is along z and does not enter the x sums.
  struct Expect {
    double t_s, front, rear;  // expected x force / (P_app × face area)
  };
  for (const Expect e : {Expect{3.99e-6, 0, 0}, Expect{4.0e-6, -1, 1}, Expect{4.2e-6, -1, 1},
                         Expect{4.5e-6, -1, 0}, Expect{7.99e-6, -1, 0}, Expect{8.0e-6, 0, 0}}) {
    test::clear_forces(p);
    load.apply(e.t_s, p);
    EXPECT_NEAR(sum_force(p, front.particles).x / Ff, e.front, 1e-12) << e.t_s;
    EXPECT_NEAR(sum_force(p, rear.particles).x / Fr, e.rear, 1e-12) << e.t_s;
  }
}

TEST(CrackPressure, WorkEqualsKineticEnergyOfFreeFlanks) {
  Cube c;
  c.m.beams = BeamStore{};  // free particles: the work must show up as kinetic energy
  CrackPressureSettings s;
  s.duration_s = 0.2e-6;
  CrackPressure load(s, c.faces);
  ParticleStore& p = c.m.particles;
  test::integrate_free(p, load, 1e-9, 400);
  EXPECT_GT(load.work_J(), 0);
  // The forces switch on at t = 0, which leaves velocity Verlet's dt²/8m·|F_0|² (~1e-5 here).
  EXPECT_NEAR(load.work_J() / test::kinetic_energy_J(p), 1.0, 1e-4);
}

TEST(CrackPressure, RejectsMissingFacesNamingTheField) {
  Cube c;
  CrackPressureSettings s;
  s.returning_tensile = true;
  c.faces.rear = {};
  try {
    CrackPressure load(s, c.faces);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.pointer(), "/load/returning_tensile");
  }
  CrackPressureSettings bad;
  bad.p0 = -3;
  EXPECT_THROW(CrackPressure(bad, Cube().faces), InputError);
}

}  // namespace
}  // namespace brisance

namespace brisance {
namespace {

// A face particle that has lost every beam is a chip, not the body: the confinement stops
// pushing it (within a few calls); one that lost only some beams still carries its share.
TEST(SurfacePressure, ReleasesFaceParticlesThatLostAllTheirBeams) {
  Cube c;
  ParticleStore& p = c.m.particles;
  BeamStore& beams = c.m.beams;
  const std::vector<std::uint32_t> top = c.faces.top.particles;
  ASSERT_GE(top.size(), 3u);
  const std::uint32_t chip = top[0], cracked = top[1], whole = top[2];
  bool cracked_kept_one = false;
  for (std::size_t e = 0; e < beams.size(); ++e) {
    const bool at_chip = beams.i[e] == chip || beams.j[e] == chip;
    const bool at_cracked = beams.i[e] == cracked || beams.j[e] == cracked;
    if (at_chip) beams.intact[e] = 0;
    if (at_cracked && !at_chip) {
      if (cracked_kept_one) beams.intact[e] = 0;
      cracked_kept_one = true;
    }
  }
  ASSERT_TRUE(cracked_kept_one);
  p.tag[chip] |= tag::lost_beam;
  p.tag[cracked] |= tag::lost_beam;
  CrackPressureSettings s;
  s.p0 = -0.2;  // compression on top and bottom
  CrackPressure load(s, c.faces, &beams);
  for (int call = 0; call < 40; ++call) {
    test::clear_forces(p);
    load.apply(1e-7 * call, p);
  }
  const double share = 0.2 * s.P_app_Pa * c.faces.top.area_m2 / top.size();
  EXPECT_EQ(p.fz[chip], 0.0);
  EXPECT_NEAR(p.fz[cracked], -share, 1e-12 * share);
  EXPECT_NEAR(p.fz[whole], -share, 1e-12 * share);
  EXPECT_EQ(load.surfaces().detached_count(), 1u);

  // Without the body the chip is pushed like any face particle.
  CrackPressure blind(s, c.faces);
  test::clear_forces(p);
  for (int call = 0; call < 40; ++call) blind.apply(1e-7 * call, p);
  EXPECT_LT(p.fz[chip], 0.0);
}

}  // namespace
}  // namespace brisance
