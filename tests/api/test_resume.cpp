// A run continued from its checkpoint ends with the bits of the run that was never stopped:
// state_hash, every energy account and every history row, for each kind of load (each keeps its
// own state), across replicas, on another thread count, and after an interrupt.
#include <gtest/gtest.h>

#include <unistd.h>

#include <atomic>
#include <filesystem>
#include <fstream>

#include "engine/api/run_files.h"
#include "engine/api/run_job.h"
#include "engine/io/history.h"
#include "tests/api/small_jobs.h"

namespace brisance {
namespace {

namespace fs = std::filesystem;
using json = nlohmann::json;

using small_jobs::example;

struct Case {
  const char* name;
  json job;
};

std::vector<Case> cases() {
  std::vector<Case> c;
  c.push_back({"expansion_two_replicas",
               {{"seed", 3},
                {"replicas", 2},
                {"scene", {{"kind", "box"}, {"size_mm", {0.8, 0.8, 0.8}}, {"particle_diameter_mm", 0.1},
                           {"packing", "random"}}},
                {"load", {{"kind", "expansion"}, {"strain_rate_per_s", 10000}}},
                {"run", {{"t_end_us", 3}}}}});
  json crack = example("crack_cube");
  crack["scene"]["size_mm"] = 1.2;
  crack["scene"]["crack"]["width_mm"] = 0.6;
  crack["run"]["t_end_us"] = 3;
  c.push_back({"crack_pressure", crack});
  json blast = small_jobs::small_blast();
  blast["run"]["t_end_us"] = 6;
  blast["replicas"] = 2;  // the band sums carry over from the first packing
  c.push_back({"borehole_quiet_mantle_bands", blast});
  // The post-peak push's scopes that read the beams (their sets are rebuilt at every step).
  for (const char* scope : {"bonded_only", "crack_faces"}) {
    json push = small_jobs::small_blast();
    push["run"]["t_end_us"] = 6;
    push["load"]["post_scope"] = scope;
    push["load"]["post_fraction"] = 0.05;
    c.push_back({scope, push});
  }
  for (const char* kind : {"inflation", "grinding"}) c.push_back({kind, small_jobs::tiny_body_force(kind)});
  json disk = example("disk");
  disk["scene"]["diameter_mm"] = 30;
  disk["scene"]["hole_diameter_mm"] = 4;
  disk["load"]["P_peak_MPa"] = 30;
  disk["run"]["t_end_us"] = 4;
  c.push_back({"disk_planar_borehole", disk});
  for (auto& k : c) k.job["analysis"] = {{"fit", "none"}};
  return c;
}

class Resume : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("brisance_resume_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  static RunControl in(const fs::path& dir, int threads) {
    RunControl c;
    c.output_dir = dir.string();
    c.threads = threads;
    return c;
  }

  /// Same bits: state hash, energies, the history but for its wall-clock column.
  static void expect_same_run(const json& want, const json& got, const std::string& what) {
    EXPECT_EQ(got["status"], "succeeded") << what;
    EXPECT_EQ(got["state_hash"], want["state_hash"]) << what;
    EXPECT_EQ(got["energy"], want["energy"]) << what;
    EXPECT_EQ(got["broken_beams"], want["broken_beams"]) << what;
    EXPECT_EQ(got["fragments"], want["fragments"]) << what;
    EXPECT_EQ(got["replicas"].size(), want["replicas"].size()) << what;
    for (const char* k : {"bands", "disk", "grinding"}) {
      if (want.contains(k)) {
        EXPECT_EQ(got[k], want[k]) << what << ": " << k;
      }
    }
    for (const auto& [column, values] : want["history"].items()) {
      if (column != "wall_s") {
        EXPECT_EQ(got["history"][column], values) << what << ": history " << column;
      }
    }
  }

