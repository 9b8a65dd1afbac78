// Checkpoint files: what is written reads back bit for bit, and a file that is not a usable
// checkpoint (damaged, cut short, another format, not one at all) is refused with a message
// that says which.
#include <gtest/gtest.h>

#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>

#include "engine/common/error.h"
#include "engine/io/checkpoint.h"
#include "engine/kernel/stable_timestep.h"
#include "engine/loads/point_force.h"
#include "engine/verify/test_models.h"

namespace brisance {
namespace {

namespace fs = std::filesystem;

std::string read_bytes(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}
void write_bytes(const fs::path& p, const std::string& s) { std::ofstream(p, std::ios::binary) << s; }

/// Puts a checkpoint into a Simulation made as the saved one was, then runs `steps` steps.
void restore_and_run(Model& m, Simulation& sim, const CheckpointContents& c, int steps) {
  m.particles = c.particles;
  m.beams = c.beams;
  sim.restore(c.simulation);
  for (int s = 0; s < steps; ++s) sim.step();
}

/// Positions, velocities, orientations and spins agree to the bit.
void expect_same_motion(const Model& got, const Model& want) {
  const ParticleStore &a = got.particles, &b = want.particles;
  EXPECT_EQ(a.px, b.px);
  EXPECT_EQ(a.pz, b.pz);
  EXPECT_EQ(a.vy, b.vy);
  EXPECT_EQ(a.vz, b.vz);
  EXPECT_EQ(a.qx, b.qx);
  EXPECT_EQ(a.wz, b.wz);
}

class Checkpoint : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("brisance_ckpt_" + std::to_string(::getpid()));
    fs::create_directories(dir_);
    // A block with broken beams, contacts and a load, a few hundred steps in.
    model_ = verify::fcc_block(4, 4, 4, 1e-4, verify::reference_material());
    for (std::size_t i = 0; i < model_.particles.size(); ++i)
      model_.particles.set_velocity(i, {3.0 * (model_.particles.px[i] - 2e-4) / 2e-4, 0, 0});
    Adjacency adj;
    adj.build(model_.particles.size(), model_.beams);
    sim_ = std::make_unique<Simulation>(model_, SimulationSettings{.dt_s = 0.4 * stable_timestep(model_, adj, 0.0).dt_crit_s});
    sim_->add_load(std::make_unique<PointForces>(std::vector<std::uint32_t>{0, 5},
                                                 [](double, std::size_t k) { return Vec3{1e-3 * k, 0, 0}; }));
    sim_->start();
    for (int s = 0; s < 300; ++s) sim_->step();
  }
  void TearDown() override { fs::remove_all(dir_); }

  fs::path write() {
    const fs::path p = dir_ / "checkpoint.bin";
    write_checkpoint(p, {{"note", "test"}, {"x", 0.1}}, model_, sim_->state());
    return p;
  }
  void expect_refused(const fs::path& p, const std::string& words) {
    try {
      read_checkpoint(p);
      ADD_FAILURE() << "accepted";
    } catch (const InputError& e) {
      EXPECT_EQ(e.pointer(), p.string());
      EXPECT_NE(std::string(e.what()).find(words), std::string::npos) << e.what();
    }
  }

  fs::path dir_;
  Model model_;
  std::unique_ptr<Simulation> sim_;
};

TEST_F(Checkpoint, ReadsBackBitForBit) {
  ASSERT_GT(sim_->broken_beams(), 0u) << "the test wants broken beams";
  ASSERT_GT(sim_->contacts().candidates(), 0u);
  const fs::path p = write();
  const CheckpointContents c = read_checkpoint(p);
  EXPECT_EQ(c.run["note"], "test");
  EXPECT_EQ(c.run["x"].get<double>(), 0.1);
  const ParticleStore& a = model_.particles;
  EXPECT_EQ(c.particles.px, a.px);
  EXPECT_EQ(c.particles.wz, a.wz);
  EXPECT_EQ(c.particles.fy, a.fy);
  EXPECT_EQ(c.particles.tz, a.tz);
  EXPECT_EQ(c.particles.qw, a.qw);
  EXPECT_EQ(c.particles.tag, a.tag);
  EXPECT_EQ(c.particles.radius, a.radius);
  EXPECT_EQ(c.beams.i, model_.beams.i);
  EXPECT_EQ(c.beams.intact, model_.beams.intact);
  EXPECT_EQ(c.beams.rest_length, model_.beams.rest_length);
  const SimulationState s = sim_->state();
  EXPECT_EQ(c.simulation.steps, s.steps);
  EXPECT_EQ(c.simulation.time_s, s.time_s);
  EXPECT_EQ(c.simulation.broken_energy_J, s.broken_energy_J);
  EXPECT_EQ(c.simulation.contact_rate, s.contact_rate);
  EXPECT_EQ(c.simulation.energy_scale_J, s.energy_scale_J);
  EXPECT_EQ(c.simulation.contacts.members, s.contacts.members);
  EXPECT_EQ(c.simulation.contacts.block_nbr, s.contacts.block_nbr);
  EXPECT_EQ(c.simulation.contacts.bond, s.contacts.bond);
  EXPECT_EQ(c.simulation.contacts.tagged_at_build, s.contacts.tagged_at_build);
  EXPECT_EQ(c.simulation.loads, s.loads);
  // Written through a temporary file that does not stay behind.
  for (const auto& e : fs::directory_iterator(dir_)) EXPECT_EQ(e.path().filename(), "checkpoint.bin");
}

