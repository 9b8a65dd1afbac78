// The contact pass against a plain reference (the search as it was before the parallel build:
// CellList, one member at a time, the bond looked up through the adjacency for every pair), on a
// squeezed lattice with 30 % of its beams broken and random velocities, so that contacts carry
// spring, dashpot and friction loads. Forces, torques, stats and energy must match bit for bit,
// for 1 and 2 threads, also after more beams break without a rebuild and after compaction. And
// lists that took new candidates by insertion against lists built afresh on a fracturing lattice.
#include <gtest/gtest.h>
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <map>
#include <random>

#include "engine/kernel/cell_list.h"
#include "engine/kernel/contact_pair.h"
#include "engine/kernel/contacts.h"
#include "engine/kernel/parallel.h"
#include "engine/verify/test_models.h"

namespace {

using namespace brisance;

constexpr double kSkin_m = 2e-5;

/// FCC block (11³ cells: 5324 particles, more than one force block of members) with `fraction`
/// of its beams broken and their ends tagged, squeezed so freed neighbours overlap, with random
/// velocities and spins.
Model broken_block(double fraction = 0.3, int cells = 11) {
  Material mat = verify::reference_material();
  mat.friction = 0.4;
  mat.restitution = 0.5;
  Model m = verify::fcc_block(cells, cells, cells, 1e-4, mat);
  std::mt19937_64 rng(11);
  verify::break_beams_at_random(m, fraction, rng);
  verify::squeeze_about_centre(m, 1e-3);
  std::uniform_real_distribution<double> u(-1, 1);
  ParticleStore& p = m.particles;
  for (std::size_t i = 0; i < p.size(); ++i) {
    p.vx[i] = u(rng); p.vy[i] = u(rng); p.vz[i] = u(rng);
    p.wx[i] = 1e3 * u(rng); p.wy[i] = 1e3 * u(rng); p.wz[i] = 1e3 * u(rng);
  }
  return m;
}

ContactParameters parameters(const Model& m) {
  return ContactParameters::from(m.material, 2 * m.particles.radius[0]);
}

/// The pre-parallel contact search and force pass, kept as the reference.
struct Reference {
  std::vector<std::uint32_t> members, offset, nbr;
  void build(const ParticleStore& p) {
    members.clear();
    double r_max = 0;
    for (std::uint32_t i = 0; i < p.size(); ++i)
      if (p.tag[i] & tag::contact_candidate) {
        members.push_back(i);
        r_max = std::max(r_max, p.radius[i]);
      }
    CellList cells;
    cells.build(p, members, 2 * r_max + kSkin_m);
    offset.assign(1, 0);
    nbr.clear();
    for (std::uint32_t i : members) {
      cells.for_each_near(p.px[i], p.py[i], p.pz[i], [&](std::uint32_t j) {
        if (j == i) return;
        const double dx = p.px[j] - p.px[i], dy = p.py[j] - p.py[i], dz = p.pz[j] - p.pz[i];
        const double cut = p.radius[i] + p.radius[j] + kSkin_m;
        if (dx * dx + dy * dy + dz * dz < cut * cut) nbr.push_back(j);
      });
      // The kernel sums a candidate's partners in ascending id.
      std::sort(nbr.begin() + offset.back(), nbr.end());
      offset.push_back(static_cast<std::uint32_t>(nbr.size()));
    }
  }
  ContactStepStats add_forces(Model& m, const Adjacency& adj, const ContactParameters& c) const {
    ParticleStore& p = m.particles;
    ContactStepStats s = blocked_reduce<ContactStepStats>(members.size(), [&](std::size_t m0,
                                                                               std::size_t m1) {
      ContactStepStats block;
      for (std::size_t mi = m0; mi < m1; ++mi) {
        const std::uint32_t i = members[mi];
        Vec3 f, t;
        double power = 0;  // per candidate, then added exactly, as the kernel books it
        for (std::uint32_t e = offset[mi]; e < offset[mi + 1]; ++e) {
          const PairLoad l = pair_load(p, c, i, nbr[e]);
          if (!l.touching || adj.bonded(m.beams, i, nbr[e])) continue;
          f += l.force_i;
          t += l.torque_i;
          power += l.power_W;
          ++block.active_pairs;
        }
        block.power_sum_W += power;
        p.fx[i] += f.x; p.fy[i] += f.y; p.fz[i] += f.z;
        p.tx[i] += t.x; p.ty[i] += t.y; p.tz[i] += t.z;
      }
      return block;
    });
    s.dissipated_power_W = 0.5 * s.power_sum_W.value();
    s.active_pairs /= 2;
    return s;
  }
  double elastic_energy(const Model& m, const Adjacency& adj, const ContactParameters& c) const {
    ExactSum sum;
    for (std::size_t mi = 0; mi < members.size(); ++mi) {
      double e = 0;
      for (std::uint32_t x = offset[mi]; x < offset[mi + 1]; ++x) {
        const PairLoad l = pair_load(m.particles, c, members[mi], nbr[x]);
        if (l.touching && !adj.bonded(m.beams, members[mi], nbr[x])) e += l.energy_J;
      }
      sum += e;
    }
    return 0.5 * sum.value();
  }
};

void clear_loads(ParticleStore& p) {
  for (auto* v : {&p.fx, &p.fy, &p.fz, &p.tx, &p.ty, &p.tz}) std::fill(v->begin(), v->end(), 0.0);
}

bool same_bits(const std::vector<double>& a, const std::vector<double>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0;
}

struct Outcome {
  std::vector<double> fx, fy, fz, tx, ty, tz;
  double power_W = 0, energy_J = 0;
  std::size_t pairs = 0;
};

Outcome outcome(const ParticleStore& p, const ContactStepStats& s, double energy_J) {
  return {p.fx, p.fy, p.fz, p.tx, p.ty, p.tz, s.dissipated_power_W, energy_J, s.active_pairs};
}

void expect_same(const Outcome& a, const Outcome& b, const char* what) {
  SCOPED_TRACE(what);
  EXPECT_TRUE(same_bits(a.fx, b.fx) && same_bits(a.fy, b.fy) && same_bits(a.fz, b.fz));
  EXPECT_TRUE(same_bits(a.tx, b.tx) && same_bits(a.ty, b.ty) && same_bits(a.tz, b.tz));
  EXPECT_EQ(std::memcmp(&a.power_W, &b.power_W, sizeof(double)), 0) << a.power_W << " " << b.power_W;
  EXPECT_EQ(std::memcmp(&a.energy_J, &b.energy_J, sizeof(double)), 0)
      << a.energy_J << " " << b.energy_J;
  EXPECT_EQ(a.pairs, b.pairs);
}

/// Breaks every `stride`-th intact beam whose ends are both candidates (tags unchanged, so the
/// candidate count stays and no rebuild is due): pairs that were bonded at the build turn into
/// contacts.
std::size_t break_beams_between_candidates(Model& m, std::size_t stride) {
  std::size_t n = 0, seen = 0;
  for (std::size_t k = 0; k < m.beams.size(); ++k) {
    const std::uint32_t i = m.beams.i[k], j = m.beams.j[k];
    if (!m.beams.intact[k] || !(m.particles.tag[i] & tag::contact_candidate) ||
        !(m.particles.tag[j] & tag::contact_candidate))
      continue;
    if (seen++ % stride == 0) {
      m.beams.intact[k] = 0;
      ++n;
    }
  }
  return n;
}

/// Runs the contact pass (with `threads`) and the reference on copies of one model, through an
/// intact build, beams broken after the build, and a compaction.
void compare_with_reference(int threads) {
  omp_set_num_threads(threads);
  Model a = broken_block(), r = a;
  const ContactParameters c = parameters(a);
  Adjacency adj_a, adj_r;
  adj_a.build(a.particles.size(), a.beams);
  adj_r.build(r.particles.size(), r.beams);
  Contacts contacts(c, kSkin_m);
  Reference ref;
  ref.build(r.particles);
  ASSERT_GT(ref.members.size(), kBlock);

  const ContactStepStats sa = contacts.add_forces(a, adj_a, true);
  const ContactStepStats sr = ref.add_forces(r, adj_r, c);
  EXPECT_EQ(contacts.candidates(), ref.members.size());
  EXPECT_GT(sr.active_pairs, 1000u);
  expect_same(outcome(a.particles, sa, contacts.elastic_energy(a, adj_a)),
              outcome(r.particles, sr, ref.elastic_energy(r, adj_r, c)), "first build");
  // The energy the pass met on its way is the separate energy pass to the bit.
  EXPECT_TRUE(contacts.last_elastic_energy_sum() == contacts.elastic_energy_sum(a, adj_a));

  // Beams break between candidates: no rebuild, the bonded entries must notice.
  const std::size_t newly = break_beams_between_candidates(a, 7);
  ASSERT_EQ(break_beams_between_candidates(r, 7), newly);
  ASSERT_GT(newly, 100u);
  clear_loads(a.particles);
  clear_loads(r.particles);
  const std::uint64_t rebuilds = contacts.rebuilds();
  const ContactStepStats sa2 = contacts.add_forces(a, adj_a, true);
  const ContactStepStats sr2 = ref.add_forces(r, adj_r, c);
  EXPECT_EQ(contacts.rebuilds(), rebuilds);
  EXPECT_GT(sr2.active_pairs, sr.active_pairs);
  expect_same(outcome(a.particles, sa2, contacts.elastic_energy(a, adj_a)),
              outcome(r.particles, sr2, ref.elastic_energy(r, adj_r, c)), "beams broke after build");
  EXPECT_TRUE(contacts.last_elastic_energy_sum() == contacts.elastic_energy_sum(a, adj_a));

  // Compaction renumbers the beams: the energy read between steps and the next pass must still
  // see the same bonds.
  for (Model* m : {&a, &r}) break_beams_between_candidates(*m, 5);
  a.beams.compact();
  r.beams.compact();
  adj_a.build(a.particles.size(), a.beams);
  adj_r.build(r.particles.size(), r.beams);
  const double e_between = contacts.elastic_energy(a, adj_a);
  const double e_ref = ref.elastic_energy(r, adj_r, c);
  EXPECT_EQ(std::memcmp(&e_between, &e_ref, sizeof(double)), 0) << e_between << " " << e_ref;
  clear_loads(a.particles);
  clear_loads(r.particles);
  const ContactStepStats sa3 = contacts.add_forces(a, adj_a, true);
  const ContactStepStats sr3 = ref.add_forces(r, adj_r, c);
  EXPECT_EQ(contacts.rebuilds(), rebuilds);
  expect_same(outcome(a.particles, sa3, contacts.elastic_energy(a, adj_a)),
              outcome(r.particles, sr3, ref.elastic_energy(r, adj_r, c)), "after compaction");
  EXPECT_TRUE(contacts.last_elastic_energy_sum() == contacts.elastic_energy_sum(a, adj_a));
  omp_set_num_threads(omp_get_num_procs());
}

TEST(Contacts, MatchesReferenceOneThread) { compare_with_reference(1); }
TEST(Contacts, MatchesReferenceTwoThreads) { compare_with_reference(2); }

TEST(Contacts, InsertsNewCandidatesAndRebuildsWhenOneMoved) {
  Model m = broken_block(0.1, 6);
  Adjacency adj;
  adj.build(m.particles.size(), m.beams);
  Contacts contacts(parameters(m), kSkin_m);
  contacts.add_forces(m, adj, true);
  EXPECT_EQ(contacts.rebuilds(), 1u);
  contacts.add_forces(m, adj, true);
  EXPECT_EQ(contacts.rebuilds(), 1u);
  // A new candidate, reported by the beam pass: inserted (no rebuild), and it is a member.
  std::uint32_t fresh = 0;
  while (m.particles.tag[fresh] & tag::contact_candidate) ++fresh;
  const std::size_t before = contacts.candidates();
  m.particles.tag[fresh] |= tag::lost_beam;
  contacts.add_forces(m, adj, false);  // no break this step: the count is not redone
  EXPECT_EQ(contacts.insertions(), 0u);
  contacts.add_forces(m, adj, true);
  EXPECT_EQ(contacts.rebuilds(), 1u);
  EXPECT_EQ(contacts.insertions(), 1u);
  EXPECT_EQ(contacts.candidates(), before + 1);
  // A member that moved by more than half the skin.
  std::uint32_t member = 0;
  while (!(m.particles.tag[member] & tag::contact_candidate)) ++member;
  m.particles.px[member] += 0.6 * kSkin_m;
  contacts.add_forces(m, adj, false);
  EXPECT_EQ(contacts.rebuilds(), 2u);
}

/// Each member's neighbours, by particle id, from the lists' saved state.
std::map<std::uint32_t, std::vector<std::uint32_t>> neighbour_sets(const Contacts::ListState& s) {
  std::map<std::uint32_t, std::vector<std::uint32_t>> out;
  for (std::size_t m = 0; m < s.members.size(); ++m) {
    const std::size_t b = m / Contacts::kSearchBlock;
    const std::uint32_t* e =
        s.block_nbr[b].data() + (s.nbr_offset[m] - s.nbr_offset[b * Contacts::kSearchBlock]);
    out[s.members[m]].assign(e, e + (s.nbr_offset[m + 1] - s.nbr_offset[m]));
  }
  return out;
}

/// Breaks every intact beam with probability `fraction` and tags its ends, as the beam pass
/// does; returns how many particles became candidates.
std::size_t break_more(Model& m, double fraction, std::mt19937_64& rng) {
  std::bernoulli_distribution broken(fraction);
  ParticleStore& p = m.particles;
  std::size_t fresh = 0;
  for (std::size_t k = 0; k < m.beams.size(); ++k) {
    if (!m.beams.intact[k] || !broken(rng)) continue;
    m.beams.intact[k] = 0;
    for (const std::uint32_t i : {m.beams.i[k], m.beams.j[k]}) {
      fresh += !(p.tag[i] & tag::contact_candidate);
      p.tag[i] |= tag::lost_beam;
    }
  }
  return fresh;
}

/// A fracturing lattice: rounds of beams breaking (new candidates next to members, touching
/// them), first in place, then with every particle moving by up to 0.14 of the skin per round
/// (so never half the skin in all). The lists that only took insertions must give the forces,
/// torques, power, pair count and energy of lists built afresh, bit for bit; in place, also
/// the same neighbour sets.
void compare_insertion_with_fresh_build(int threads) {
  omp_set_num_threads(threads);
  Model m = broken_block(0.02);
  Adjacency adj;
  adj.build(m.particles.size(), m.beams);
  const ContactParameters c = parameters(m);
  Contacts kept(c, kSkin_m);
  kept.add_forces(m, adj, true);
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-1, 1);
  const double step_m = 0.14 * kSkin_m / std::sqrt(3.0);
  for (int round = 0; round < 6; ++round) {
    SCOPED_TRACE(round);
    const bool moving = round >= 3;
    if (moving) {
      ParticleStore& p = m.particles;
      for (std::size_t i = 0; i < p.size(); ++i) {
        p.px[i] += step_m * u(rng); p.py[i] += step_m * u(rng); p.pz[i] += step_m * u(rng);
      }
    }
    ASSERT_GT(break_more(m, 0.04, rng), 50u);
    Model r = m;
    clear_loads(m.particles);
    clear_loads(r.particles);
    const ContactStepStats sk = kept.add_forces(m, adj, true);
    Contacts fresh(c, kSkin_m);
    const ContactStepStats sf = fresh.add_forces(r, adj, true);
    EXPECT_EQ(kept.rebuilds(), 1u);
    EXPECT_EQ(kept.insertions(), static_cast<std::uint64_t>(round + 1));
    EXPECT_EQ(kept.candidates(), fresh.candidates());
    EXPECT_GT(sf.active_pairs, 100u);
    expect_same(outcome(m.particles, sk, kept.elastic_energy(m, adj)),
                outcome(r.particles, sf, fresh.elastic_energy(r, adj)), "kept and fresh lists");
    if (!moving) {
      EXPECT_TRUE(neighbour_sets(kept.list_state()) == neighbour_sets(fresh.list_state()));
    }
  }
  omp_set_num_threads(omp_get_num_procs());
}

