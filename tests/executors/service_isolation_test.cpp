// `brisance serve` with the default local executor, as a process: a crashing job fails alone
// while the service goes on, a child does not outlive a service killed with SIGKILL, and a job
// whose service and child both died resumes from its checkpoint to the uninterrupted bits.
#include <signal.h>

#include <chrono>
#include <fstream>
#include <iostream>
#include <sstream>
#include <thread>

#include <httplib.h>

#include "../server/server_process.h"
#include "executor_test_support.h"
#include "server/executors/child_process.h"

namespace brisance::server {
namespace {

using namespace testing;
using nlohmann::json;

const std::string kFake = std::string(BRISANCE_SOURCE_DIR) + "/tests/executors/fake_brisance.sh";

json get(httplib::Client& c, const std::string& path, int* status = nullptr) {
  auto r = c.Get(path.c_str());
  if (status) *status = r ? r->status : -1;
  return r ? json::parse(r->body, nullptr, false) : json();
}

std::int64_t submit(httplib::Client& c, const json& job) {
  auto r = c.Post("/v1/jobs", job.dump(), "application/json");
  EXPECT_TRUE(r && r->status == 202) << (r ? r->body : httplib::to_string(r.error()));
  return r && r->status == 202 ? json::parse(r->body).value("id", std::int64_t{0}) : 0;
}

json wait_final(httplib::Client& c, std::int64_t id, int seconds) {
  const auto end = std::chrono::steady_clock::now() + std::chrono::seconds(seconds);
  json st;
  while (std::chrono::steady_clock::now() < end) {
    st = get(c, "/v1/jobs/" + std::to_string(id));
    const std::string s = st.value("state", "");
    if (s == "succeeded" || s == "failed" || s == "cancelled") break;
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  return st;
}

/// Processes whose working directory is `dir` (the local executor runs each child in its folder).
std::vector<pid_t> processes_in(const std::filesystem::path& dir) {
  std::vector<pid_t> out;
  for (const auto& e : std::filesystem::directory_iterator("/proc")) {
    std::error_code ec;
    auto cwd = std::filesystem::read_symlink(e.path() / "cwd", ec);
    if (!ec && cwd == dir) out.push_back(std::stoi(e.path().filename()));
  }
  return out;
}

TEST(ServiceIsolation, ACrashingJobFailsAloneAndTheServiceGoesOn) {
  ScratchDir d;
  const std::string db = (d.path / "s.db").string(), log = (d.path / "serve.log").string();
  ServerProcess srv(db, log, {"--run-binary", kFake});
  ASSERT_GT(srv.port(), 0);
  httplib::Client c("127.0.0.1", srv.port());
  c.set_read_timeout(30);
  const json crashed = wait_final(c, submit(c, box_job("crash", 1.0, 1.0)), 60);
  EXPECT_EQ(crashed.value("state", ""), "failed") << crashed.dump();
  EXPECT_NE(crashed.value("error", "").find("crashed: killed by signal 11 (Segmentation fault)"),
            std::string::npos) << crashed.dump();
  EXPECT_TRUE(srv.alive()) << "the crash took the service down";
  int status = 0;
  get(c, "/healthz", &status);
  EXPECT_EQ(status, 200);
  const json failed = wait_final(c, submit(c, box_job("fail", 1.0, 1.0)), 60);
  EXPECT_EQ(failed.value("state", ""), "failed");
  EXPECT_NE(failed.value("error", "").find("energy balance error 0.5"), std::string::npos) << failed.dump();
  std::cout << "[isolation] crash: " << crashed.value("error", "") << "\n[isolation] then: "
            << failed.value("error", "") << "\n";
}

TEST(ServiceIsolation, AChildDoesNotOutliveAServiceKilledWithSigkill) {
  ScratchDir d;
  const std::string db = (d.path / "s.db").string(), log = (d.path / "serve.log").string();
  ServerProcess srv(db, log);
  ASSERT_GT(srv.port(), 0);
  httplib::Client c("127.0.0.1", srv.port());
  c.set_read_timeout(30);
  const std::int64_t id = submit(c, box_job("orphan", 1.0, 5000.0));
  const auto job_dir = std::filesystem::path(db + ".spool") / ("job-" + std::to_string(id));
  std::vector<pid_t> children;
  const auto end = std::chrono::steady_clock::now() + std::chrono::seconds(120);
  while (std::chrono::steady_clock::now() < end && get(c, "/v1/jobs/" + std::to_string(id)).value("progress", 0.0) <= 0)
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  children = processes_in(job_dir);
  ASSERT_FALSE(children.empty()) << "no child runs in " << job_dir;
  ASSERT_NE(srv.signal_and_wait(SIGKILL, std::chrono::seconds(10)), -1);
  const auto t0 = std::chrono::steady_clock::now();
  while (!processes_in(job_dir).empty() && std::chrono::steady_clock::now() - t0 < std::chrono::seconds(30))
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_TRUE(processes_in(job_dir).empty()) << "the child outlived the service by 30 s";
  for (pid_t p : processes_in(job_dir)) ::kill(p, SIGKILL);  // not left behind when this fails
  std::cout << "[orphan] child " << children[0] << " ended " << s << " s after the service's SIGKILL\n";
}

TEST(ServiceIsolation, SigtermStopsAChildThatIgnoresItWithinTheGrace) {
  ScratchDir d;
  const std::string db = (d.path / "s.db").string(), log = (d.path / "serve.log").string();
  ServerProcess srv(db, log, {"--run-binary", kFake, "--grace", "1"});
  ASSERT_GT(srv.port(), 0);
  httplib::Client c("127.0.0.1", srv.port());
  c.set_read_timeout(30);
  const std::int64_t id = submit(c, box_job("stubborn", 1.0, 1.0));  // traps SIGINT and SIGTERM
  const auto end = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (std::chrono::steady_clock::now() < end && get(c, "/v1/jobs/" + std::to_string(id)).value("progress", 0.0) <= 0)
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  const auto t0 = std::chrono::steady_clock::now();
  const int status = srv.signal_and_wait(SIGTERM, std::chrono::seconds(30));
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  ASSERT_NE(status, -1) << "the service did not stop";
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0);
  EXPECT_LT(s, 1 + 2.0) << "--grace 1";
  EXPECT_TRUE(processes_in(std::filesystem::path(db + ".spool") / ("job-" + std::to_string(id))).empty());
  // Re-queued, attempt given back, for the next start.
  ServerProcess again(db, (d.path / "serve2.log").string(), {"--workers", "0"});
  httplib::Client c2("127.0.0.1", again.port());
  const json st = get(c2, "/v1/jobs/" + std::to_string(id));
  EXPECT_EQ(st.value("state", ""), "queued") << st.dump();
  EXPECT_EQ(st.value("attempts", -1), 0);
  std::cout << "[stop] SIGTERM to the service with a child ignoring it: exited after " << s << " s (--grace 1)\n";
}


/// Runs a job under a service, ends that service (`machine_crash`: service and child killed at
/// once, so only the scheduled checkpoint survives; else SIGTERM, so the child writes one more),
/// restarts it, and checks the job continues from the checkpoint to the uninterrupted bits.
void resume_after_the_service_ends(bool machine_crash) {
  ScratchDir d;
  json job = box_job("resumed", 1.0, 30.0);
  job["run"]["checkpoint_every_us"] = 10.0;
  job["run"]["progress_interval_s"] = 0.05;
  // The uninterrupted run, by the CLI the local executor runs.
  {
    std::ofstream(d.path / "job.json") << job.dump();
    const CommandResult ref = run_command({BRISANCE_BINARY, "run", (d.path / "job.json").string(), "--out",
                                           (d.path / "ref").string(), "--quiet", "--threads", "1"}, 600);
    ASSERT_EQ(ref.exit_code, 0) << ref.err;
  }
  const std::string want = read_json(d.path / "ref" / "result.json").value("state_hash", "");
  ASSERT_FALSE(want.empty());

  const std::string db = (d.path / "s.db").string();
  std::int64_t id = 0;
  std::filesystem::path job_dir, run_dir;
  std::uint64_t checkpoint_step = 0;
  {
    ServerProcess srv(db, (d.path / "serve1.log").string(), {"--grace", "30"});
    ASSERT_GT(srv.port(), 0);
    httplib::Client c("127.0.0.1", srv.port());
    c.set_read_timeout(30);
    id = submit(c, job);
    job_dir = std::filesystem::path(db + ".spool") / ("job-" + std::to_string(id));
    run_dir = job_dir / "run";
    // Wait for the run's first scheduled checkpoint (progress.json names it).
    const auto end = std::chrono::steady_clock::now() + std::chrono::seconds(300);
    json progress;
    while (std::chrono::steady_clock::now() < end) {
      progress = read_json(run_dir / "progress.json");
      if (progress.is_object() && progress["checkpoint"].is_object()) break;
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    ASSERT_TRUE(progress.is_object() && progress["checkpoint"].is_object()) << progress.dump();
    ASSERT_EQ(progress.value("status", ""), "running") << "the run ended before it could be killed";
    const std::vector<pid_t> children = processes_in(job_dir);
    ASSERT_FALSE(children.empty());
    if (machine_crash) {
      // As far as the job can tell, the machine died: the child is frozen so that it cannot write
      // a checkpoint on the SIGTERM its dying parent sends, then both are killed.
      for (pid_t p : children) ::kill(p, SIGSTOP);
      ASSERT_NE(srv.signal_and_wait(SIGKILL, std::chrono::seconds(10)), -1);
      for (pid_t p : children) ::kill(p, SIGKILL);
    } else {
      ASSERT_NE(srv.signal_and_wait(SIGTERM, std::chrono::seconds(60)), -1);
      EXPECT_EQ(read_json(run_dir / "progress.json").value("status", ""), "interrupted");
    }
    const auto t0 = std::chrono::steady_clock::now();
    while (!processes_in(job_dir).empty() && std::chrono::steady_clock::now() - t0 < std::chrono::seconds(10))
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    ASSERT_TRUE(processes_in(job_dir).empty());
    checkpoint_step = read_json(run_dir / "progress.json")["checkpoint"].value("step", std::uint64_t{0});
    ASSERT_GT(checkpoint_step, 0u);
    ASSERT_TRUE(std::filesystem::exists(run_dir / "checkpoint.bin"));
  }
  ServerProcess again(db, (d.path / "serve2.log").string(), {"--keep-spool"});  // for its log.txt
  ASSERT_GT(again.port(), 0);
  httplib::Client c("127.0.0.1", again.port());
  c.set_read_timeout(30);
  const json st = wait_final(c, id, 600);
  ASSERT_EQ(st.value("state", ""), "succeeded") << st.dump() << "\n" << again.log();
  EXPECT_EQ(st.value("attempts", -1), 1) << "the restart must not spend an attempt";
  auto r = c.Get(("/v1/jobs/" + std::to_string(id) + "/result").c_str());
  ASSERT_TRUE(r && r->status == 200);
  const json result = json::parse(r->body);
  EXPECT_EQ(result.value("state_hash", ""), want);
  // It continued (the log says so), rather than starting over.
  std::ifstream log_file(run_dir / "log.txt");
  std::stringstream log;
  log << log_file.rdbuf();
  EXPECT_NE(log.str().find("resuming replica 1/1 at step " + std::to_string(checkpoint_step)), std::string::npos)
      << log.str();
  std::cout << "[resume] " << (machine_crash ? "service and child killed" : "service stopped (SIGTERM)")
            << ", checkpoint at step " << checkpoint_step
            << "; resumed to state_hash " << result.value("state_hash", "") << " (uninterrupted " << want << ")\n";
}

TEST(ServiceIsolation, AJobWhoseServiceAndChildDiedResumesFromItsCheckpointToTheSameBits) {
  resume_after_the_service_ends(true);
}

TEST(ServiceIsolation, AJobOfAStoppedServiceResumesFromTheCheckpointItsChildWroteOnSigterm) {
  resume_after_the_service_ends(false);
}

}  // namespace
}  // namespace brisance::server
