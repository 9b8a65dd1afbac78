#include <gtest/gtest.h>

#include <algorithm>
#include <numbers>
#include <set>

#include "engine/scene/scene_builder.h"
#include "tests/scene/scene_fixtures.h"

namespace brisance {
namespace {

TEST(SceneBuilder, SameSeedSameArraysOtherSeedOtherPacking) {
  const auto scene = test::box_scene(1.5, 0.1, "random");
  const Model a = build_scene(scene, Material{}, 42);
  const Model b = build_scene(scene, Material{}, 42);
  const Model c = build_scene(scene, Material{}, 43);
  EXPECT_EQ(a.particles.px, b.particles.px);
  EXPECT_EQ(a.particles.py, b.particles.py);
  EXPECT_EQ(a.particles.pz, b.particles.pz);
  EXPECT_EQ(a.particles.radius, b.particles.radius);
  EXPECT_EQ(a.particles.tag, b.particles.tag);
  EXPECT_EQ(a.beams.i, b.beams.i);
  EXPECT_EQ(a.beams.j, b.beams.j);
  EXPECT_EQ(a.beams.rest_length, b.beams.rest_length);
  EXPECT_EQ(a.beams.ax, b.beams.ax);
  EXPECT_EQ(a.beams.stiffness_factor, b.beams.stiffness_factor);
  EXPECT_NE(a.particles.px, c.particles.px);
  EXPECT_NE(a.beams.stiffness_factor, c.beams.stiffness_factor);
}

TEST(SceneBuilder, FccWeakBeamsDependOnTheSeed) {
  const auto scene = test::box_scene(1.0, 0.1, "fcc");
  const Model a = build_scene(scene, Material{}, 1);
  const Model b = build_scene(scene, Material{}, 2);
  EXPECT_EQ(a.particles.px, b.particles.px);  // the lattice has no randomness
  EXPECT_NE(a.beams.stiffness_factor, b.beams.stiffness_factor);
}

TEST(SceneBuilder, WeakBeamsAreTheRequestedFraction) {
  Material mat;
  mat.weak_fraction = 0.2;
  mat.weak_stiffness_factor = 0.05;
  SceneSummary s;
  const Model m = build_scene(test::box_scene(1.0, 0.1, "random"), mat, 9, &s);
  const auto weak =
      std::count(m.beams.stiffness_factor.begin(), m.beams.stiffness_factor.end(), 0.05f);
  const auto normal =
      std::count(m.beams.stiffness_factor.begin(), m.beams.stiffness_factor.end(), 1.0f);
  EXPECT_EQ(static_cast<std::size_t>(weak), s.weak_beams);
  EXPECT_EQ(static_cast<std::size_t>(weak + normal), m.beams.size());
  EXPECT_EQ(s.weak_beams, static_cast<std::size_t>(std::llround(0.2 * m.beams.size())));
  mat.weak_fraction = 0;
  const Model none = build_scene(test::box_scene(1.0, 0.1, "random"), mat, 9);
  EXPECT_EQ(
      std::count(none.beams.stiffness_factor.begin(), none.beams.stiffness_factor.end(), 1.0f),
      static_cast<long>(none.beams.size()));
}

TEST(SceneBuilder, BeamsJoinCloseParticlesWithUnitChordsAndSectionFromDmin) {
  Material mat;
  mat.E_Pa = 30e9;
  mat.nu = 0.25;
  nlohmann::json scene = test::box_scene(1.0, 0.1, "random");
  scene["beam_width_factor"] = 0.7;
  const Model m = build_scene(scene, mat, 4);
  const double reach = 1.0 + scene["bond_tolerance"].get<double>();
  EXPECT_DOUBLE_EQ(m.section.width_m, 0.07e-3);
  EXPECT_DOUBLE_EQ(m.section.E_Pa, 30e9);
  EXPECT_DOUBLE_EQ(m.section.G_Pa, 30e9 / 2.5);
  EXPECT_DOUBLE_EQ(m.material.E_Pa, 30e9);
  for (std::size_t b = 0; b < m.beams.size(); ++b) {
    const std::uint32_t i = m.beams.i[b], j = m.beams.j[b];
    ASSERT_LT(i, j);
    const Vec3 d = m.particles.position(j) - m.particles.position(i);
    EXPECT_NEAR(norm(d), m.beams.rest_length[b], 1e-15);
    EXPECT_LT(norm(d), reach * (m.particles.radius[i] + m.particles.radius[j]));
    const Vec3 a{m.beams.ax[b], m.beams.ay[b], m.beams.az[b]};
    EXPECT_NEAR(norm(a - (1.0 / norm(d)) * d), 0.0, 1e-12);
    EXPECT_EQ(m.beams.intact[b], 1);
  }
  // Beams sorted by ends, no duplicates.
  for (std::size_t b = 1; b < m.beams.size(); ++b) {
    const auto prev = std::make_pair(m.beams.i[b - 1], m.beams.j[b - 1]);
    EXPECT_LT(prev, std::make_pair(m.beams.i[b], m.beams.j[b]));
  }
}

TEST(SceneBuilder, BondSearchFindsEveryPairWithinTolerance) {
  const auto scene = test::box_scene(0.8, 0.1, "random");
  const double reach = 1.0 + scene["bond_tolerance"].get<double>() + 1e-9;
  const Model m = build_scene(scene, Material{}, 2);
  std::set<std::pair<std::uint32_t, std::uint32_t>> brute;
  const std::size_t n = m.particles.size();
  for (std::uint32_t i = 0; i < n; ++i)
    for (std::uint32_t j = i + 1; j < n; ++j) {
      const double dist = norm(m.particles.position(j) - m.particles.position(i));
      if (dist < reach * (m.particles.radius[i] + m.particles.radius[j])) brute.insert({i, j});
    }
  std::set<std::pair<std::uint32_t, std::uint32_t>> found;
  for (std::size_t b = 0; b < m.beams.size(); ++b) found.insert({m.beams.i[b], m.beams.j[b]});
  EXPECT_EQ(found, brute);
}

TEST(SceneBuilder, MassAndInertiaFromDensity) {
  Material mat;
  mat.density_kg_m3 = 2600;
  const Model m = build_scene(test::box_scene(0.5, 0.1, "fcc"), mat, 1);
  const double d = 0.1e-3;
  const double mass = 2600 * std::numbers::pi * d * d * d / 6;
  for (std::size_t k = 0; k < m.particles.size(); ++k) {
    EXPECT_NEAR(m.particles.inv_mass[k] * mass, 1.0, 1e-12);
    EXPECT_NEAR(m.particles.inv_inertia[k] * mass * d * d / 10, 1.0, 1e-12);
    EXPECT_DOUBLE_EQ(m.particles.radius[k], 0.5 * d);
    EXPECT_EQ(m.particles.orientation(k).w, 1.0);
  }
}

TEST(SceneBuilder, FreeSurfaceTagsTheBoundaryLayerOnly) {
  const double edge_mm = 1.0;
  const Model m = build_scene(test::box_scene(edge_mm, 0.1, "fcc"), Material{}, 1);
  const double e = edge_mm * 1e-3, d = 0.1e-3;
  std::size_t tagged = 0;
  for (std::size_t k = 0; k < m.particles.size(); ++k) {
    const Vec3 p = m.particles.position(k);
    const double depth = std::min({p.x, e - p.x, p.y, e - p.y, p.z, e - p.z});
    const bool is_tagged = (m.particles.tag[k] & tag::free_surface) != 0;
    tagged += is_tagged;
    if (depth < 0.9 * d) {
      EXPECT_TRUE(is_tagged) << k;
    } else if (depth > 1.1 * d) {
      EXPECT_FALSE(is_tagged) << k;
    }
  }
  EXPECT_GT(tagged, 0u);
  EXPECT_LT(tagged, m.particles.size());
}

TEST(SceneBuilder, SummaryJsonCarriesTheCounts) {
  SceneSummary s;
  build_scene(test::box_scene(1.0, 0.1, "random"), Material{}, 1, &s);
  const nlohmann::json j = s.to_json();
  EXPECT_EQ(j.at("particles").get<std::size_t>(), s.particles);
  EXPECT_EQ(j.at("beams").get<std::size_t>(), s.beams);
  EXPECT_EQ(j.at("packing").get<std::string>(), "random");
  EXPECT_DOUBLE_EQ(j.at("volume_m3").get<double>(), 1e-9);
  for (const char* key :
       {"weak_beams", "packing_fraction", "beams_per_particle", "d_min_m", "d_max_m"})
    EXPECT_TRUE(j.contains(key)) << key;
}

}  // namespace
}  // namespace brisance