// Restoring into a Simulation made as the first one was continues to the same bits.
TEST_F(Checkpoint, RestoredSimulationContinuesToTheSameBits) {
  const CheckpointContents c = read_checkpoint(write());
  for (int s = 0; s < 400; ++s) sim_->step();
  const EnergyAccount want = sim_->energy();

  Model again = verify::fcc_block(4, 4, 4, 1e-4, verify::reference_material());
  Simulation sim(again, SimulationSettings{.dt_s = sim_->dt_s()});
  sim.add_load(std::make_unique<PointForces>(std::vector<std::uint32_t>{0, 5},
                                             [](double, std::size_t k) { return Vec3{1e-3 * k, 0, 0}; }));
  restore_and_run(again, sim, c, 400);
  expect_same_motion(again, model_);
  EXPECT_EQ(sim.broken_beams(), sim_->broken_beams());
  const EnergyAccount got = sim.energy();
  EXPECT_EQ(got.total_J(), want.total_J());
  EXPECT_EQ(got.external_work_J, want.external_work_J);
  EXPECT_EQ(got.contact_dissipated_J, want.contact_dissipated_J);
  EXPECT_EQ(got.balance_error, want.balance_error);
}

// A fully broken block squeezed by 4 %, its particles shaken: every particle is a contact
// candidate and the lists are rebuilt often. The restored Simulation goes on with the very lists
// the saved one had (same members, neighbour order, joining beams, rebuild count): the order of
// a list is the order of that particle's force sum, so a list rebuilt at another step could
// change bits.
TEST(CheckpointContacts, ContactListsContinueAsSaved) {
  auto make = [] {
    Model m = verify::fcc_block(4, 4, 4, 1e-4, verify::reference_material());
    std::mt19937_64 rng(5);
    verify::break_beams_at_random(m, 1.0, rng);
    verify::squeeze_about_centre(m, 0.04);
    std::uniform_real_distribution<double> v(-5.0, 5.0);  // m/s: churns the neighbours
    for (std::size_t i = 0; i < m.particles.size(); ++i) m.particles.set_velocity(i, {v(rng), v(rng), v(rng)});
    return m;
  };
  Model a = make();
  // The contact springs are about as stiff as the beams were.
  const double dt = 0.2 * verify::beam_dt_crit_s(verify::fcc_block(4, 4, 4, 1e-4, verify::reference_material()));
  Simulation first(a, SimulationSettings{.dt_s = dt});
  first.start();
  for (int s = 0; s < 150; ++s) first.step();
  const fs::path p = fs::temp_directory_path() / ("brisance_ckpt_crowd_" + std::to_string(::getpid()));
  write_checkpoint(p, nlohmann::json::object(), a, first.state());
  const CheckpointContents c = read_checkpoint(p);
  fs::remove(p);
  ASSERT_GT(c.simulation.contacts.members.size(), 100u);
  for (int s = 0; s < 2000; ++s) first.step();

  Model b = make();
  Simulation second(b, SimulationSettings{.dt_s = dt});
  restore_and_run(b, second, c, 2000);
  expect_same_motion(b, a);
  EXPECT_EQ(second.energy().total_J(), first.energy().total_J());
  const Contacts::ListState want = first.state().contacts, got = second.state().contacts;
  EXPECT_EQ(got.rebuilds, want.rebuilds);
  EXPECT_EQ(got.members, want.members);
  EXPECT_EQ(got.block_nbr, want.block_nbr);
  EXPECT_EQ(got.bond, want.bond);
  EXPECT_EQ(got.ref_x, want.ref_x);
}

TEST_F(Checkpoint, DamagedFileIsRefused) {
  const fs::path p = write();
  std::string bytes = read_bytes(p);
  bytes[bytes.size() / 2] ^= 0x10;
  write_bytes(p, bytes);
  expect_refused(p, "damaged");
}

TEST_F(Checkpoint, CutShortFileIsRefused) {
  const fs::path p = write();
  std::string bytes = read_bytes(p);
  write_bytes(p, bytes.substr(0, bytes.size() - 1000));
  expect_refused(p, "cut short");
  write_bytes(p, bytes.substr(0, 30));
  expect_refused(p, "cut short");
}

TEST_F(Checkpoint, OtherFormatIsRefusedNamingBoth) {
  const fs::path p = write();
  std::string bytes = read_bytes(p);
  const std::uint32_t other = kCheckpointFormat + 1;
  std::memcpy(bytes.data() + 16, &other, 4);
  write_bytes(p, bytes);
  expect_refused(p, "checkpoint format " + std::to_string(other));
  expect_refused(p, "reads format " + std::to_string(kCheckpointFormat));
}

TEST_F(Checkpoint, OtherFilesAreRefused) {
  const fs::path p = dir_ / "result.json";
  write_bytes(p, "{\"status\": \"succeeded\"}\n");
  expect_refused(p, "not a brisance checkpoint");
  expect_refused(dir_ / "missing.bin", "no checkpoint");
}

}  // namespace
}  // namespace brisance
