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

TEST(Adjacency, GroupsBeamsByOwnerAndListsIncomingBeamsPerBlock) {
  BeamStore b;
  b.add(0, 1, 1, {1, 0, 0});
  b.add(1, 2, 1, {1, 0, 0});
  b.add(0, 2, 1, {1, 0, 0});
  b.add(2, 4, 1, {1, 0, 0});
  Adjacency adj;
  adj.build(5, b, 2);  // blocks {0, 1}, {2, 3}, {4}
  // Not sorted by i (beam 2 has i = 0 after beam 1's i = 1): an explicit owner order.
  EXPECT_EQ(adj.first, (std::vector<std::uint32_t>{0, 2, 3, 4, 4, 4}));
  EXPECT_EQ(adj.order, (std::vector<std::uint32_t>{0, 2, 1, 3}));
  ASSERT_EQ(adj.blocks(), 3u);
  EXPECT_EQ(adj.incoming_offset, (std::vector<std::uint32_t>{0, 0, 2, 3}));
  EXPECT_EQ(adj.incoming, (std::vector<std::uint32_t>{1, 2, 3}));
  for (std::size_t p = 0; p < 5; ++p)
    for (std::uint32_t a = adj.first[p]; a < adj.first[p + 1]; ++a)
      EXPECT_EQ(b.i[adj.owned_beam(a)], p);
  EXPECT_TRUE(adj.bonded(b, 2, 0));
  EXPECT_TRUE(adj.bonded(b, 4, 2));
  EXPECT_FALSE(adj.bonded(b, 0, 4));
  b.intact[3] = 0;
  EXPECT_FALSE(adj.bonded(b, 2, 4));
}

TEST(Adjacency, SortedStoreNeedsNoOwnerOrder) {
  BeamStore b;
  b.add(0, 1, 1, {1, 0, 0});
  b.add(1, 2, 1, {1, 0, 0});
  b.add(0, 2, 1, {1, 0, 0});
  b.sort_by_ends();
  Adjacency adj;
  adj.build(3, b);
  EXPECT_TRUE(adj.order.empty());
  EXPECT_EQ(adj.first, (std::vector<std::uint32_t>{0, 2, 3, 3}));
  EXPECT_TRUE(adj.incoming.empty());  // one block holds everything
  EXPECT_EQ(adj.owned_beam(1), 1u);
}

}  // namespace
}  // namespace brisance
