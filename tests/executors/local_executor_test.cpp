// The local executor: each job a child `brisance run`, its ending turned into the job's state.
// Real runs for success, progress, cancel, stop and the memory limit; a stand-in script
// (fake_brisance.sh) for the endings a real run reaches only by accident (crash, kill, odd exit).
#include <fcntl.h>
#include <signal.h>
#include <sys/file.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <fstream>
#include <regex>
#include <set>
#include <sstream>
#include <thread>

#include "executor_test_support.h"
#include "server/executors/child_process.h"
#include "server/executors/job_resources.h"
#include "server/executors/local_executor.h"

namespace brisance::server {
namespace {

using namespace testing;
using Kind = ExecutionOutcome::Kind;
using nlohmann::json;

const std::string kFake = std::string(BRISANCE_SOURCE_DIR) + "/tests/executors/fake_brisance.sh";

LocalExecutorOptions options(const ScratchDir& d, const std::string& binary = BRISANCE_BINARY) {
  LocalExecutorOptions o;
  o.binary = binary;
  o.spool = d.path / "spool";
  o.poll_s = 0.05;
  o.cancel_kill_after_s = 1;
  o.stop_kill_after_s = 1;
  return o;
}

/// Runs the executor on a thread; `poke` runs on the test thread while it works.
ExecutionOutcome run_async(Executor& ex, const JobRecord& job, TestContext& tc,
                           const std::function<void()>& poke) {
  ExecutionContext ctx = tc.make();
  ExecutionOutcome out;
  std::thread t([&] { out = ex.run(job, ctx); });
  poke();
  t.join();
  return out;
}

bool wait_until(const std::function<bool()>& cond, double seconds) {
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  while (std::chrono::steady_clock::now() < end) {
    if (cond()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return cond();
}

TEST(LocalExecutor, RunsARealJobInAChildProcessAndReportsItsProgress) {
  ScratchDir d;
  LocalExecutor ex(options(d));
  TestContext tc;
  const JobRecord job = claimed(1, box_job("local-ok", 1.0, 20.0));
  ExecutionOutcome out = ex.run(job, tc.make());
  ASSERT_EQ(kind_name(out.kind), std::string("succeeded")) << out.reason;
  EXPECT_TRUE(out.result.contains("fragments"));
  EXPECT_EQ(out.result["provenance"]["job_hash"], job.spec_hash);
  EXPECT_GE(tc.progress_count(), 1u) << "no progress came through progress.json";
  const auto dir = d.path / "spool" / "job-1";
  EXPECT_TRUE(std::filesystem::exists(dir / "stderr.txt"));
  EXPECT_FALSE(std::filesystem::exists(dir / "run" / "vtk")) << "the service writes no snapshots";
  EXPECT_TRUE(std::filesystem::exists(dir / "run" / "progress.json"));
  ex.cleanup(job, JobState::succeeded);
  EXPECT_FALSE(std::filesystem::exists(dir));
}

TEST(LocalExecutor, CancelStopsTheChildAndKeepsItsPartialResult) {
  ScratchDir d;
  LocalExecutor ex(options(d));
  TestContext tc;
  const JobRecord job = claimed(2, box_job("local-cancel", 1.0, 2000.0));
  auto t0 = std::chrono::steady_clock::now();
  double cancel_to_end_s = 0;
  ExecutionOutcome out = run_async(ex, job, tc, [&] {
    ASSERT_TRUE(wait_until([&] { return tc.progress_count() > 0; }, 120)) << "no progress";
    t0 = std::chrono::steady_clock::now();
    tc.cancel = tc.halt = true;
  });
  cancel_to_end_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_EQ(kind_name(out.kind), std::string("cancelled")) << out.reason;
  EXPECT_TRUE(out.result.is_object()) << "the run's partial result.json";
  // Cancelled, not interrupted: the child got the cancel signal, not the checkpoint-and-stop one.
  EXPECT_EQ(out.result.value("status", ""), "cancelled") << out.result.dump().substr(0, 300);
  EXPECT_LT(cancel_to_end_s, 10);
  std::cout << "[cancel] the child stopped " << cancel_to_end_s << " s after SIGUSR1\n";
}

TEST(LocalExecutor, AStoppingServiceRequeuesTheJob) {
  ScratchDir d;
  LocalExecutor ex(options(d));
  TestContext tc;
  const JobRecord job = claimed(3, box_job("local-stop", 1.0, 2000.0));
  ExecutionOutcome out = run_async(ex, job, tc, [&] {
    ASSERT_TRUE(wait_until([&] { return tc.progress_count() > 0; }, 120)) << "no progress";
    tc.stop = tc.halt = true;
  });
  EXPECT_EQ(kind_name(out.kind), std::string("requeue")) << out.reason;
  EXPECT_TRUE(std::filesystem::exists(d.path / "spool" / "job-3")) << "kept for the resume";
}

TEST(LocalExecutor, RanksNeedABrisanceBuiltWithMpi) {
  ScratchDir d;
  LocalExecutor ex(options(d, kFake));  // its --version names no MPI
  json job = validate_job(box_job("ranks", 1.0, 1.0));
  EXPECT_NO_THROW(ex.check(job));
  job["resources"]["ranks"] = 4;
  try {
    ex.check(job);
    ADD_FAILURE() << "ranks = 4 accepted by a build without MPI";
  } catch (const InputError& e) {
    EXPECT_EQ(e.pointer(), "/resources/ranks");
    EXPECT_NE(std::string(e.what()).find("needs a brisance built with MPI"), std::string::npos) << e.what();
  }
}

TEST(LocalExecutor, RanksRunUnderMpirunToTheBitsOfOneProcess) {
  if (!runs_mpi(BRISANCE_BINARY)) GTEST_SKIP() << BRISANCE_BINARY << " is built without MPI";
  ScratchDir d;
  LocalExecutor ex(options(d));
  json job = box_job("local-ranks", 2.2, 1.0);  // ≥ 2 particle blocks: one a rank
  TestContext one;
  ExecutionOutcome single = ex.run(claimed(70, job), one.make());
  ASSERT_EQ(kind_name(single.kind), std::string("succeeded")) << single.reason;
  job["resources"] = {{"ranks", 2}, {"threads_per_rank", 1}};
  ASSERT_NO_THROW(ex.check(validate_job(job)));
  TestContext two;
  ExecutionOutcome split = ex.run(claimed(71, job), two.make());
  ASSERT_EQ(kind_name(split.kind), std::string("succeeded")) << split.reason;
  EXPECT_EQ(split.result["state_hash"], single.result["state_hash"]);
  EXPECT_GE(two.progress_count(), 1u);
  std::cout << "[ranks] 1 process and mpirun -np 2: state_hash " << single.result["state_hash"] << " / "
            << split.result["state_hash"] << "\n";
}

TEST(LocalExecutor, AStoppedRankedJobResumesOnItsRanksToTheBitsOfOneProcess) {
  if (!runs_mpi(BRISANCE_BINARY)) GTEST_SKIP() << BRISANCE_BINARY << " is built without MPI";
  ScratchDir d;
  LocalExecutorOptions o = options(d);
  o.stop_kill_after_s = 60;  // the ranks' checkpoint, not the kill, must end the stopped run
  LocalExecutor ex(o);
  json job = box_job("ranks-stop", 2.2, 2.5);  // ~340 steps: stopped after its first check (step 50)
  job["run"]["progress_interval_s"] = 0.05;
  TestContext one;
  const ExecutionOutcome single = ex.run(claimed(80, job), one.make());
  ASSERT_EQ(kind_name(single.kind), std::string("succeeded")) << single.reason;

  job["resources"] = {{"ranks", 2}, {"threads_per_rank", 1}};
  const JobRecord ranked = claimed(81, job);
  TestContext tc;
  const ExecutionOutcome stopped = run_async(ex, ranked, tc, [&] {
    ASSERT_TRUE(wait_until([&] {
      std::lock_guard lock(tc.mutex);
      return !tc.progress.empty() && tc.progress.back().step > 0;
    }, 300)) << "no stepping progress";
    tc.stop = tc.halt = true;
  });
  ASSERT_EQ(kind_name(stopped.kind), std::string("requeue")) << stopped.reason;
  const auto run_dir = d.path / "spool" / "job-81" / "run";
  const json progress = read_json(run_dir / "progress.json");
  // "interrupted" is written by rank 0 after the checkpoint; mpirun's kill would leave "running".
  EXPECT_EQ(progress.value("status", ""), "interrupted") << progress.dump();
  ASSERT_TRUE(progress["checkpoint"].is_object()) << progress.dump();
  const auto step = progress["checkpoint"].value("step", std::uint64_t{0});
  ASSERT_GT(step, 0u);

  TestContext again;
  const ExecutionOutcome resumed = ex.run(ranked, again.make());
  ASSERT_EQ(kind_name(resumed.kind), std::string("succeeded")) << resumed.reason;
  EXPECT_EQ(resumed.result["state_hash"], single.result["state_hash"]);
  std::ifstream log_file(run_dir / "log.txt");
  std::stringstream log;
  log << log_file.rdbuf();
  EXPECT_NE(log.str().find("resuming replica 1/1 at step " + std::to_string(step)), std::string::npos)
      << "the re-run started over instead of continuing:\n" << log.str();
  std::cout << "[ranks stop] stopped at step " << step << ", resumed on 2 ranks to "
            << resumed.result["state_hash"] << " (one process " << single.result["state_hash"] << ")\n";
}

struct Ending {
  const char* name;
  Kind kind;
  const char* reason_has;
};

TEST(LocalExecutor, EveryWayAChildEndsBecomesAStateAndAReason) {
  const Ending cases[] = {
      {"crash", Kind::failed, "crashed: killed by signal 11"},
      {"crash", Kind::failed, "about to dereference a null pointer"},  // its stderr
      {"killed", Kind::failed, "killed by signal 9"},
      {"fail", Kind::failed, "run failed: energy balance error 0.5"},
      {"bad", Kind::failed, "invalid job"},
      {"no-result", Kind::failed, "left no result.json"},
      {"odd-exit", Kind::failed, "exited with status 7"},
  };
  ScratchDir d;
  LocalExecutor ex(options(d, kFake));
  std::int64_t id = 10;
  for (const Ending& c : cases) {
    TestContext tc;
    ExecutionOutcome out = ex.run(claimed(++id, box_job(c.name, 1.0, 1.0)), tc.make());
    EXPECT_EQ(kind_name(out.kind), std::string(kind_name(c.kind))) << c.name << ": " << out.reason;
    EXPECT_NE(out.reason.find(c.reason_has), std::string::npos) << c.name << ": " << out.reason;
    if (std::string(c.name) == "fail") {
      EXPECT_EQ(out.result.value("status", ""), "failed");
    }
    std::cout << "[" << c.name << "] " << out.reason << "\n";
  }
}

TEST(LocalExecutor, ASignalFromOutsideRequeuesAndAStubbornChildIsKilled) {
  ScratchDir d;
  LocalExecutor ex(options(d, kFake));
  {
    // Someone else (systemd stopping the unit, an administrator) sends SIGTERM to the child.
    TestContext tc;
    const JobRecord job = claimed(30, box_job("sleep", 1.0, 1.0));
    ExecutionOutcome out = run_async(ex, job, tc, [&] {
      ASSERT_TRUE(wait_until([&] { return tc.progress_count() > 0; }, 30));
      // The child's pid is not exposed: find it (and its own children) by working directory.
      for (const auto& e : std::filesystem::directory_iterator("/proc")) {
        std::error_code ec;
        auto cwd = std::filesystem::read_symlink(e.path() / "cwd", ec);
        if (!ec && cwd == d.path / "spool" / "job-30") ::kill(std::stoi(e.path().filename()), SIGTERM);
      }
    });
    EXPECT_EQ(kind_name(out.kind), std::string("requeue")) << out.reason;
    EXPECT_NE(out.reason.find("stopped from outside"), std::string::npos) << out.reason;
  }
  {
    TestContext tc;
    const JobRecord job = claimed(31, box_job("stubborn", 1.0, 1.0));
    auto t0 = std::chrono::steady_clock::now();
    ExecutionOutcome out = run_async(ex, job, tc, [&] {
      ASSERT_TRUE(wait_until([&] { return tc.progress_count() > 0; }, 30));  // it ignores signals now
      t0 = std::chrono::steady_clock::now();
      tc.cancel = tc.halt = true;
    });
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    EXPECT_EQ(kind_name(out.kind), std::string("cancelled")) << out.reason;
    EXPECT_NE(out.reason.find("killed"), std::string::npos) << out.reason;
    EXPECT_GE(s, 1.0);  // cancel_kill_after_s
    EXPECT_LT(s, 10.0);
  }
}

TEST(LocalExecutor, TheChildKeepsOnlyItsLockOfTheServicesDescriptors) {
  ScratchDir d;
  LocalExecutor ex(options(d, kFake));
  // Stands for the service's listening socket and database lock: not close-on-exec.
  // Numbered high so it cannot coincide with the lock's descriptor 3 in the child.
  int opened = ::open("/dev/null", O_RDONLY);
  ASSERT_GE(opened, 0);
  int held = ::fcntl(opened, F_DUPFD, 20);
  ::close(opened);
  ASSERT_GE(held, 20);
  TestContext tc;
  ex.run(claimed(40, box_job("fds", 1.0, 1.0)), tc.make());
  ::close(held);
  std::ifstream in(d.path / "spool" / "job-40" / "run" / "fds.txt");
  std::set<int> fds;
  for (int fd; in >> fd;) fds.insert(fd);
  EXPECT_TRUE(fds.count(3)) << "the spool lock";
  EXPECT_FALSE(fds.count(held)) << "inherited a descriptor of the service";
  for (int fd : fds) EXPECT_TRUE(fd <= 3 || fd == 255) << "unexpected descriptor " << fd;  // 255: bash's script
}

TEST(LocalExecutor, WaitsForALeftoverChildToReleaseTheJobFolder) {
  ScratchDir d;
  LocalExecutor ex(options(d, kFake));
  const auto dir = d.path / "spool" / "job-50";
  std::filesystem::create_directories(dir);
  // A child of a service that died, still writing its checkpoint, holds the lock.
  int fd = ::open((dir / "lock").c_str(), O_RDWR | O_CREAT, 0644);
  ASSERT_EQ(::flock(fd, LOCK_EX), 0);
  TestContext tc;
  auto t0 = std::chrono::steady_clock::now();
  ExecutionOutcome out = run_async(ex, claimed(50, box_job("odd-exit", 1.0, 1.0)), tc, [&] {
    std::this_thread::sleep_for(std::chrono::milliseconds(700));
    EXPECT_FALSE(std::filesystem::exists(dir / "stderr.txt")) << "started while the folder was held";
    ::close(fd);
  });
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_GE(s, 0.7) << "started while the leftover held the folder";
  EXPECT_NE(out.reason.find("exited with status 7"), std::string::npos) << out.reason;
}

/// "needs an estimated 0.0307 GiB" from the engine's refusal: its memory estimate of a scene.
double estimated_bytes(const json& job) {
  ScratchDir d;
  json tiny = job;
  tiny["limits"] = {{"memory_fraction", 1e-9}};
  std::ofstream(d.path / "job.json") << tiny.dump();
  CommandResult r = run_command({BRISANCE_BINARY, "run", (d.path / "job.json").string(), "--out",
                                 (d.path / "out").string(), "--quiet"}, 120);
  std::smatch m;
  if (!std::regex_search(r.err, m, std::regex(R"(needs an estimated ([0-9.e+-]+) GiB)"))) return -1;
  return std::stod(m[1].str()) * (1 << 30);
}

TEST(LocalExecutor, AJobAboveItsMemoryLimitIsStoppedAndReportedAsOutOfMemory) {
  // limits.memory_fraction is checked twice: against the scene's estimate before the run, and
  // as the child's hard limit (RLIMIT_DATA). The estimate counts the model, not the threads'
  // stacks; a limit 8 MiB above it lets the scene in, but not a 4-thread run whose three extra
  // threads reserve 16 MiB of stack each.
  ::setenv("OMP_STACKSIZE", "16M", 1);
  json job = box_job("local-oom", 2.0, 1.0);
  job["resources"] = {{"threads_per_rank", 4}};
  const double estimate = estimated_bytes(job);
  ASSERT_GT(estimate, 0) << "could not read the engine's memory estimate";
  const double limit = estimate + 8.0 * (1 << 20);
  job["limits"] = {{"memory_fraction", limit / double(physical_ram_bytes())}};

  ScratchDir d;
  LocalExecutor ex(options(d));
  TestContext tc;
  ExecutionOutcome out = ex.run(claimed(60, job), tc.make());
  EXPECT_EQ(kind_name(out.kind), std::string("failed")) << out.reason;
  EXPECT_NE(out.reason.find("out of memory"), std::string::npos) << out.reason;
  EXPECT_NE(out.reason.find("limits.memory_fraction"), std::string::npos) << out.reason;
  std::cout << "[memory] estimate " << estimate / (1 << 20) << " MiB, limit " << limit / (1 << 20)
            << " MiB -> " << out.reason << "\n";

  // The same job with the default limit runs: the failure above was the limit's doing.
  job.erase("limits");
  TestContext again;
  EXPECT_EQ(kind_name(ex.run(claimed(61, job), again.make()).kind), std::string("succeeded"));
  ::unsetenv("OMP_STACKSIZE");
}

}  // namespace
}  // namespace brisance::server
