// Contact loads of two overlapping spheres, one spinning, against values derived by hand from the
// contact law of DESIGN §3.4 (k_n = E·d, dashpot ζ from the restitution coefficient, regularized
// Coulomb friction): the pair evaluation and the contact pass of the step must both give them.
//
// Sphere i at the origin spins at ω about +z; sphere j touches it on +x with overlap δ; no
// translation. i's surface at the contact point moves at ωr along +y relative to j's, so the
// friction on i points along −y with magnitude f_t = min(μ k δ, c_n ω r), its torque about i's
// centre is (r x̂) × (−f_t ŷ) = −r f_t ẑ (it slows the spin), and j receives the opposite force
// and the torque (−r x̂) × (f_t ŷ) = −r f_t ẑ as well (it is driven like a gear).
#include <gtest/gtest.h>

#include <cmath>

#include "engine/kernel/contact_pair.h"
#include "engine/kernel/contacts.h"

namespace {

using namespace brisance;

constexpr double kPi = 3.14159265358979323846;

struct TwoSpheres {
  Model m;
  double r = 0, overlap = 0;
};

TwoSpheres spinning_pair(double omega_rad_s, double friction) {
  TwoSpheres s;
  s.m.material.friction = friction;
  s.m.material.restitution = 0.5;
  const double d = 1e-4;
  s.r = 0.5 * d;
  s.overlap = 1e-7;
  ParticleStore& p = s.m.particles;
  p.add({0, 0, 0}, s.r, s.m.material.density_kg_m3);
  p.add({d - s.overlap, 0, 0}, s.r, s.m.material.density_kg_m3);
  for (auto& t : p.tag) t |= tag::lost_beam;
  p.wz[0] = omega_rad_s;
  return s;
}

/// The hand-derived loads on i and j (see the file comment), from the material's inputs.
struct Expected {
  Vec3 force_i, torque_i, torque_j;
  bool sliding = false;  ///< at the Coulomb limit μ k δ (else the viscous branch)
};
Expected by_hand(const TwoSpheres& s, double omega_rad_s) {
  const Material& mat = s.m.material;
  const double d = 2 * s.r;
  const double k = mat.contact_stiffness_factor * mat.E_Pa * d;
  const double mass = mat.density_kg_m3 * kPi * d * d * d / 6;
  const double ln_e = std::log(mat.restitution);
  const double zeta = -ln_e / std::sqrt(kPi * kPi + ln_e * ln_e);
  const double c_n = 2 * zeta * std::sqrt(k * mass / 2);  // reduced mass m/2
  const double fn = k * s.overlap;
  const bool sliding = c_n * omega_rad_s * s.r > mat.friction * fn;
  const double ft = sliding ? mat.friction * fn : c_n * omega_rad_s * s.r;
  return {{-fn, -ft, 0}, {0, 0, -s.r * ft}, {0, 0, -s.r * ft}, sliding};
}

void expect_near(const Vec3& got, const Vec3& want, double scale, const char* what) {
  EXPECT_NEAR(got.x, want.x, 1e-12 * scale) << what;
  EXPECT_NEAR(got.y, want.y, 1e-12 * scale) << what;
  EXPECT_NEAR(got.z, want.z, 1e-12 * scale) << what;
}

void check_regime(double omega_rad_s, bool sliding) {
  TwoSpheres s = spinning_pair(omega_rad_s, 0.4);
  const Expected want = by_hand(s, omega_rad_s);
  const Material& mat = s.m.material;
  EXPECT_EQ(want.sliding, sliding) << "the case is not in the regime it is meant to test";
  const double f_scale = std::abs(want.force_i.x), t_scale = s.r * f_scale;

  const ContactParameters c = ContactParameters::from(mat, 2 * s.r);
  const PairLoad on_i = pair_load(s.m.particles, c, 0, 1), on_j = pair_load(s.m.particles, c, 1, 0);
  ASSERT_TRUE(on_i.touching);
  expect_near(on_i.force_i, want.force_i, f_scale, "pair_load force on i");
  expect_near(on_i.torque_i, want.torque_i, t_scale, "pair_load torque on i");
  expect_near(on_j.force_i, -want.force_i, f_scale, "pair_load force on j");
  expect_near(on_j.torque_i, want.torque_j, t_scale, "pair_load torque on j");

  // The step's contact pass adds the same loads to the particles.
  Adjacency adj;
  adj.build(s.m.particles.size(), s.m.beams);
  Contacts contacts(c, 0.2 * 2 * s.r);
  const ContactStepStats stats = contacts.add_forces(s.m, adj, true);
  EXPECT_EQ(stats.active_pairs, 1u);
  const ParticleStore& p = s.m.particles;
  expect_near({p.fx[0], p.fy[0], p.fz[0]}, want.force_i, f_scale, "contact pass force on i");
  expect_near({p.tx[0], p.ty[0], p.tz[0]}, want.torque_i, t_scale, "contact pass torque on i");
  expect_near({p.fx[1], p.fy[1], p.fz[1]}, -want.force_i, f_scale, "contact pass force on j");
  expect_near({p.tx[1], p.ty[1], p.tz[1]}, want.torque_j, t_scale, "contact pass torque on j");
  // Friction only dissipates: its power is f_t times the slip speed.
  EXPECT_NEAR(stats.dissipated_power_W, std::abs(want.force_i.y) * omega_rad_s * s.r,
              1e-12 * f_scale * omega_rad_s * s.r);
}

TEST(FrictionTorque, SlidingContactMatchesTheHandDerivedLoads) {
  check_regime(1e6, true);  // c_n ω r ≈ 0.76 N > μ k δ ≈ 0.079 N: Coulomb limit
}

TEST(FrictionTorque, StickingContactMatchesTheHandDerivedLoads) {
  check_regime(1e4, false);  // c_n ω r ≈ 0.0076 N < μ k δ: the viscous branch
}

TEST(FrictionTorque, WithoutFrictionASpinningSphereFeelsNoTorque) {
  TwoSpheres s = spinning_pair(1e6, 0.0);
  const ContactParameters c = ContactParameters::from(s.m.material, 2 * s.r);
  const PairLoad on_i = pair_load(s.m.particles, c, 0, 1);
  ASSERT_TRUE(on_i.touching);
  EXPECT_EQ(on_i.torque_i.z, 0.0);
  EXPECT_EQ(on_i.force_i.y, 0.0);
}

}  // namespace
