#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "engine/scene/fcc_packing.h"
#include "engine/scene/scene_builder.h"
#include "tests/scene/scene_fixtures.h"

namespace brisance {
namespace {

// A box of edge n·a + d holds n×n×n conventional cells with every lattice site inside:
// corners (n+1)³, face centres 3n²(n+1), so 4n³ + 6n² + 3n + 1 particles.
TEST(FccPacking, CubeOfCellsHasTheLatticeCount) {
  const double d_mm = 0.1;
  for (int n : {1, 2, 3, 5}) {
    const double edge_mm = n * d_mm * std::sqrt(2.0) + d_mm;
    SceneSummary s;
    build_scene(test::box_scene(edge_mm, d_mm, "fcc"), Material{}, 1, &s);
    EXPECT_EQ(s.particles, static_cast<std::size_t>(4 * n * n * n + 6 * n * n + 3 * n + 1))
        << "n = " << n;
  }
}

TEST(FccPacking, InteriorParticlesHaveTwelveBeamsOfLengthD) {
  const double d_mm = 0.1;
  const double edge_mm = 5 * d_mm * std::sqrt(2.0) + d_mm;
  // Up to the second shell at √2·d, any tolerance (0 included: touching pairs bond) gives 12.
  for (const double tol : {0.0, 0.25, 0.4}) {
    SCOPED_TRACE(tol);
    auto scene = test::box_scene(edge_mm, d_mm, "fcc");
    scene["bond_tolerance"] = tol;
    const Model m = build_scene(scene, Material{}, 1);
    const auto counts = test::beam_counts(m);
    std::size_t interior = 0;
    const double edge_m = edge_mm * 1e-3, d_m = d_mm * 1e-3;
    for (std::size_t k = 0; k < m.particles.size(); ++k) {
      const Vec3 p = m.particles.position(k);
      const double depth = std::min({p.x, edge_m - p.x, p.y, edge_m - p.y, p.z, edge_m - p.z});
      if (depth > 1.2 * d_m) {  // every neighbour inside the box
        ++interior;
        EXPECT_EQ(counts[k], 12) << "particle " << k;
      }
    }
    EXPECT_GT(interior, 100u);
    for (std::size_t b = 0; b < m.beams.size(); ++b)
      EXPECT_NEAR(m.beams.rest_length[b], d_m, 1e-12);
  }
}

TEST(FccPacking, InteriorPackingFractionIsTheFccValue) {
  SceneSummary s;
  build_scene(test::box_scene(1.5, 0.1, "fcc"), Material{}, 1, &s);
  EXPECT_NEAR(s.packing_fraction, std::numbers::pi / (3 * std::sqrt(2.0)), 0.006);
  EXPECT_LT(s.packing_fraction_global,
            s.packing_fraction);  // whole spheres leave a gap at the walls
  EXPECT_DOUBLE_EQ(s.beams_per_particle, 2.0 * s.beams / s.particles);
}

TEST(FccPacking, CylinderWithHoleKeepsWholeSpheresInside) {
  Domain d;
  d.kind = ShapeKind::cylinder;
  d.radius_m = 5e-3;
  d.hole_radius_m = 1e-3;
  d.length_m = 6e-3;
  const double diameter = 0.5e-3;
  const SphereList s = fcc_packing(d, diameter);
  ASSERT_FALSE(s.empty());
  for (const Sphere& p : s) {
    EXPECT_GE(d.depth(p.centre), p.radius_m - 1e-12);
    const double rho = std::hypot(p.centre.x, p.centre.y);
    EXPECT_GE(rho, d.hole_radius_m + p.radius_m - 1e-12);
  }
  // Rough count check against the lattice density (π/(3√2) per unit volume, eroded by r).
  const double expected =
      0.74048 * d.eroded_volume_m3(0.5 * diameter) / (std::numbers::pi * std::pow(diameter, 3) / 6);
  EXPECT_NEAR(static_cast<double>(s.size()), expected, 0.1 * expected);
}

}  // namespace
}  // namespace brisance
