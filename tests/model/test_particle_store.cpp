#include <gtest/gtest.h>

#include <numbers>

#include "engine/model/particle_store.h"

namespace brisance {
namespace {

TEST(ParticleStore, AddFillsMassInertiaAndIdentityState) {
  ParticleStore p;
  const double r = 1.5e-3, rho = 2400;
  const std::size_t k = p.add({1, 2, 3}, r, rho);
  EXPECT_EQ(k, 0u);
  ASSERT_EQ(p.size(), 1u);
  const double d = 2 * r, m = rho * std::numbers::pi * d * d * d / 6;
  EXPECT_NEAR(p.mass(0), m, 1e-15 * m);
  EXPECT_NEAR(1.0 / p.inv_inertia[0], m * d * d / 10, 1e-15 * m * d * d);
  EXPECT_EQ(p.radius[0], r);
  EXPECT_EQ(p.position(0).y, 2.0);
  EXPECT_EQ(p.orientation(0).w, 1.0);
  EXPECT_EQ(p.orientation(0).x, 0.0);
  EXPECT_EQ(p.velocity(0).x, 0.0);
  EXPECT_EQ(p.tag[0], 0u);
  EXPECT_EQ(p.region[0], 0u);
}

TEST(ParticleStore, ResizeGivesEveryArrayTheSizeAndIdentityOrientation) {
  ParticleStore p;
  p.resize(5);
  for (const auto* a :
       {&p.px, &p.vy, &p.qw, &p.qz, &p.wz, &p.fx, &p.tz, &p.inv_mass, &p.inv_inertia, &p.radius})
    EXPECT_EQ(a->size(), 5u);
  EXPECT_EQ(p.tag.size(), 5u);
  EXPECT_EQ(p.region.size(), 5u);
  EXPECT_EQ(p.qw[4], 1.0);
}

TEST(ParticleStore, PermuteMovesEveryArray) {
  ParticleStore p;
  for (int k = 0; k < 4; ++k) {
    p.add({double(k), 10.0 + k, 20.0 + k}, 1e-3 * (k + 1), 1000);
    p.set_velocity(k, {double(k), 0, 0});
    p.set_angular_velocity(k, {0, 0, double(k)});
    p.set_orientation(k, normalized(Quat{1, 0.1 * k, 0, 0}));
    p.fx[k] = k;
    p.tz[k] = k;
    p.tag[k] = k;
    p.region[k] = static_cast<std::uint16_t>(k);
  }
  const ParticleStore before = p;
  const std::vector<std::uint32_t> order = {2, 0, 3, 1};
  p.permute(order);
  for (std::size_t k = 0; k < 4; ++k) {
    const std::uint32_t o = order[k];
    EXPECT_EQ(p.px[k], before.px[o]);
    EXPECT_EQ(p.pz[k], before.pz[o]);
    EXPECT_EQ(p.vx[k], before.vx[o]);
    EXPECT_EQ(p.wz[k], before.wz[o]);
    EXPECT_EQ(p.qx[k], before.qx[o]);
    EXPECT_EQ(p.qw[k], before.qw[o]);
    EXPECT_EQ(p.fx[k], before.fx[o]);
    EXPECT_EQ(p.tz[k], before.tz[o]);
    EXPECT_EQ(p.radius[k], before.radius[o]);
    EXPECT_EQ(p.inv_mass[k], before.inv_mass[o]);
    EXPECT_EQ(p.inv_inertia[k], before.inv_inertia[o]);
    EXPECT_EQ(p.tag[k], before.tag[o]);
    EXPECT_EQ(p.region[k], before.region[o]);
  }
}

}  // namespace
}  // namespace brisance