  fs::path dir_;
};

TEST_F(Resume, EveryLoadContinuesToTheSameBits) {
  for (Case& c : cases()) {
    const double t_end = c.job["run"]["t_end_us"].get<double>();
    c.job["run"]["checkpoint_every_us"] = 0.55 * t_end;  // one checkpoint per replica
    const fs::path dir = dir_ / c.name;
    const json want = run_job(c.job, in(dir, 1));
    ASSERT_EQ(want["status"], "succeeded") << c.name;
    ASSERT_TRUE(fs::exists(dir / run_files::kCheckpoint)) << c.name;
    const CheckpointContents checkpoint = read_run_checkpoint(dir);
    EXPECT_EQ(checkpoint.run["replica"], c.job.value("replicas", 1) - 1) << c.name;
    EXPECT_GT(checkpoint.simulation.steps, 0u) << c.name;
    const json got = resume_job(dir, in(dir, 2));
    expect_same_run(want, got, c.name);
    std::printf("[%s] %s particles, %s steps, checkpoint at step %llu of replica %d, %s broken beams\n", c.name,
                want["scene"]["particles"].dump().c_str(), want["timing"]["steps"].dump().c_str(),
                static_cast<unsigned long long>(checkpoint.simulation.steps), checkpoint.run["replica"].get<int>(),
                want["broken_beams"].dump().c_str());
    ASSERT_TRUE(got["provenance"].contains("resumes")) << c.name;
    EXPECT_EQ(got["provenance"]["resumes"][0]["step"], checkpoint.simulation.steps) << c.name;
    // history.csv holds the rows of the result, once each.
    std::ifstream csv(dir / run_files::kHistory);
    std::size_t lines = 0;
    for (std::string l; std::getline(csv, l);) ++lines;
    EXPECT_EQ(lines, 1 + got["history"]["step"].size()) << c.name;
  }
}

// An interrupt (SIGTERM's flag) stops the run after a checkpoint; resuming it finishes the run.
TEST_F(Resume, InterruptedRunResumesToTheSameBits) {
  Case c = cases().front();
  c.job["replicas"] = 1;
  const json want = run_job(c.job, in(dir_ / "want", 1));
  std::atomic<bool> stop{false};
  RunControl control = in(dir_ / "run", 1);
  control.progress_interval_s = 0;  // a report at every check
  control.interrupt = &stop;
  std::uint64_t stopped_at = 0;
  control.on_progress = [&](const Progress& p) {
    if (p.fraction >= 0.5 && !stop) {
      stop = true;
      stopped_at = p.step;
    }
  };
  try {
    run_job(c.job, control);
    FAIL() << "the run was not interrupted";
  } catch (const RunInterrupted& e) {
    EXPECT_TRUE(e.checkpoint_written());
    EXPECT_EQ(e.result()["status"], "interrupted");
  }
  const CheckpointContents checkpoint = read_run_checkpoint(dir_ / "run");
  ASSERT_GT(stopped_at, 0u);
  EXPECT_EQ(checkpoint.simulation.steps, stopped_at);
  const json progress = json::parse(std::ifstream(dir_ / "run" / run_files::kProgress));
  EXPECT_EQ(progress["status"], "interrupted");
  EXPECT_EQ(progress["checkpoint"]["step"], stopped_at);
  const json got = resume_job(dir_ / "run", in(dir_ / "run", 2));
  expect_same_run(want, got, "interrupted");
}

// Without an output folder an interrupt still stops the run, and says nothing can resume it.
TEST_F(Resume, InterruptWithoutFolderWritesNoCheckpoint) {
  Case c = cases().front();
  std::atomic<bool> stop{true};
  RunControl control;
  control.interrupt = &stop;
  try {
    run_job(c.job, control);
    FAIL() << "the run was not interrupted";
  } catch (const RunInterrupted& e) {
    EXPECT_FALSE(e.checkpoint_written());
  }
}

// The scene rebuilt at resume must be the one checkpointed: a job whose scene changed (here
// edited inside the checkpoint's run record, as another build's scene builder would) is refused.
TEST_F(Resume, ChangedSceneIsRefused) {
  Case c = cases().front();
  c.job["replicas"] = 1;
  c.job["run"]["checkpoint_every_us"] = 1;
  run_job(c.job, in(dir_, 1));
  CheckpointContents checkpoint = read_run_checkpoint(dir_);
  checkpoint.run["job"]["seed"] = 4;
  try {
    resume_job(std::move(checkpoint), dir_, in(dir_, 1));
    FAIL() << "resumed onto another scene";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("scene rebuilt"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace brisance
