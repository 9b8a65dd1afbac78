#include <gtest/gtest.h>

#include "engine/model/model.h"

namespace brisance {
namespace {

BeamStore three_beams() {
  BeamStore b;
  b.add(0, 1, 1.0, {1, 0, 0});
  b.add(3, 1, 2.0, {0, 1, 0}, 0.1f);  // given as 3 → 1: stored as 1 → 3 with the chord flipped
  b.add(2, 3, 3.0, {0, 0, 1});
  return b;
}

TEST(BeamStore, AddKeepsIBelowJAndFlipsTheChord) {
  const BeamStore b = three_beams();
  ASSERT_EQ(b.size(), 3u);
  EXPECT_EQ(b.i[1], 1u);
  EXPECT_EQ(b.j[1], 3u);
  EXPECT_EQ(b.ay[1], -1.0);
  EXPECT_EQ(b.stiffness_factor[1], 0.1f);
  EXPECT_EQ(b.stiffness_factor[0], 1.0f);
  EXPECT_EQ(b.count_intact(), 3u);
}

TEST(BeamStore, RenumberFollowsThePermutationAndKeepsChordsPointingIToJ) {
  BeamStore b = three_beams();
  // New particle k is old order[k]: old 0→new 3, old 1→new 2, old 2→new 1, old 3→new 0.
  b.renumber({3, 2, 1, 0});
  // beam 0 was 0→1 (+x): now 3,2 → stored 2→3 with the chord −x.
  EXPECT_EQ(b.i[0], 2u);
  EXPECT_EQ(b.j[0], 3u);
  EXPECT_EQ(b.ax[0], -1.0);
  // beam 1 was 1→3 (−y): now 2,0 → 0→2, +y.
  EXPECT_EQ(b.i[1], 0u);
  EXPECT_EQ(b.j[1], 2u);
  EXPECT_EQ(b.ay[1], 1.0);
  EXPECT_EQ(b.rest_length[1], 2.0);
  // Identity leaves everything alone.
  BeamStore c = three_beams();
  c.renumber({0, 1, 2, 3});
  EXPECT_EQ(c.i, three_beams().i);
  EXPECT_EQ(c.ax, three_beams().ax);
}

TEST(BeamStore, SortByEndsCarriesEveryArray) {
  BeamStore b;
  b.add(2, 3, 3.0, {0, 0, 1}, 0.5f);
  b.add(0, 4, 2.0, {0, 1, 0});
  b.add(0, 1, 1.0, {1, 0, 0});
  b.intact[0] = 0;
  b.sort_by_ends();
  EXPECT_EQ(b.i, (std::vector<std::uint32_t>{0, 0, 2}));
  EXPECT_EQ(b.j, (std::vector<std::uint32_t>{1, 4, 3}));
  EXPECT_EQ(b.rest_length, (std::vector<double>{1.0, 2.0, 3.0}));
  EXPECT_EQ(b.ax, (std::vector<double>{1, 0, 0}));
  EXPECT_EQ(b.az, (std::vector<double>{0, 0, 1}));
  EXPECT_EQ(b.stiffness_factor, (std::vector<float>{1.0f, 1.0f, 0.5f}));
  EXPECT_EQ(b.intact, (std::vector<std::uint8_t>{1, 1, 0}));
}

TEST(BeamStore, CompactDropsBrokenBeamsInOrder) {
  BeamStore b;
  for (std::uint32_t k = 0; k < 6; ++k) b.add(k, k + 1, k, {1, 0, 0}, static_cast<float>(k));
  b.intact[1] = 0;
  b.intact[4] = 0;
  b.intact[5] = 0;
  EXPECT_EQ(b.count_intact(), 3u);
  EXPECT_EQ(b.compact(), 3u);
  EXPECT_EQ(b.size(), 3u);
  EXPECT_EQ(b.i, (std::vector<std::uint32_t>{0, 2, 3}));
  EXPECT_EQ(b.rest_length, (std::vector<double>{0, 2, 3}));
  EXPECT_EQ(b.stiffness_factor, (std::vector<float>{0, 2, 3}));
  EXPECT_EQ(b.ay.size(), 3u);
  EXPECT_EQ(b.intact, (std::vector<std::uint8_t>{1, 1, 1}));
  EXPECT_EQ(b.compact(), 0u);
}

TEST(Adjacency, ListsEachParticlesBeamsInAscendingOrder) {
  BeamStore b;
  b.add(0, 1, 1, {1, 0, 0});
  b.add(1, 2, 1, {1, 0, 0});
  b.add(0, 2, 1, {1, 0, 0});
  b.add(2, 4, 1, {1, 0, 0});
  Adjacency adj;
  adj.build(5, b);
  ASSERT_EQ(adj.offset.size(), 6u);
  EXPECT_EQ(adj.offset, (std::vector<std::uint32_t>{0, 2, 4, 7, 7, 8}));
  EXPECT_EQ(adj.beam, (std::vector<std::uint32_t>{0, 2, 0, 1, 1, 2, 3, 3}));
  EXPECT_EQ(adj.is_i_end, (std::vector<std::uint8_t>{1, 1, 0, 1, 0, 0, 1, 0}));
  // Each beam appears once at each end.
  for (std::size_t p = 0; p < 5; ++p)
    for (std::uint32_t k = adj.offset[p]; k < adj.offset[p + 1]; ++k) {
      const std::uint32_t beam = adj.beam[k];
      EXPECT_EQ(adj.is_i_end[k] ? b.i[beam] : b.j[beam], p);
    }
}

}  // namespace
}  // namespace brisance
