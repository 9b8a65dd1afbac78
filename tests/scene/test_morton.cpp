#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <numeric>
#include <random>

#include "engine/scene/bonds.h"
#include "engine/scene/morton.h"
#include "engine/scene/scene_builder.h"
#include "tests/scene/scene_fixtures.h"

namespace brisance {
namespace {

using PairKey = std::array<double, 7>;

/// The beam set as position pairs, independent of particle numbering.
std::vector<PairKey> beam_set(const Model& m) {
  std::vector<PairKey> out;
  for (std::size_t b = 0; b < m.beams.size(); ++b) {
    const Vec3 p = m.particles.position(m.beams.i[b]), q = m.particles.position(m.beams.j[b]);
    // Direction-independent: order the ends by position.
    const bool swap = std::make_tuple(p.x, p.y, p.z) > std::make_tuple(q.x, q.y, q.z);
    const Vec3 a = swap ? q : p, c = swap ? p : q;
    out.push_back({a.x, a.y, a.z, c.x, c.y, c.z, m.beams.rest_length[b]});
  }
  std::sort(out.begin(), out.end());
  return out;
}

/// Mean |i − j| over beams: small when neighbours sit near in memory.
double mean_index_gap(const BeamStore& beams) {
  double sum = 0;
  for (std::size_t b = 0; b < beams.size(); ++b) sum += beams.j[b] - beams.i[b];
  return sum / beams.size();
}

Model unsorted_model(std::uint64_t shuffle_seed) {
  // Particles of a built scene in a shuffled order, bonded afresh.
  const Model built = build_scene(test::box_scene(1.0, 0.1, "random"), Material{}, 3);
  std::vector<std::uint32_t> order(built.particles.size());
  std::iota(order.begin(), order.end(), 0u);
  std::mt19937_64 rng(shuffle_seed);
  std::shuffle(order.begin(), order.end(), rng);
  Model m;
  m.particles = built.particles;
  m.particles.permute(order);
  add_bonds(m.particles, 0.25, m.beams);
  return m;
}

TEST(MortonSort, PreservesTheBeamSetAndImprovesLocality) {
  Model m = unsorted_model(1);
  const auto before = beam_set(m);
  const double gap_before = mean_index_gap(m.beams);
  const auto x_before = m.particles.px;
  morton_sort(m);
  EXPECT_EQ(beam_set(m), before);
  for (std::size_t b = 0; b < m.beams.size(); ++b) {
    ASSERT_LT(m.beams.i[b], m.beams.j[b]);
    const Vec3 d = m.particles.position(m.beams.j[b]) - m.particles.position(m.beams.i[b]);
    const Vec3 a{m.beams.ax[b], m.beams.ay[b], m.beams.az[b]};
    EXPECT_NEAR(norm(a - (1.0 / norm(d)) * d), 0.0, 1e-12);  // chord still points i → j
  }
  auto xs = m.particles.px, xb = x_before;
  std::sort(xs.begin(), xs.end());
  std::sort(xb.begin(), xb.end());
  EXPECT_EQ(xs, xb);                                      // same particles
  EXPECT_LT(mean_index_gap(m.beams), 0.35 * gap_before);  // measured ≈ 0.17; shuffled ≈ 1
}

TEST(MortonSort, BuiltScenesAreAlreadyInMortonOrder) {
  const Model m = build_scene(test::box_scene(1.0, 0.1, "fcc"), Material{}, 1);
  const auto order = morton_order(m.particles);
  for (std::size_t k = 0; k < order.size(); ++k) ASSERT_EQ(order[k], k);
}

TEST(MortonKey, InterleavesAxes) {
  const Vec3 lo{0, 0, 0}, hi{1, 1, 1};
  EXPECT_EQ(morton_key({0, 0, 0}, lo, hi), 0u);
  EXPECT_LT(morton_key({0.1, 0.1, 0.1}, lo, hi), morton_key({0.6, 0.1, 0.1}, lo, hi));
  // The top bit of each axis lands at bits 60 (x), 61 (y), 62 (z).
  EXPECT_EQ(morton_key({1, 0, 0}, lo, hi) >> 60, 1u);
  EXPECT_EQ(morton_key({0, 1, 0}, lo, hi) >> 60, 2u);
  EXPECT_EQ(morton_key({0, 0, 1}, lo, hi) >> 60, 4u);
}

}  // namespace
}  // namespace brisance
