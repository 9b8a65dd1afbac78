// Replicas run several at once (RunControl::concurrent_replicas) give what they give one after
// another: the same state hashes, fragments, history, warnings and files; an interrupt leaves a
// checkpoint that resumes to those bits; a cancel stops every running replica.
#include <gtest/gtest.h>

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "engine/api/replica_schedule.h"
#include "engine/api/run_files.h"
#include "engine/api/run_job.h"
#include "tests/api/small_jobs.h"

namespace brisance {
namespace {

namespace fs = std::filesystem;
using json = nlohmann::json;

/// A random packing per seed in a 0.8 mm cube torn apart by an expansion (a few hundred
/// particles, dozens of fragments each).
json tiny_job(int replicas) {
  return {{"name", "concurrent"},
          {"seed", 11},
          {"replicas", replicas},
          {"scene",
           {{"kind", "box"}, {"size_mm", {0.8, 0.8, 0.8}}, {"particle_diameter_mm", 0.1}, {"packing", "random"}}},
          {"load", {{"kind", "expansion"}, {"strain_rate_per_s", 10000}}},
          {"run", {{"t_end_us", 4}, {"history_every_us", 0.5}}},
          {"analysis", {{"fit", "none"}}}};
}

/// The shrunk lab cylinder (bands, crack faces, the quiet mantle), three packings.
json small_blast_job() {
  json job = small_jobs::small_blast();
  job["replicas"] = 3;
  job["run"]["t_end_us"] = 3;
  job["analysis"] = {{"fit", "none"}};
  return job;
}

std::string read_text(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

/// history.csv without its wall-clock column.
std::string history_without_wall(const fs::path& p) {
  std::ifstream in(p);
  std::string line, out;
  int wall = -1;
  while (std::getline(in, line)) {
    std::vector<std::string> cells;
    std::stringstream ls(line);
    for (std::string c; std::getline(ls, c, ',');) cells.push_back(c);
    if (wall < 0)
      for (std::size_t k = 0; k < cells.size(); ++k)
        if (cells[k] == "wall_s") wall = static_cast<int>(k);
    for (std::size_t k = 0; k < cells.size(); ++k)
      if (static_cast<int>(k) != wall) out += cells[k] + ",";
    out += "\n";
  }
  return out;
}

/// Everything of a result that does not measure time.
json without_timings(json r) {
  r.erase("timing");
  r.erase("provenance");
  for (auto& rep : r["replicas"]) rep.erase("wall_s");
  r["history"].erase("wall_s");
  return r;
}

class ConcurrentReplicas : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("brisance_concurrent_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  static RunControl in(const fs::path& dir, int threads, bool concurrent) {
    RunControl c;
    c.output_dir = dir.string();
    c.threads = threads;
    c.concurrent_replicas = concurrent;
    c.progress_interval_s = 0;  // a report at every check
    return c;
  }
  fs::path dir_;
};

TEST(ReplicaSchedule, AsManyAtOnceAsThreadsThenTheRemainderWithMoreThreads) {
  const ReplicaPhase a = next_replica_phase(0, 5, 2, true);
  EXPECT_EQ(a.first, 0);
  EXPECT_EQ(a.count, 4);
  EXPECT_EQ(a.at_once, 2);
  EXPECT_EQ(a.threads_each, 1);
  const ReplicaPhase b = next_replica_phase(4, 5, 2, true);
  EXPECT_EQ(b.count, 1);
  EXPECT_EQ(b.at_once, 1);
  EXPECT_EQ(b.threads_each, 2);
  const ReplicaPhase c = next_replica_phase(0, 6, 4, true);  // 4 at once, then 2 with 2 threads each
  EXPECT_EQ(c.count, 4);
  EXPECT_EQ(c.at_once, 4);
  const ReplicaPhase d = next_replica_phase(4, 6, 4, true);
  EXPECT_EQ(d.at_once, 2);
  EXPECT_EQ(d.threads_each, 2);
  const ReplicaPhase off = next_replica_phase(0, 5, 2, false);
  EXPECT_EQ(off.at_once, 1);
  EXPECT_EQ(off.count, 1);
  EXPECT_EQ(off.threads_each, 2);
  EXPECT_EQ(next_replica_phase(0, 5, 1, true).at_once, 1);
}

TEST_F(ConcurrentReplicas, SameOutputsAsOneAfterAnother) {
  for (const auto& [name, job] : {std::pair<std::string, json>{"expansion", tiny_job(5)}, {"blast", small_blast_job()}}) {
    const json want = run_job(job, in(dir_ / (name + "_seq"), 2, false));
    ASSERT_EQ(want["status"], "succeeded") << name;
    // Seen running together: replica 1 reports (building or stepping) before replica 0's last report.
    std::vector<int> reports;  // the replica of each report, in order (the calls are serialised)
    RunControl control = in(dir_ / (name + "_con"), 2, true);
    control.on_progress = [&](const Progress& p) { reports.push_back(p.replica); };
    const json got = run_job(job, control);
    ASSERT_EQ(got["status"], "succeeded") << name;
    const auto first1 = std::find(reports.begin(), reports.end(), 1);
    const auto last0 = std::find(reports.rbegin(), reports.rend(), 0);
    ASSERT_TRUE(first1 != reports.end() && last0 != reports.rend()) << name;
    EXPECT_LT(first1 - reports.begin(), reports.rend() - last0 - 1)
        << name << ": replica 1 started after replica 0 ended";

    EXPECT_EQ(got["state_hash"], want["state_hash"]) << name;
    EXPECT_EQ(without_timings(got), without_timings(want)) << name;
    EXPECT_EQ(read_text(dir_ / (name + "_con") / run_files::kFragments),
              read_text(dir_ / (name + "_seq") / run_files::kFragments))
        << name;
    EXPECT_EQ(history_without_wall(dir_ / (name + "_con") / run_files::kHistory),
              history_without_wall(dir_ / (name + "_seq") / run_files::kHistory))
        << name;
    const json progress = json::parse(std::ifstream(dir_ / (name + "_con") / run_files::kProgress));
    EXPECT_EQ(progress["status"], "completed") << name;
    EXPECT_DOUBLE_EQ(progress["fraction"].get<double>(), 1.0) << name;
  }
}

// Stopped while several replicas run, the checkpoint holds the lowest unfinished replica and the
// completed ones before it; the resumed run ends with the bits of a run never stopped.
TEST_F(ConcurrentReplicas, InterruptedRunResumesToTheSameBits) {
  const json job = tiny_job(4);
  const json want = run_job(job, in(dir_ / "want", 1, false));
  ASSERT_EQ(want["status"], "succeeded");
  // Stopped once replica 0 steps (its state is saved) and once replica 2 steps (the lowest
  // unfinished one, 1 or 2, is saved with the completed ones before it). A stop at a fraction of
  // the job instead depends on the scheduling: one task may finish most of its replica before
  // the other has begun stepping, and then the saved replica is still at step 0.
  for (const int at : {0, 2}) {
    const fs::path dir = dir_ / ("stop_" + std::to_string(at));
    std::atomic<bool> stop{false};
    RunControl control = in(dir, 2, true);
    control.interrupt = &stop;
    control.on_progress = [&](const Progress& p) {
      if (p.stage == "run" && p.replica == at && p.step > 0) stop = true;
    };
    try {
      run_job(job, control);
      FAIL() << "the run was not interrupted at " << at;
    } catch (const RunInterrupted& e) {
      EXPECT_TRUE(e.checkpoint_written()) << at;
      EXPECT_EQ(e.result()["status"], "interrupted") << at;
    }
    const CheckpointContents checkpoint = read_run_checkpoint(dir);
    const int replica = checkpoint.run["replica"].get<int>();
    EXPECT_EQ(checkpoint.run["completed"].size(), static_cast<std::size_t>(replica)) << at;
    // Replica 0 is always the lowest unfinished one, and it had stepped when it was stopped.
    if (at == 0) {
      EXPECT_GT(checkpoint.simulation.steps, 0u);
    }
    std::printf("[stop while replica %d steps] checkpoint of replica %d at step %llu\n", at, replica,
                static_cast<unsigned long long>(checkpoint.simulation.steps));
    const json got = resume_job(dir, in(dir, 2, true));
    ASSERT_EQ(got["status"], "succeeded") << at;
    EXPECT_EQ(got["state_hash"], want["state_hash"]) << at;
    EXPECT_EQ(without_timings(got)["fragments"], without_timings(want)["fragments"]) << at;
    EXPECT_EQ(without_timings(got)["history"], without_timings(want)["history"]) << at;
    EXPECT_EQ(without_timings(got)["replicas"], without_timings(want)["replicas"]) << at;
    EXPECT_EQ(read_text(dir / run_files::kFragments), read_text(dir_ / "want" / run_files::kFragments)) << at;
    EXPECT_EQ(history_without_wall(dir / run_files::kHistory), history_without_wall(dir_ / "want" / run_files::kHistory))
        << at;
  }
}

// A cancel (the service's DELETE) stops every running replica at its next check.
TEST_F(ConcurrentReplicas, CancelStopsEveryRunningReplica) {
  std::atomic<bool> cancel{false};
  RunControl control = in(dir_ / "cancel", 2, true);
  control.cancel = &cancel;
  int after = 0;
  control.on_progress = [&](const Progress& p) {
    if (cancel && p.stage == "run") ++after;
    if (p.fraction >= 0.2) cancel = true;
  };
  try {
    run_job(tiny_job(4), control);
    FAIL() << "the run was not cancelled";
  } catch (const RunCancelled& e) {
    EXPECT_EQ(e.result()["status"], "cancelled");
    if (e.result().contains("replicas")) {
      EXPECT_LE(e.result()["replicas"].size(), 2u);
    }
  }
  // At most the other running replica's report that had passed its check when the cancel came.
  EXPECT_LE(after, 1);
}

}  // namespace
}  // namespace brisance
