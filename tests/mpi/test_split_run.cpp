// A run split over the MPI ranks against the same run on one process: the gathered state and
// every energy account bit for bit, step after step; the halo's promise; the exact sums.
#include <gtest/gtest.h>

#include <cmath>

#include "engine/api/state_hash.h"
#include "engine/kernel/parallel.h"
#include "engine/loads/initial_velocity.h"
#include "engine/parallel/decompose.h"
#include "engine/parallel/mpi_run.h"
#include "tests/mpi/rank_fixture.h"

namespace brisance {
namespace {

using parallel::Comm;

/// Every array of the gathered particles equals the one-process run's.
void expect_same_particles(const ParticleStore& whole, const ParticleStore& one) {
  ASSERT_EQ(whole.size(), one.size());
  EXPECT_EQ(state_hash(whole), state_hash(one));
  EXPECT_EQ(whole.px, one.px);
  EXPECT_EQ(whole.vz, one.vz);
  EXPECT_EQ(whole.qx, one.qx);
  EXPECT_EQ(whole.wy, one.wy);
  EXPECT_EQ(whole.tag, one.tag);
}

/// The intact beams of the gathered model, as (i, j) pairs, equal the one-process run's.
std::vector<std::pair<std::uint32_t, std::uint32_t>> intact_pairs(const BeamStore& b) {
  std::vector<std::pair<std::uint32_t, std::uint32_t>> out;
  for (std::size_t k = 0; k < b.size(); ++k)
    if (b.intact[k]) out.emplace_back(b.i[k], b.j[k]);
  return out;
}

/// Steps the job on one process and split over the ranks side by side, comparing the energy
/// accounts every `every` steps and the gathered state at the end.
void compare_runs(test::JobSetup one, int steps, int every, double margin_scale = 1.0) {
  Comm comm;
  test::JobSetup split_setup = one;  // the same scene, built once
  split_setup.settings.contact_d_min_m = min_diameter_m(one.model.particles);
  std::vector<std::unique_ptr<Load>> loads_one = job_loads(one.job, one.model);
  std::vector<std::unique_ptr<Load>> loads_split = job_loads(split_setup.job, split_setup.model);

  parallel::HaloSettings hs = parallel::HaloSettings::for_model(
      split_setup.model, split_setup.settings.neighbor_skin_m, split_setup.settings.dt_s);
  hs.width_m -= hs.margin_m * (1 - margin_scale);
  hs.margin_m *= margin_scale;
  parallel::RankModel part = parallel::decompose(comm, split_setup.model, hs);
  for (auto& l : loads_split) l->renumber(part.global_to_local, part.model);

  Simulation a(one.model, one.settings);
  for (auto& l : loads_one) a.add_load(std::move(l));
  Simulation b(part.model, split_setup.settings);
  b.set_exchange(part.exchange.get());
  for (auto& l : loads_split) b.add_load(std::move(l));
  a.start();
  b.start();
  test::expect_same_energy(a.energy(), b.energy(), 0);
  for (int s = 1; s <= steps; ++s) {
    a.step();
    b.step();
    if (s % every == 0 || s == steps) test::expect_same_energy(a.energy(), b.energy(), s);
  }
  EXPECT_EQ(a.broken_beams(), b.broken_beams());
  EXPECT_GT(a.broken_beams(), 0u) << "the comparison should cover fracture";
  const Model whole = parallel::gather_model(comm, part.model, part.exchange->halo());
  if (comm.rank() == 0) {
    expect_same_particles(whole.particles, one.model.particles);
    EXPECT_EQ(intact_pairs(whole.beams), intact_pairs(one.model.beams));
  }
  if (margin_scale < 1) {
    EXPECT_GT(part.exchange->halo_rebuilds(), 0u);
  }
}

TEST(SplitRun, ExpandingBoxMatchesOneProcessBitForBit) {
  test::JobSetup s = test::job_setup("quickstart.json", {});
  set_expansion_velocity(s.model.particles, 3000);
  compare_runs(std::move(s), 120, 40);
}

TEST(SplitRun, BondDampedExpandingBoxMatchesOneProcess) {
  // Bond dashpots act on both ends' velocities: across the cut one end is a ghost.
  test::JobSetup s = test::job_setup("quickstart.json", {"material.bond_damping_per_us=2"});
  ASSERT_GT(s.model.material.bond_damping_per_s, 0);
  set_expansion_velocity(s.model.particles, 3000);
  compare_runs(std::move(s), 120, 40);
}

TEST(SplitRun, RebuildingTheHaloOftenKeepsTheBits) {
  // A margin of a few hundredths of a diameter: the halo is rebuilt every few steps.
  test::JobSetup s = test::job_setup("quickstart.json", {"scene.size_mm=[2.2,2.2,2.2]"});
  set_expansion_velocity(s.model.particles, 3000);
  compare_runs(std::move(s), 120, 30, 0.05);
}

TEST(SplitRun, CrackCubeWithFlankPressureMatchesOneProcess) {
  test::JobSetup s = test::job_setup("crack_cube.json",
                                     {"scene.size_mm=2.4", "load.P_app_MPa=40", "load.p0=-0.2"});
  compare_runs(std::move(s), 200, 50);
}

TEST(SplitRun, BlastedCylinderWithQuietMantleMatchesOneProcess) {
  test::JobSetup s = test::job_setup("cylinder_blast.json",
                                     {"scene.diameter_mm=60", "scene.length_mm=50",
                                      "scene.particle_diameter_mm=2", "load.P_peak_MPa=400"});
  compare_runs(std::move(s), 150, 50);
}

/// A crack cube as built, and this rank's part of it.
struct Decomposed {
  test::JobSetup s = test::job_setup("crack_cube.json", {"scene.size_mm=2.4"});
  parallel::HaloSettings hs =
      parallel::HaloSettings::for_model(s.model, s.settings.neighbor_skin_m, s.settings.dt_s);
  parallel::RankModel part;
  explicit Decomposed(Comm& comm) : part(parallel::decompose(comm, s.model, hs)) {}
};

TEST(SplitRun, DecomposeThenGatherGivesTheSceneBack) {
  Comm comm;
  const Decomposed d(comm);
  const test::JobSetup& s = d.s;
  const parallel::RankModel& part = d.part;
  const Model whole = parallel::gather_model(comm, part.model, part.exchange->halo());
  if (comm.rank() != 0) return;
  expect_same_particles(whole.particles, s.model.particles);
  EXPECT_EQ(whole.particles.radius, s.model.particles.radius);
  EXPECT_EQ(whole.particles.region, s.model.particles.region);
  EXPECT_EQ(whole.beams.i, s.model.beams.i);
  EXPECT_EQ(whole.beams.j, s.model.beams.j);
  EXPECT_EQ(whole.beams.rest_length, s.model.beams.rest_length);
  EXPECT_EQ(whole.beams.stiffness_factor, s.model.beams.stiffness_factor);
}

TEST(SplitRun, HaloHoldsEveryPartnerWithinReach) {
  Comm comm;
  const Decomposed d(comm);
  const test::JobSetup& s = d.s;
  const parallel::HaloSettings& hs = d.hs;
  const parallel::RankModel& part = d.part;
  const parallel::Halo& h = part.exchange->halo();
  const ParticleStore& p = s.model.particles;
  const std::uint64_t g0 = h.global_begin, g1 = g0 + h.owned_count;
  EXPECT_EQ(h.owned_begin % kBlock, 0u);
  // Every particle of another rank within the width of an owned one is held, with its state.
  std::vector<char> needed(p.size(), 0);
  for (std::uint64_t a = g0; a < g1; ++a)
    for (std::size_t q = 0; q < p.size(); ++q) {
      if (q >= g0 && q < g1) continue;
      const double dx = p.px[q] - p.px[a], dy = p.py[q] - p.py[a], dz = p.pz[q] - p.pz[a];
      if (dx * dx + dy * dy + dz * dz <= hs.width_m * hs.width_m) needed[q] = 1;
    }
  for (std::size_t k = 0; k < s.model.beams.size(); ++k) {
    const std::uint32_t i = s.model.beams.i[k], j = s.model.beams.j[k];
    if (i >= g0 && i < g1 && !(j >= g0 && j < g1)) needed[j] = 1;
    if (j >= g0 && j < g1 && !(i >= g0 && i < g1)) needed[i] = 1;
  }
  std::size_t n_needed = 0;
  for (std::size_t q = 0; q < p.size(); ++q) {
    if (!needed[q]) continue;
    ++n_needed;
    const std::uint64_t l = h.local_of(q);
    ASSERT_NE(l, parallel::Halo::kNone) << "rank " << comm.rank() << " lacks particle " << q;
    EXPECT_EQ(part.model.particles.px[l], p.px[q]);
    EXPECT_EQ(part.model.particles.tag[l], p.tag[q]);
  }
  EXPECT_GT(n_needed, 0u);
  // ... and not much more: a cell search keeps the halo near the width it promises.
  EXPECT_LT(h.ghosts(), 2 * n_needed);
}

TEST(SplitRun, ExactSumsOverRanksEqualTheOneProcessSum) {
  Comm comm;
  // Terms spread over the ranks unevenly; each rank adds its own, then the ranks combine.
  std::vector<double> terms;
  for (int k = 0; k < 5000; ++k) terms.push_back(std::ldexp(std::sin(k + 0.5), (k * 37) % 90 - 45));
  ExactSum all;
  for (double t : terms) all.add(t);
  std::vector<ExactSum> mine(1);
  for (std::size_t k = 0; k < terms.size(); ++k)
    if (static_cast<int>((k * k) % 7) % comm.size() == comm.rank()) mine[0].add(terms[k]);
  const parallel::Partition part =
      parallel::partition_blocks(kBlock * comm.size(), comm.size(), kBlock);
  parallel::MpiRankExchange x(comm, part, parallel::Halo{}, {});
  x.sum(mine);
  EXPECT_EQ(mine[0].value(), all.value());
  EXPECT_TRUE(mine[0] == all);
}

}  // namespace
}  // namespace brisance
