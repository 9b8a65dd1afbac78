#include <gtest/gtest.h>

#include <cstring>
#include <numeric>

#include <tbb/global_control.h>

#include "engine/scene/deposition_packing.h"
#include "engine/scene/scene_builder.h"
#include "tests/scene/scene_fixtures.h"

namespace brisance {
namespace {

/// Every overlapping pair is bonded (tolerance >= 0), so the beams list covers all overlaps.
double worst_overlap(const Model& m) {
  double worst = 0;
  for (std::size_t b = 0; b < m.beams.size(); ++b) {
    const double touch = m.particles.radius[m.beams.i[b]] + m.particles.radius[m.beams.j[b]];
    worst = std::max(worst, (touch - m.beams.rest_length[b]) / touch);
  }
  return worst;
}

struct Case {
  const char* name;
  nlohmann::json scene;
};

std::vector<Case> cases() {
  nlohmann::json bi = test::box_scene(3.0, 0.1, "random");
  bi["particle_diameter_2_mm"] = 0.15;  // 2 : 3, as the thesis's 2 and 3 mm cylinders
  return {{"mono 3 mm cube, d = 0.1 mm", test::box_scene(3.0, 0.1, "random")},
          {"bidisperse 0.1/0.15 mm", bi},
          {"cylinder with hole", test::cylinder_scene(20.0, 12.0, 4.0, 0.5, "random")}};
}

TEST(DepositionPacking, DenseWellBondedAndWithoutOverlaps) {
  for (const Case& c : cases()) {
    SCOPED_TRACE(c.name);
    SceneSummary s;
    const Model m = build_scene(c.scene, Material{}, 7, &s);
    EXPECT_GE(s.packing_fraction, 0.55);
    EXPECT_LE(s.packing_fraction, 0.66);  // above random close packing would mean overlaps
    EXPECT_GE(s.beams_per_particle, 8.0);
    EXPECT_LE(s.beams_per_particle, 20.0);
    EXPECT_LT(worst_overlap(m), 1e-6);
    EXPECT_EQ(s.packing, "random");
  }
}

TEST(DepositionPacking, BidisperseUsesBothDiametersInTheRequestedShare) {
  nlohmann::json scene = test::box_scene(3.0, 0.1, "random");
  scene["particle_diameter_2_mm"] = 0.15;
  scene["fraction_2"] = 0.3;
  SceneSummary s;
  const Model m = build_scene(scene, Material{}, 3, &s);
  std::size_t big = 0;
  for (const double r : m.particles.radius) {
    const bool small = std::abs(r - 0.05e-3) < 1e-12, large = std::abs(r - 0.075e-3) < 1e-12;
    EXPECT_TRUE(small || large) << r;
    big += large;
  }
  // Large spheres are cut away a little more often at the boundary, so the share is a bit lower.
  const double share = static_cast<double>(big) / m.particles.size();
  EXPECT_NEAR(share, 0.3, 0.03);
  EXPECT_DOUBLE_EQ(s.d_min_m, 0.1e-3);
  EXPECT_DOUBLE_EQ(s.d_max_m, 0.15e-3);
  EXPECT_DOUBLE_EQ(m.section.width_m, 0.6 * 0.1e-3);  // default beam_width_factor × d_min
}

TEST(DepositionPacking, WholeSpheresInsideTheDomain) {
  Domain d;
  d.kind = ShapeKind::cylinder;
  d.radius_m = 5e-3;
  d.hole_radius_m = 1e-3;
  d.length_m = 4e-3;
  DepositionStats stats;
  const SphereList s = deposition_packing(d, {0.4e-3, 0.0, 0.5}, 11, &stats);
  ASSERT_FALSE(s.empty());
  EXPECT_EQ(stats.kept, s.size());
  EXPECT_GT(stats.deposited, stats.kept);
  for (const Sphere& p : s) EXPECT_GE(d.depth(p.centre), p.radius_m);
}

// Every sphere came to rest on supports: in the bulk each touches at least three others (a
// few may rest in a two-sphere groove, which the deposition also allows), and since each
// sphere brings three contacts the mean contact number is 6.
TEST(DepositionPacking, SpheresRestOnSupports) {
  nlohmann::json scene = test::box_scene(2.0, 0.1, "random");
  scene["bond_tolerance"] = 0.0;  // beams = contacts
  const Model m = build_scene(scene, Material{}, 5);
  const auto contacts = test::beam_counts(m);
  std::size_t bulk = 0, held = 0, total = 0;
  for (std::size_t k = 0; k < m.particles.size(); ++k) {
    const Vec3 p = m.particles.position(k);
    const double depth = std::min({p.x, 2e-3 - p.x, p.y, 2e-3 - p.y, p.z, 2e-3 - p.z});
    if (depth < 0.3e-3) continue;
    ++bulk;
    held += contacts[k] >= 3;
    total += contacts[k];
  }
  ASSERT_GT(bulk, 1000u);
  EXPECT_GT(static_cast<double>(held) / bulk, 0.99);
  EXPECT_NEAR(static_cast<double>(total) / bulk, 6.0, 0.15);
}

}  // namespace
}  // namespace brisance