TEST(Contacts, InsertionMatchesFreshBuildOneThread) { compare_insertion_with_fresh_build(1); }
TEST(Contacts, InsertionMatchesFreshBuildTwoThreads) { compare_insertion_with_fresh_build(2); }

TEST(Contacts, PairJoinedByTwoBeamsStaysBondedUntilBothBreak) {
  // Two overlapping particles (1 % overlap) joined twice: no contact while either beam holds.
  Model m = verify::two_particles({1, 0, 0}, 1e-4, verify::reference_material());
  ParticleStore& p = m.particles;
  p.px[1] = p.px[0] + 0.99e-4;
  ASSERT_EQ(m.beams.size(), 1u);
  m.beams.add(m.beams.i[0], m.beams.j[0], m.beams.rest_length[0],
              {m.beams.ax[0], m.beams.ay[0], m.beams.az[0]});
  for (auto& t : p.tag) t |= tag::lost_beam;
  Adjacency adj;
  adj.build(p.size(), m.beams);
  Contacts contacts(parameters(m), kSkin_m);
  EXPECT_EQ(contacts.add_forces(m, adj, true).active_pairs, 0u);
  m.beams.intact[0] = 0;
  EXPECT_EQ(contacts.add_forces(m, adj, true).active_pairs, 0u);
  m.beams.intact[1] = 0;
  clear_loads(p);
  EXPECT_EQ(contacts.add_forces(m, adj, true).active_pairs, 1u);
  EXPECT_LT(p.fx[0], 0.0);  // pushed apart
  EXPECT_GT(p.fx[1], 0.0);
}

}  // namespace

namespace {

TEST(Contacts, BeamStoredWithReversedEndsStillBonds) {
  // The store's i < j convention lets the bond lookup read one particle's beams; a store built
  // around it (ends swapped by hand) must still count as bonded.
  Model m = brisance::verify::two_particles({1, 0, 0}, 1e-4, brisance::verify::reference_material());
  brisance::ParticleStore& p = m.particles;
  p.px[1] = p.px[0] + 0.99e-4;
  ASSERT_EQ(m.beams.size(), 1u);
  std::swap(m.beams.i[0], m.beams.j[0]);
  for (auto& t : p.tag) t |= brisance::tag::lost_beam;
  brisance::Adjacency adj;
  adj.build(p.size(), m.beams);
  brisance::Contacts contacts(parameters(m), kSkin_m);
  EXPECT_EQ(contacts.add_forces(m, adj, true).active_pairs, 0u);
  m.beams.intact[0] = 0;
  EXPECT_EQ(contacts.add_forces(m, adj, true).active_pairs, 1u);
}

}  // namespace
