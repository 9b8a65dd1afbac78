// The step's beam pass (owner blocks, chunked loads, no per-beam results) against the reference
// path (per-beam results, then gathered), and its independence from the thread count, the
// block size and the beam order.
#include <gtest/gtest.h>
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "engine/kernel/beam_forces.h"
#include "engine/verify/test_models.h"

namespace {

using namespace brisance;

/// A small FCC block with every particle displaced and rotated a little (strains of order
/// 1e-4, near the fracture threshold, so some beams break when fracture is allowed).
Model deformed_block(double amplitude = 1.0) {
  Model m = verify::fcc_block(5, 5, 5, 1e-4, verify::reference_material());
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-1, 1);
  ParticleStore& p = m.particles;
  for (std::size_t i = 0; i < p.size(); ++i) {
    p.set_position(i, p.position(i) + (amplitude * 1e-8) * Vec3{u(rng), u(rng), u(rng)});
    p.set_orientation(i, normalized(Quat{1, amplitude * 2e-5 * u(rng), amplitude * 2e-5 * u(rng),
                                         amplitude * 2e-5 * u(rng)}));
  }
  return m;
}

/// The store's beams in reverse order: no longer sorted by i, so the owner order is explicit.
void reverse_beams(BeamStore& b) {
  std::reverse(b.i.begin(), b.i.end());
  std::reverse(b.j.begin(), b.j.end());
  std::reverse(b.rest_length.begin(), b.rest_length.end());
  std::reverse(b.ax.begin(), b.ax.end());
  std::reverse(b.ay.begin(), b.ay.end());
  std::reverse(b.az.begin(), b.az.end());
  std::reverse(b.stiffness_factor.begin(), b.stiffness_factor.end());
  std::reverse(b.intact.begin(), b.intact.end());
}

struct Sums {
  std::vector<double> f, t;
  std::vector<std::uint32_t> tag;
  std::vector<std::uint8_t> intact;
};
Sums sums(const Model& m) {
  const ParticleStore& p = m.particles;
  Sums s;
  for (std::size_t i = 0; i < p.size(); ++i) {
    s.f.insert(s.f.end(), {p.fx[i], p.fy[i], p.fz[i]});
    s.t.insert(s.t.end(), {p.tx[i], p.ty[i], p.tz[i]});
  }
  s.tag = p.tag;
  s.intact = m.beams.intact;
  return s;
}

/// Small blocks (64 particles) so the 500-particle block has many owner blocks and many
/// incoming beams.
constexpr std::size_t kSmallBlock = 64;

TEST(BeamPass, MatchesPerBeamResultsGatheredPerParticle) {
  for (const bool fracture : {false, true}) {
    Model a = deformed_block(fracture ? 30.0 : 1.0), b = a;
    Adjacency adj_a, adj_b;
    adj_a.build(a.particles.size(), a.beams, kSmallBlock);
    adj_b.build(b.particles.size(), b.beams, kSmallBlock);
    ASSERT_FALSE(adj_a.incoming.empty());
    const BeamPassStats sa = beam_pass(a, adj_a, fracture);
    BeamResults r;
    const BeamPassStats sb = compute_beam_pass(b, r, fracture);
    gather_beam_loads(b, adj_b, r);
    if (fracture) {
      EXPECT_GT(sa.newly_broken, 0u);
      EXPECT_LT(sa.newly_broken, a.beams.size());
    }
    EXPECT_EQ(sa.newly_broken, sb.newly_broken);
    // The same beams' energies, summed per owner block in one path and in beam order in the
    // other: equal to rounding (14 ulp seen), not to the bit.
    EXPECT_NEAR(sa.broken_energy_J, sb.broken_energy_J, 1e-12 * std::abs(sb.broken_energy_J));
    // Same loads per beam and the same summation order: the same numbers (to rounding when
    // the build contracts multiply–adds into FMAs, which scalar and vector code may do
    // differently, e.g. BRISANCE_NATIVE on an FMA machine).
    const Sums x = sums(a), y = sums(b);
#if defined(__FMA__)
    ASSERT_EQ(x.f.size(), y.f.size());
    double f_scale = 0, t_scale = 0;
    for (std::size_t k = 0; k < y.f.size(); ++k) {
      f_scale = std::max(f_scale, std::abs(y.f[k]));
      t_scale = std::max(t_scale, std::abs(y.t[k]));
    }
    for (std::size_t k = 0; k < x.f.size(); ++k) {
      EXPECT_NEAR(x.f[k], y.f[k], 1e-9 * f_scale);
      EXPECT_NEAR(x.t[k], y.t[k], 1e-9 * t_scale);
    }
#else
    EXPECT_EQ(x.f, y.f);
    EXPECT_EQ(x.t, y.t);
#endif
    EXPECT_EQ(x.tag, y.tag);
    EXPECT_EQ(x.intact, y.intact);
  }
}