namespace brisance {
namespace {

TEST(DepositionPacking, AllOrNoneOfTheSecondDiameterIsMonodisperse) {
  nlohmann::json scene = test::box_scene(1.0, 0.1, "random");
  scene["particle_diameter_2_mm"] = 0.15;
  scene["fraction_2"] = 1.0;
  SceneSummary s;
  const Model all = build_scene(scene, Material{}, 1, &s);
  for (const double r : all.particles.radius) ASSERT_DOUBLE_EQ(r, 0.075e-3);
  EXPECT_DOUBLE_EQ(s.d_min_m, 0.15e-3);
  EXPECT_DOUBLE_EQ(all.section.width_m, 0.6 * 0.15e-3);  // default beam_width_factor × d_min
  scene["fraction_2"] = 0.0;
  const Model none = build_scene(scene, Material{}, 1, &s);
  for (const double r : none.particles.radius) ASSERT_DOUBLE_EQ(r, 0.05e-3);
  EXPECT_DOUBLE_EQ(s.d_max_m, 0.1e-3);
}

TEST(DepositionPacking, ThinSlabNarrowerThanTheLateralCellsStillFills) {
  nlohmann::json scene = test::box_scene(1.0, 0.1, "random");
  scene["size_mm"] = {0.25, 1.5, 1.0};  // 2.5 diameters thick in x
  SceneSummary s;
  const Model m = build_scene(scene, Material{}, 1, &s);
  const double expected = static_cast<double>(estimate_scene(scene).particles);  // ≈ 210
  EXPECT_NEAR(static_cast<double>(s.particles), expected, 0.2 * expected);
  for (std::size_t k = 0; k < m.particles.size(); ++k) {
    const Vec3 p = m.particles.position(k);
    ASSERT_GE(p.x, 0.05e-3 * (1 - 1e-12));
    ASSERT_LE(p.x, 0.20e-3 * (1 + 1e-12));
  }
}

bool same_spheres(const SphereList& a, const SphereList& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t k = 0; k < a.size(); ++k)
    if (std::memcmp(&a[k].centre, &b[k].centre, sizeof(Vec3)) != 0 || a[k].radius_m != b[k].radius_m)
      return false;
  return true;
}

// Drops computed ahead in parallel batches and placed in order (a drop redone when an earlier
// one of its batch lay in its way) give exactly the serial packing, for any batch and threads.
TEST(DepositionPacking, ParallelBatchesGiveTheSerialPacking) {
  Domain box;
  box.size_m = {2e-3, 2e-3, 1.5e-3};
  DepositionParams serial{1e-4, 1.5e-4, 0.3};
  serial.batch = 1;
  const SphereList reference = deposition_packing(box, serial, 11);
  ASSERT_GT(reference.size(), 3000u);
  for (const int threads : {1, 2})
    for (const std::size_t batch : {std::size_t{0}, std::size_t{8}, std::size_t{64}}) {
      SCOPED_TRACE(testing::Message() << threads << " threads, batch " << batch);
      const tbb::global_control limit(tbb::global_control::max_allowed_parallelism, threads);
      DepositionParams p = serial;
      p.batch = batch;
      DepositionStats stats;
      EXPECT_TRUE(same_spheres(deposition_packing(box, p, 11, &stats), reference));
      if (batch == 64) {
        EXPECT_GT(stats.redone, 0u);  // the in-the-way path was taken
      }
    }
}

}  // namespace
}  // namespace brisance
