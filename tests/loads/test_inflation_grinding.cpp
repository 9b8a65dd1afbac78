// Inflation and grinding body forces: directions, magnitudes, linear growth and work.
#include <gtest/gtest.h>

#include <cmath>

#include "engine/loads/grinding.h"
#include "engine/loads/inflation.h"
#include "tests/loads/load_fixtures.h"

namespace brisance {
namespace {

constexpr double kD = 1e-3;

ParticleStore rings() {
  ParticleStore p;
  test::add_rings(p, 3e-3, 12, 6, kD);
  test::add_rings(p, 8e-3, 30, 6, kD);
  return p;
}

Vec3 force(const ParticleStore& p, std::size_t i) { return {p.fx[i], p.fy[i], p.fz[i]}; }

TEST(Inflation, RadialOutwardAndGrowingLinearlyPerUnitMass) {
  ParticleStore p = rings();
  InflationSettings s;
  s.rate_m_per_s3 = 2e9;
  Inflation load(p, s);
  for (double t : {1e-6, 3e-6}) {
    test::clear_forces(p);
    load.apply(t, p);
    for (std::size_t i = 0; i < p.size(); ++i) {
      const Vec3 f = force(p, i);
      const double rho = std::hypot(p.px[i], p.py[i]);
      const Vec3 r{p.px[i] / rho, p.py[i] / rho, 0};
      EXPECT_NEAR(dot(f, r), p.mass(i) * s.rate_m_per_s3 * t,
                  1e-12 * p.mass(i) * s.rate_m_per_s3 * t);
      EXPECT_NEAR(norm(f - dot(f, r) * r), 0.0, 1e-15);
    }
  }
  test::clear_forces(p);
  load.apply(0, p);
  EXPECT_EQ(norm(force(p, 0)), 0.0);
}

TEST(Inflation, WorkEqualsKineticEnergy) {
  ParticleStore p = rings();
  Inflation load(p, {.rate_m_per_s3 = 1e12});
  test::integrate_free(p, load, 1e-8, 300);
  EXPECT_GT(load.work_J(), 0);
  // Velocity Verlet's kinetic energy differs from the trapezoidal work by dt²/8m (|F_n|² − |F_0|²).
  double residual = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double f = p.mass(i) * 1e12 * 300 * 1e-8;
    residual += 1e-16 / (8 * p.mass(i)) * f * f;
  }
  EXPECT_NEAR(test::kinetic_energy_J(p) - residual, load.work_J(), 1e-9 * load.work_J());
}

TEST(Grinding, AxialCompressionTowardsTheMidPlaneAndClockwiseTorsion) {
  ParticleStore p = rings();  // z from 0.5 to 5.5 mm: mid-plane at 3 mm (particles' extent)
  GrindingSettings s;
  s.axial_rate_m_per_s3 = 1e9;
  s.tangential_rate_m_per_s3 = 3e9;
  s.torsion = GrindingTorsion::uniform;
  Grinding load(p, s);
  EXPECT_NEAR(load.z_mid_m(), 3e-3, 1e-15);
  for (double t : {1e-6, 2e-6}) {
    test::clear_forces(p);
    load.apply(t, p);
    for (std::size_t i = 0; i < p.size(); ++i) {
      const Vec3 f = force(p, i);
      const double m = p.mass(i);
      const Vec3 r{p.px[i], p.py[i], 0};
      // Axial: towards the mid-plane with m · rate · t.
      EXPECT_NEAR(f.z, (p.pz[i] > 3e-3 ? -1 : 1) * m * s.axial_rate_m_per_s3 * t,
                  1e-9 * m * 1e9 * t);
      // Tangential: perpendicular to r, magnitude m · rate · t, clockwise seen from +z.
      const Vec3 ft{f.x, f.y, 0};
      EXPECT_NEAR(dot(ft, r), 0.0, 1e-12 * norm(ft) * norm(r));
      EXPECT_NEAR(norm(ft), m * s.tangential_rate_m_per_s3 * t, 1e-9 * m * 3e9 * t);
      EXPECT_LT(cross(r, ft).z, 0.0);
    }
  }
}

TEST(Grinding, OppositeHalvesTwistAgainstEachOtherWithoutNetTorque) {
  ParticleStore p = rings();
  // One more ring above the mid-plane, farther out: the halves are no longer alike.
  test::add_rings(p, 6e-3, 24, 1, 1e-3);
  for (std::size_t i = p.size() - 24; i < p.size(); ++i) p.pz[i] = 5.0e-3;
  GrindingSettings s;
  s.axial_rate_m_per_s3 = 0;
  s.tangential_rate_m_per_s3 = 2e9;
  Grinding load(p, s);
  EXPECT_GT(load.lower_half_weight(), 1.0);
  test::clear_forces(p);
  load.apply(1e-6, p);
  double torque = 0, upper = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double tz = p.px[i] * p.fy[i] - p.py[i] * p.fx[i];
    torque += tz;
    const double dz = p.pz[i] - load.z_mid_m();
    if (dz > 0) {
      EXPECT_LT(tz, 0.0) << i;  // clockwise above
      upper += tz;
    }
    if (dz < 0) {
      EXPECT_GT(tz, 0.0) << i;  // counter-clockwise below
    }
  }
  EXPECT_NEAR(torque, 0.0, 1e-12 * std::abs(upper));
  // The earlier, uniform torsion has the net torque of both halves.
  GrindingSettings u = s;
  u.torsion = GrindingTorsion::uniform;
  Grinding uniform(p, u);
  test::clear_forces(p);
  uniform.apply(1e-6, p);
  double net = 0;
  for (std::size_t i = 0; i < p.size(); ++i) net += p.px[i] * p.fy[i] - p.py[i] * p.fx[i];
  EXPECT_LT(net, 1.5 * upper);
}

TEST(Grinding, ForcesGrowLinearlyAndDoPositiveWork) {
  ParticleStore p = rings();
  Grinding load(p,
                {.axial_rate_m_per_s3 = 1e11, .tangential_rate_m_per_s3 = 1e11, .t_start_s = 1e-6});
  test::clear_forces(p);
  load.apply(0.5e-6, p);
  EXPECT_EQ(norm(force(p, 0)), 0.0);  // before t_start
  test::clear_forces(p);
  load.apply(2e-6, p);
  const double f1 = norm(force(p, 0));
  test::clear_forces(p);
  load.apply(3e-6, p);
  EXPECT_NEAR(norm(force(p, 0)) / f1, 2.0, 1e-12);
  ParticleStore q = rings();
  Grinding run(q, {.axial_rate_m_per_s3 = 1e11, .tangential_rate_m_per_s3 = 1e11});
  test::integrate_free(q, run, 1e-8, 200);
  EXPECT_GT(run.work_J(), 0);
  EXPECT_NEAR(run.work_J() / test::kinetic_energy_J(q), 1.0, 1e-3);
}

}  // namespace
}  // namespace brisance
