// Checkpoints of a run split over the MPI ranks: the state the ranks gather at a step is the
// one-process run's state at that step (particles, beams, exact sums, loads, bond damping), and
// a run resumed from it, on these ranks or on one process, steps on to the same bits as the
// one-process run that was never stopped.
#include <gtest/gtest.h>

#include <functional>

#include "engine/api/state_hash.h"
#include "engine/loads/initial_velocity.h"
#include "engine/parallel/mpi_run.h"
#include "tests/mpi/rank_fixture.h"

namespace brisance {
namespace {

using parallel::Comm;

/// The parts of a checkpoint's kernel state that do not depend on list or compaction history.
void expect_same_state(const SimulationState& a, const SimulationState& b) {
  EXPECT_EQ(a.time_s, b.time_s);
  EXPECT_EQ(a.steps, b.steps);
  EXPECT_EQ(a.broken_total, b.broken_total);
  EXPECT_EQ(a.started, b.started);
  EXPECT_EQ(a.initial_total_J, b.initial_total_J);
  EXPECT_EQ(a.energy_scale_J, b.energy_scale_J);
  for (auto f : {&SimulationState::damping_dissipated_J, &SimulationState::bond_damping_dissipated_J,
                 &SimulationState::broken_energy_J, &SimulationState::broken_power_W,
                 &SimulationState::contact_onset_J, &SimulationState::contact_power_kicks_W,
                 &SimulationState::contact_rate_eighths, &SimulationState::contact_power_W,
                 &SimulationState::contact_rate})
    EXPECT_TRUE(a.*f == b.*f) << (a.*f).value() << " vs " << (b.*f).value();
  EXPECT_EQ(a.bond_damping.fx, b.bond_damping.fx);
  EXPECT_EQ(a.bond_damping.tz, b.bond_damping.tz);
  ASSERT_EQ(a.loads.size(), b.loads.size());
  for (std::size_t k = 0; k < a.loads.size(); ++k) EXPECT_EQ(a.loads[k], b.loads[k]) << "load " << k;
}

struct Reference {
  Model at_checkpoint;
  SimulationState state;
  std::vector<EnergyAccount> energies;  // after the checkpoint, every `every` steps
  std::uint64_t final_hash = 0;
  ParticleStore final_particles;
};

using Prepare = std::function<void(Model&)>;

/// The scene and loads as a run builds them (every rank builds the same), `prepare` applied.
struct Fresh {
  test::JobSetup s;
  std::vector<std::unique_ptr<Load>> loads;
  Fresh(const test::JobSetup& setup, const Prepare& prepare) : s(setup) {
    prepare(s.model);
    loads = job_loads(s.job, s.model);
  }
};

/// The job on one process, stopped at step k (its checkpoint) and stepped on to n.
Reference one_process(const test::JobSetup& setup, const Prepare& prepare, int k, int n, int every) {
  Fresh f(setup, prepare);
  Simulation a(f.s.model, f.s.settings);
  for (auto& l : f.loads) a.add_load(std::move(l));
  a.start();
  for (int s = 1; s <= k; ++s) a.step();
  Reference r;
  r.at_checkpoint = f.s.model;
  r.state = a.state();
  for (int s = k + 1; s <= n; ++s) {
    a.step();
    if (s % every == 0 || s == n) r.energies.push_back(a.energy());
  }
  EXPECT_GT(a.broken_beams(), 0u) << "the comparison should cover fracture";
  r.final_hash = state_hash(f.s.model.particles);
  r.final_particles = f.s.model.particles;
  return r;
}

/// Steps k+1..n of `sim` against the reference's energies and final particles (`gather` gives
/// the whole particles on rank 0, null elsewhere).
void step_on(Simulation& sim, const Reference& ref, int k, int n, int every,
             const std::function<Model()>& gather, bool root) {
  std::size_t e = 0;
  for (int s = k + 1; s <= n; ++s) {
    sim.step();
    if (s % every == 0 || s == n) test::expect_same_energy(ref.energies.at(e++), sim.energy(), s);
  }
  const Model whole = gather();
  if (!root) return;
  EXPECT_EQ(state_hash(whole.particles), ref.final_hash);
  EXPECT_EQ(whole.particles.px, ref.final_particles.px);
  EXPECT_EQ(whole.particles.wz, ref.final_particles.wz);
}

void checkpoint_round_trip(const test::JobSetup& setup, const Prepare& prepare, int k, int n, int every) {
  Comm comm;
  const bool root = comm.rank() == 0;
  const Reference ref = one_process(setup, prepare, k, n, every);
  parallel::MpiRankSplit split(comm);

  // Split from the start to step k: what the ranks gather is the one-process checkpoint.
  Model gathered;
  SimulationState gathered_state;
  {
    Fresh f(setup, prepare);
    f.s.settings.contact_d_min_m = min_diameter_m(f.s.model.particles);
    auto part = split.split(f.s.model, f.loads, f.s.settings.neighbor_skin_m, f.s.settings.dt_s);
    ASSERT_EQ(part->checkpoint_refusal(), "");
    Simulation b(part->model(), f.s.settings);
    b.set_exchange(&part->exchange());
    for (auto& l : f.loads) b.add_load(std::move(l));
    b.start();
    for (int s = 1; s <= k; ++s) b.step();
    gathered = part->gather();
    gathered_state = part->gather_state(b.state());
    if (root) {
      EXPECT_EQ(state_hash(gathered.particles), state_hash(ref.at_checkpoint.particles));
      EXPECT_EQ(gathered.particles.fx, ref.at_checkpoint.particles.fx);
      EXPECT_EQ(gathered.particles.tag, ref.at_checkpoint.particles.tag);
      expect_same_state(gathered_state, ref.state);
    }
  }
  // The one-process checkpoint resumed on these ranks.
  {
    Fresh f(setup, prepare);
    f.s.settings.contact_d_min_m = min_diameter_m(f.s.model.particles);
    f.s.model.particles = ref.at_checkpoint.particles;
    f.s.model.beams = ref.at_checkpoint.beams;
    f.s.model.beams.compact();
    auto part = split.split(f.s.model, f.loads, f.s.settings.neighbor_skin_m, f.s.settings.dt_s);
    Simulation c(part->model(), f.s.settings);
    c.set_exchange(&part->exchange());
    for (auto& l : f.loads) c.add_load(std::move(l));
    c.restore(part->scatter_state(ref.state));
    step_on(c, ref, k, n, every, [&] { return part->gather(); }, root);
  }
  // The split run's checkpoint resumed on one process (rank 0 alone: no collective calls).
  if (root) {
    Fresh f(setup, prepare);
    f.s.model.particles = gathered.particles;
    f.s.model.beams = gathered.beams;
    Simulation d(f.s.model, f.s.settings);
    for (auto& l : f.loads) d.add_load(std::move(l));
    d.restore(gathered_state);
    step_on(d, ref, k, n, every, [&] { return f.s.model; }, true);
  }
}

TEST(RankCheckpoint, CrackCubeCheckpointIsTheOneProcessStateAndResumesToTheSameBits) {
  // Flank pressure and confinement: several faces' per-particle work meters and release flags.
  const test::JobSetup s =
      test::job_setup("crack_cube.json", {"scene.size_mm=2.4", "load.P_app_MPa=40", "load.p0=-0.2"});
  checkpoint_round_trip(s, [](Model&) {}, 90, 200, 50);
}

TEST(RankCheckpoint, BlastedCylinderCheckpointResumesToTheSameBits) {
  // Borehole pressure and the quiet mantle's dashpots.
  const test::JobSetup s = test::job_setup("cylinder_blast.json",
                                           {"scene.diameter_mm=60", "scene.length_mm=50",
                                            "scene.particle_diameter_mm=2", "load.P_peak_MPa=400"});
  checkpoint_round_trip(s, [](Model&) {}, 70, 150, 40);
}

TEST(RankCheckpoint, BondDampedBoxCheckpointResumesToTheSameBits) {
  // The bond dashpots' per-particle loads of the last beam pass go into the next kick.
  const test::JobSetup s = test::job_setup("quickstart.json", {"material.bond_damping_per_us=2"});
  checkpoint_round_trip(s, [](Model& m) { set_expansion_velocity(m.particles, 3000); }, 50, 120, 35);
}

}  // namespace
}  // namespace brisance
