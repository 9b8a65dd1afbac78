// `mpirun -np R brisance run JOB --threads T` against the same job on one process: the same
// state_hash and the same result (energies, fragments, fits) for any R × T, on the quickstart,
// a coarse blasted cylinder and a crack cube; and failures that stop every rank with a reason.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "engine/io/job_schema.h"

namespace {

namespace fs = std::filesystem;
using nlohmann::json;

struct Outcome {
  int exit_code = -1;
  std::string err;
};

std::string read_text(const fs::path& p) {
  std::ifstream in(p);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

class Ranks : public ::testing::Test {
 protected:
  void SetUp() override {
    std::string templ = (fs::temp_directory_path() / "brisance-ranks-XXXXXX").string();
    dir_ = ::mkdtemp(templ.data());
  }
  void TearDown() override {
    std::error_code ec;
    fs::remove_all(dir_, ec);
  }
  /// `mpirun -np ranks COMMAND` (ranks 0: no mpirun) in the test directory.
  Outcome launch(int ranks, const std::string& command) {
    const fs::path err = dir_ / ".stderr";
    const std::string mpirun = ranks > 0 ? std::string("'" BRISANCE_MPIEXEC
                                                       "' --allow-run-as-root "
                                                       "--oversubscribe --bind-to none -np ") +
                                               std::to_string(ranks) + " "
                                         : std::string();
    const std::string cmd = "cd '" + dir_.string() + "' && OMP_WAIT_POLICY=passive " + mpirun +
                            command + " >/dev/null 2>'" + err.string() + "' </dev/null";
    const int status = std::system(cmd.c_str());
    Outcome o;
    o.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    o.err = read_text(err);
    return o;
  }
  /// Runs the example job with `sets` on `ranks` × `threads` and returns its result.
  json run(const std::string& example, const std::string& sets, int ranks, int threads) {
    const std::string out = "out_" + std::to_string(ranks) + "x" + std::to_string(threads);
    const Outcome o =
        launch(ranks, std::string("'" BRISANCE_BINARY "' run '") + BRISANCE_SOURCE_DIR +
                          "/examples/" + example + "' --quiet --out " + out + " --threads " +
                          std::to_string(threads) + " " + sets);
    EXPECT_EQ(o.exit_code, 0) << o.err;
    return json::parse(read_text(dir_ / out / "result.json"));
  }
  fs::path dir_;
};

/// The history columns only a whole model gives (engine/io/history.h).
constexpr const char* kWholeModelHistory[] = {"intact_beams", "fragments", "largest_fragment",
                                               "contact_candidates"};

/// The parts of a result that must not depend on how the run was split.
json physics_of(json r) {
  for (const char* k : {"timing", "provenance", "decomposition", "vtk"}) r.erase(k);
  for (auto& rep : r["replicas"]) rep.erase("wall_s");
  // A rank's part of the model cannot count beams or fragments: a split run leaves these history
  // columns null (expect_split_recorded checks that), the others but the wall time must agree.
  if (r.contains("history")) {
    for (const char* c : kWholeModelHistory) r["history"].erase(c);
    r["history"].erase("wall_s");
  }
  return r;
}

void expect_same_result(const json& one, const json& split, const std::string& what) {
  EXPECT_EQ(split["state_hash"], one["state_hash"]) << what;
  EXPECT_EQ(split["energy"], one["energy"]) << what;
  EXPECT_EQ(split["fragments"], one["fragments"]) << what;
  EXPECT_TRUE(physics_of(split) == physics_of(one)) << what << ": results differ beyond the hash";
}

void expect_split_recorded(const json& r, int ranks) {
  EXPECT_EQ(r["provenance"]["ranks"], ranks);
  ASSERT_TRUE(r.contains("decomposition"));
  EXPECT_EQ(r["decomposition"]["particles_per_rank"].size(), static_cast<std::size_t>(ranks));
  EXPECT_GE(r["decomposition"]["particles_imbalance"].get<double>(), 1.0);
  ASSERT_TRUE(r.contains("history"));
  for (const char* c : kWholeModelHistory) {
    ASSERT_TRUE(r["history"].contains(c)) << c;
    for (const auto& v : r["history"][c]) EXPECT_TRUE(v.is_null()) << c << ": " << v;
  }
  for (const auto& problem : brisance::validate_result(r))
    ADD_FAILURE() << "result schema: " << problem;
}

TEST_F(Ranks, QuickstartIsTheSameOnAnyRanksAndThreads) {
  const std::string sets = "--set run.t_end_us=2";
  const json one = run("quickstart.json", sets, 0, 1);
  ASSERT_GT(one["broken_beams"].get<long>(), 0);
  const json two_threads = run("quickstart.json", sets, 0, 2);
  expect_same_result(one, two_threads, "1 x 2");
  for (const auto& [ranks, threads] : {std::pair{2, 1}, std::pair{3, 1}, std::pair{2, 2}}) {
    const json split = run("quickstart.json", sets, ranks, threads);
    expect_same_result(one, split, std::to_string(ranks) + " x " + std::to_string(threads));
    expect_split_recorded(split, ranks);
  }
}

TEST_F(Ranks, CoarseBlastedCylinderIsTheSameOnTwoAndThreeRanks) {
  const std::string sets = "--set scene.particle_diameter_mm=6 --set run.t_end_us=40";
  const json one = run("cylinder_blast.json", sets, 0, 1);
  ASSERT_GT(one["broken_beams"].get<long>(), 0);
  expect_same_result(one, run("cylinder_blast.json", sets, 2, 1), "2 x 1");
  expect_same_result(one, run("cylinder_blast.json", sets, 3, 1), "3 x 1");
}

TEST_F(Ranks, CrackCubeIsTheSameOnTwoAndThreeRanks) {
  const std::string sets = "--set scene.size_mm=2.4 --set run.t_end_us=4";
  const json one = run("crack_cube.json", sets, 0, 1);
  expect_same_result(one, run("crack_cube.json", sets, 2, 1), "2 x 1");
  expect_same_result(one, run("crack_cube.json", sets, 3, 2), "3 x 2");
}

TEST_F(Ranks, BondDampedQuickstartIsTheSameOnTwoRanks) {
  // The bond dashpots read both ends' velocities, so a beam across the cut needs its ghost end's
  // velocity of this very step.
  const std::string sets = "--set run.t_end_us=2 --set material.bond_damping_per_us=2";
  const json one = run("quickstart.json", sets, 0, 1);
  ASSERT_GT(one["energy"]["bond_damping_dissipated_J"].get<double>(), 0);
  ASSERT_GT(one["broken_beams"].get<long>(), 0);
  const json split = run("quickstart.json", sets, 2, 1);
  expect_same_result(one, split, "2 x 1, bond damping");
  expect_split_recorded(split, 2);
}

/// `mpirun -np ranks COMMAND` started in the background (its pid is mpirun's).
pid_t launch_background(const fs::path& dir, int ranks, const std::string& command, const fs::path& err) {
  const std::string cmd = "cd '" + dir.string() + "' && OMP_WAIT_POLICY=passive exec '" BRISANCE_MPIEXEC
                          "' --allow-run-as-root --oversubscribe --bind-to none -np " +
                          std::to_string(ranks) + " " + command + " >/dev/null 2>'" + err.string() + "' </dev/null";
  const pid_t pid = ::fork();
  if (pid == 0) {
    ::execl("/bin/sh", "sh", "-c", cmd.c_str(), static_cast<char*>(nullptr));
    ::_exit(127);
  }
  return pid;
}

int exit_code_of(pid_t pid) {
  int status = 0;
  if (::waitpid(pid, &status, 0) != pid) return -1;
  return WIFEXITED(status) ? WEXITSTATUS(status) : -WTERMSIG(status);
}

// Checkpoints of a split run: SIGUSR2 to mpirun (forwarded to every rank) stops the run on 2
// ranks after rank 0 wrote the one-process checkpoint, every rank exits 4, and `brisance resume`
// on 1, 2 and 3 ranks ends with the result of the one-process run that was never stopped.
TEST_F(Ranks, CheckpointOnTwoRanksResumesOnOneTwoAndThreeToTheUninterruptedResult) {
  const std::string sets =
      "--set run.t_end_us=3 --set run.checkpoint_every_us=0.4 --set run.history_every_us=0.25 "
      "--set 'analysis.fit=\"none\"'";
  const json want = run("quickstart.json", sets, 0, 1);
  ASSERT_GT(want["broken_beams"].get<long>(), 0);

  const fs::path err = dir_ / "split.stderr";
  const pid_t mpirun = launch_background(dir_, 2,
                                         std::string("'" BRISANCE_BINARY "' run '") + BRISANCE_SOURCE_DIR +
                                             "/examples/quickstart.json' --quiet --out split --threads 1 " + sets,
                                         err);
  ASSERT_GT(mpirun, 0);
  bool appeared = false;
  for (int k = 0; k < 6000 && !appeared; ++k) {
    appeared = fs::exists(dir_ / "split" / "checkpoint.bin");
    if (!appeared) ::usleep(20000);
  }
  ASSERT_TRUE(appeared) << read_text(err);
  ::kill(mpirun, SIGUSR2);
  const int code = exit_code_of(mpirun);
  ASSERT_EQ(code, 4) << read_text(err);
  ASSERT_TRUE(fs::exists(dir_ / "split" / "checkpoint.bin"));
  const json stopped = json::parse(read_text(dir_ / "split" / "result.json"));
  EXPECT_EQ(stopped["status"], "interrupted");
  EXPECT_NE(read_text(dir_ / "split" / "log.txt").find("checkpoint at step"), std::string::npos);

  for (int ranks : {0, 2, 3}) {
    const std::string got = "resumed_on_" + std::to_string(ranks);
    fs::copy(dir_ / "split", dir_ / got, fs::copy_options::recursive);
    const Outcome o = launch(ranks, std::string("'" BRISANCE_BINARY "' resume ") + got + " --quiet --threads 1");
    ASSERT_EQ(o.exit_code, 0) << ranks << " ranks: " << o.err;
    const json r = json::parse(read_text(dir_ / got / "result.json"));
    expect_same_result(want, r, "resumed on " + std::to_string(ranks) + " ranks");
    EXPECT_EQ(r["provenance"]["ranks"], ranks == 0 ? 1 : ranks);
    ASSERT_TRUE(r["provenance"].contains("resumes"));
    EXPECT_EQ(r["provenance"]["resumes"].back()["ranks"], ranks == 0 ? 1 : ranks);
    EXPECT_FALSE(fs::exists(dir_ / got / "checkpoint.bin"));
  }
}

TEST_F(Ranks, FailureOnRankZeroStopsEveryRankWithItsReason) {
  fs::create_directories(dir_ / "blocked");
  std::ofstream(dir_ / "blocked" / "out") << "a file where the output folder should go";
  const Outcome o = launch(2, std::string("'" BRISANCE_BINARY "' run '") + BRISANCE_SOURCE_DIR +
                                  "/examples/quickstart.json' --quiet --out blocked/out");
  EXPECT_EQ(o.exit_code, 2) << o.err;
  EXPECT_NE(o.err.find("exists and is not a directory"), std::string::npos) << o.err;
}

TEST_F(Ranks, FailureOnAnotherRankReachesRankZero) {
  const Outcome o = launch(3, "'" BRISANCE_FAILURE_DRILL "'");
  EXPECT_EQ(o.exit_code, 3) << o.err;
  EXPECT_NE(o.err.find("run failed: rank 1: planted failure in the drill"), std::string::npos)
      << o.err;
}

}  // namespace