TEST(BeamPass, ForcesBalanceAndVanishAtRest) {
  Model m = deformed_block();
  Adjacency adj;
  adj.build(m.particles.size(), m.beams, kSmallBlock);
  beam_pass(m, adj, false);
  const ParticleStore& p = m.particles;
  Vec3 total, scale;
  for (std::size_t i = 0; i < p.size(); ++i) {
    total += Vec3{p.fx[i], p.fy[i], p.fz[i]};
    scale += Vec3{std::abs(p.fx[i]), std::abs(p.fy[i]), std::abs(p.fz[i])};
  }
  EXPECT_GT(scale.x, 0);
  EXPECT_LT(norm(total), 1e-12 * norm(scale));  // each beam gives j exactly −f_i
  Model rest = verify::fcc_block(5, 5, 5, 1e-4, verify::reference_material());
  Adjacency adj_rest;
  adj_rest.build(rest.particles.size(), rest.beams, kSmallBlock);
  beam_pass(rest, adj_rest, true);
  double worst = 0;
  for (std::size_t i = 0; i < rest.particles.size(); ++i)
    worst = std::max({worst, std::abs(rest.particles.fx[i]), std::abs(rest.particles.tz[i])});
  EXPECT_LT(worst, 1e-9 * scale.x / p.size());
  EXPECT_EQ(rest.beams.count_intact(), rest.beams.size());
}

TEST(BeamPass, SameBitsForAnyThreadCountBlockSizeAndBeamOrder) {
  auto run = [](int threads, std::size_t block, bool shuffle) {
    Model m = deformed_block(30.0);
    if (shuffle) reverse_beams(m.beams);  // an unsorted store takes the explicit owner order
    Adjacency adj;
    adj.build(m.particles.size(), m.beams, block);
    EXPECT_EQ(adj.order.empty(), !shuffle);
    const int before = omp_get_max_threads();
    omp_set_num_threads(threads);
    const BeamPassStats s = beam_pass(m, adj, true);
    omp_set_num_threads(before);
    return std::pair{s.newly_broken, sums(m)};
  };
  const auto one = run(1, kSmallBlock, false);
  // More threads than cores as well: the blocks, not the threads, fix every sum.
  for (const int threads : {2, 3, 5}) {
    const auto other = run(threads, kSmallBlock, false);
    EXPECT_EQ(one.first, other.first) << threads << " threads";
    EXPECT_EQ(one.second.f, other.second.f) << threads << " threads";
    EXPECT_EQ(one.second.t, other.second.t) << threads << " threads";
    EXPECT_EQ(one.second.tag, other.second.tag) << threads << " threads";
  }
  // Another block size or beam order changes the summation order only: equal to rounding.
  for (const auto& other : {run(2, 100, false), run(2, kSmallBlock, true)}) {
    EXPECT_EQ(one.first, other.first);
    ASSERT_EQ(one.second.f.size(), other.second.f.size());
    double worst = 0, scale = 0;
    for (std::size_t k = 0; k < one.second.f.size(); ++k) {
      worst = std::max(worst, std::abs(one.second.f[k] - other.second.f[k]));
      scale = std::max(scale, std::abs(one.second.f[k]));
    }
    EXPECT_GT(scale, 0);
    EXPECT_LT(worst, 1e-12 * scale);
    EXPECT_EQ(one.second.tag, other.second.tag);
  }
}

TEST(BeamPass, ElasticEnergySummedOnTheWayIsTheEnergyPasssToTheBit) {
  for (const bool shuffle : {false, true}) {
    for (const int threads : {1, 2}) {
      Model m = deformed_block(30.0);
      if (shuffle) reverse_beams(m.beams);  // the explicit owner order
      // Uneven stiffness factors, so a rounding of their product with the section shows.
      for (std::size_t k = 0; k < m.beams.size(); ++k)
        m.beams.stiffness_factor[k] = 1.0f + 0.37f * static_cast<float>(k % 7);
      Adjacency adj;
      adj.build(m.particles.size(), m.beams, kSmallBlock);
      const int before = omp_get_max_threads();
      omp_set_num_threads(threads);
      const BeamPassTotals pass = beam_pass(m, adj, true, 0, nullptr, nullptr, true);
      const ExactSum after = owned_beam_elastic_energy(m, adj);  // beams broken by the pass excluded
      omp_set_num_threads(before);
      EXPECT_GT(pass.newly_broken, 0u);
      EXPECT_GT(after.value(), 0);
#if defined(__FMA__)
      EXPECT_NEAR(pass.elastic_energy_J.value(), after.value(), 1e-12 * after.value());
#else
      EXPECT_TRUE(pass.elastic_energy_J == after)
          << (shuffle ? "shuffled, " : "sorted, ") << threads << " threads: "
          << pass.elastic_energy_J.value() << " against " << after.value();
#endif
      // Not asked for, not summed.
      EXPECT_EQ(beam_pass(m, adj, true).elastic_energy_J.value(), 0.0);
    }
  }
}

}  // namespace
