// `brisance serve --executor slurm` against a real one-node Slurm cluster (slurm_cluster.h): a
// job runs through sbatch to a stored result, a running job is cancelled, and a Slurm job keeps
// running through a killed and a stopped service and is stored once by the next one.
#include <chrono>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <sstream>
#include <thread>

#include <gtest/gtest.h>
#include <httplib.h>
#include <nlohmann/json.hpp>

#include "../server/server_process.h"
#include "server/sqlite_db.h"
#include "slurm_cluster.h"

namespace brisance::server {
namespace {

using namespace testing;
using nlohmann::json;

class SlurmService : public ::testing::Test {
 protected:
  void SetUp() override {
    if (std::string why = SlurmCluster::unavailable(); !why.empty()) {
      // CI sets BRISANCE_REQUIRE_SLURM=1: there a missing cluster is a failure, not a skip.
      if (const char* r = std::getenv("BRISANCE_REQUIRE_SLURM"); r && std::string(r) == "1")
        FAIL() << "BRISANCE_REQUIRE_SLURM=1 but no Slurm here: " << why;
      GTEST_SKIP() << "no Slurm here: " << why;
    }
    cluster_ = std::make_unique<SlurmCluster>();
    ASSERT_TRUE(cluster_->ready()) << "the one-node cluster did not come up:\n" << cluster_->diagnostics();
    db_ = (cluster_->dir() / "jobs.db").string();
    spool_ = (cluster_->dir() / "spool").string();
  }

  std::unique_ptr<ServerProcess> serve(const std::string& log_name) {
    auto p = std::make_unique<ServerProcess>(
        db_, (cluster_->dir() / log_name).string(),
        std::vector<std::string>{"--executor", "slurm", "--spool", spool_, "--poll", "0.3", "--workers", "2"});
    return p;
  }

  static std::unique_ptr<httplib::Client> client(const ServerProcess& p) {
    auto c = std::make_unique<httplib::Client>("127.0.0.1", p.port());
    c->set_read_timeout(30);
    return c;
  }

  static json get(httplib::Client& c, const std::string& path) {
    auto r = c.Get(path.c_str());
    return r ? json::parse(r->body, nullptr, false) : json();
  }

  static std::int64_t submit(httplib::Client& c, const json& job) {
    auto r = c.Post("/v1/jobs", job.dump(), "application/json");
    EXPECT_TRUE(r && r->status == 202) << (r ? r->body : httplib::to_string(r.error()));
    return r && r->status == 202 ? json::parse(r->body).value("id", std::int64_t{0}) : 0;
  }

  static bool eventually(const std::function<bool()>& cond, int seconds) {
    const auto end = std::chrono::steady_clock::now() + std::chrono::seconds(seconds);
    while (std::chrono::steady_clock::now() < end) {
      if (cond()) return true;
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
    }
    return cond();
  }

  /// The Slurm job id the store holds for job `id` (jobs.executor_ref).
  std::string slurm_id(std::int64_t id) const {
    Connection c(db_, false, 5000);
    auto s = c.prepare("SELECT coalesce(executor_ref, '') FROM jobs WHERE id = ?1");
    s.bind(1, id);
    return s.step() ? s.text(0) : "";
  }

  std::int64_t result_rows(std::int64_t id) const {
    Connection c(db_, false, 5000);
    auto s = c.prepare("SELECT count(*) FROM results WHERE job_id = ?1");
    s.bind(1, id);
    s.step();
    return s.int64(0);
  }

  std::string file_text(const std::string& path) const {
    std::ifstream in(path);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
  }

  static json box_job(const std::string& name, double t_end_us) {
    return {{"name", name},
            {"seed", 4},
            {"scene", {{"kind", "box"}, {"size_mm", {1.0, 1.0, 1.0}}, {"particle_diameter_mm", 0.1},
                       {"packing", "fcc"}}},
            {"load", {{"kind", "expansion"}, {"strain_rate_per_s", 3000.0}}},
            {"run", {{"t_end_us", t_end_us}, {"progress_interval_s", 0.2}}},
            {"resources", {{"threads_per_rank", 1}}}};
  }

  std::unique_ptr<SlurmCluster> cluster_;
  std::string db_, spool_;
};

TEST_F(SlurmService, AJobRunsThroughSbatchToAStoredResult) {
  auto srv = serve("serve.log");
  ASSERT_GT(srv->port(), 0) << file_text((cluster_->dir() / "serve.log").string());
  auto c = client(*srv);
  const std::int64_t id = submit(*c, box_job("slurm-ok", 20));
  ASSERT_GT(id, 0);
  std::vector<std::string> states_seen;
  std::string sid;
  ASSERT_TRUE(eventually([&] {
    if (sid.empty()) sid = slurm_id(id);
    if (!sid.empty()) {
      std::string q = SlurmCluster::queue_state(sid);
      if (!q.empty() && (states_seen.empty() || states_seen.back() != q)) states_seen.push_back(q);
    }
    std::string s = get(*c, "/v1/jobs/" + std::to_string(id)).value("state", "");
    return s == "succeeded" || s == "failed" || s == "cancelled";
  }, 300)) << file_text((cluster_->dir() / "serve.log").string());
  json st = get(*c, "/v1/jobs/" + std::to_string(id));
  ASSERT_EQ(st["state"], "succeeded") << st.dump() << "\n" << file_text((cluster_->dir() / "serve.log").string());
  ASSERT_FALSE(sid.empty()) << "no Slurm job id stored";
  json result = get(*c, "/v1/jobs/" + std::to_string(id) + "/result");
  EXPECT_TRUE(result.contains("fragments"));
  EXPECT_EQ(result_rows(id), 1);
  const std::string final_state = SlurmCluster::job_state(sid);
  EXPECT_EQ(final_state, "COMPLETED 0:0");
  std::string seen;
  for (const auto& s : states_seen) seen += s + " ";
  std::cout << "[slurm] job " << id << " = sbatch job " << sid << "; squeue states seen: " << seen
            << "; scontrol: " << final_state << "; fragments " << result["fragments"]["count"]
            << ", state_hash " << result.value("state_hash", json()).dump() << "\n";
}

TEST_F(SlurmService, CancelStopsTheRunningSlurmJob) {
  auto srv = serve("serve.log");
  ASSERT_GT(srv->port(), 0);
  auto c = client(*srv);
  const std::int64_t id = submit(*c, box_job("slurm-cancel", 5000));
  ASSERT_TRUE(eventually([&] {
    json st = get(*c, "/v1/jobs/" + std::to_string(id));
    return st.value("progress", 0.0) > 0;
  }, 300)) << "no progress from the Slurm job\n" << file_text((cluster_->dir() / "serve.log").string());
  const std::string sid = slurm_id(id);
  ASSERT_EQ(SlurmCluster::queue_state(sid), "RUNNING");
  const auto t0 = std::chrono::steady_clock::now();
  auto r = c->Delete(("/v1/jobs/" + std::to_string(id)).c_str());
  ASSERT_TRUE(r);
  ASSERT_TRUE(eventually([&] {
    return get(*c, "/v1/jobs/" + std::to_string(id)).value("state", "") == "cancelled";
  }, 120)) << get(*c, "/v1/jobs/" + std::to_string(id)).dump();
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_TRUE(SlurmCluster::queue_state(sid).empty()) << "the Slurm job still runs";
  std::cout << "[slurm cancel] sbatch job " << sid << " stopped and stored as cancelled " << s
            << " s after DELETE; scontrol: " << SlurmCluster::job_state(sid) << "\n";
}

TEST_F(SlurmService, ASlurmJobOutlivesAKilledAndAStoppedServiceAndIsStoredOnce) {
  std::int64_t id = 0;
  std::string sid;
  double progress_at_kill = 0;
  {
    auto first = serve("serve1.log");
    ASSERT_GT(first->port(), 0);
    auto c = client(*first);
    id = submit(*c, box_job("slurm-restart", 400));
    ASSERT_TRUE(eventually([&] {
      progress_at_kill = get(*c, "/v1/jobs/" + std::to_string(id)).value("progress", 0.0);
      return progress_at_kill > 0;
    }, 300)) << file_text((cluster_->dir() / "serve1.log").string());
    sid = slurm_id(id);
    ASSERT_FALSE(sid.empty());
    ASSERT_NE(first->signal_and_wait(SIGKILL, std::chrono::seconds(10)), -1);
  }
  EXPECT_EQ(SlurmCluster::queue_state(sid), "RUNNING") << "the Slurm job died with the service";
  double progress_at_stop = 0;
  {
    auto second = serve("serve2.log");
    ASSERT_GT(second->port(), 0);
    auto c = client(*second);
    ASSERT_TRUE(eventually([&] {
      progress_at_stop = get(*c, "/v1/jobs/" + std::to_string(id)).value("progress", 0.0);
      return progress_at_stop > progress_at_kill;
    }, 300)) << "the second service does not follow the job\n"
             << file_text((cluster_->dir() / "serve2.log").string());
    EXPECT_EQ(get(*c, "/v1/jobs/" + std::to_string(id)).value("state", ""), "running");
    const int status = second->signal_and_wait(SIGTERM, std::chrono::seconds(30));
    ASSERT_NE(status, -1) << "SIGTERM did not stop the service";
    EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0);
  }
  const std::string state_between = SlurmCluster::queue_state(sid);
  auto third = serve("serve3.log");
  ASSERT_GT(third->port(), 0);
  auto c = client(*third);
  ASSERT_TRUE(eventually([&] {
    std::string s = get(*c, "/v1/jobs/" + std::to_string(id)).value("state", "");
    return s == "succeeded" || s == "failed" || s == "cancelled";
  }, 600)) << file_text((cluster_->dir() / "serve3.log").string());
  json st = get(*c, "/v1/jobs/" + std::to_string(id));
  EXPECT_EQ(st["state"], "succeeded") << st.dump();
  EXPECT_EQ(st["attempts"], 1) << "a service restart is not an attempt";
  EXPECT_EQ(slurm_id(id), sid) << "submitted again";
  EXPECT_EQ(result_rows(id), 1);
  // One sbatch for the job: this private cluster has seen exactly one brisance job.
  CommandResult all = run_command({"scontrol", "show", "job", "-o"}, 30);
  std::size_t submitted = 0;
  for (std::size_t at = all.out.find("Name=brisance-"); at != std::string::npos;
       at = all.out.find("Name=brisance-", at + 1))
    ++submitted;
  EXPECT_EQ(submitted, 1u) << all.out;
  EXPECT_FALSE(std::filesystem::exists(spool_ + "/job-" + std::to_string(id))) << "kept after success";
  EXPECT_NE(file_text((cluster_->dir() / "serve2.log").string()).find("following its slurm run " + sid),
            std::string::npos);
  std::cout << "[slurm restart] sbatch job " << sid << ": service killed (-9) at progress " << progress_at_kill
            << ", Slurm job still RUNNING; 2nd service followed it to " << progress_at_stop
            << ", stopped (SIGTERM), squeue then: " << (state_between.empty() ? "(gone)" : state_between)
            << "; 3rd service stored it: " << st["state"] << ", attempts " << st["attempts"]
            << ", scontrol " << SlurmCluster::job_state(sid) << "\n";
}

TEST_F(SlurmService, TheExampleScriptsRunAJobAndAnArrayOfReplicas) {
  // deploy/slurm/*.sbatch as a user submits them: brisance on PATH, sbatch from the work folder.
  const std::string bin_dir = std::filesystem::path(BRISANCE_BINARY).parent_path().string();
  ::setenv("PATH", (bin_dir + ":" + std::getenv("PATH")).c_str(), 1);
  const auto work = cluster_->dir() / "work";
  std::filesystem::create_directories(work);
  json job = box_job("example", 2);
  job.erase("resources");
  std::ofstream(work / "job.json") << job.dump();
  const std::string deploy = std::string(BRISANCE_SOURCE_DIR) + "/deploy/slurm/";
  CommandResult one = run_command({"sbatch", "--parsable", "--chdir=" + work.string(), "--cpus-per-task=1",
                                   deploy + "run-one.sbatch", "job.json", "one"}, 60);
  ASSERT_TRUE(one.ok()) << one.err;
  CommandResult array = run_command({"sbatch", "--parsable", "--chdir=" + work.string(), "--cpus-per-task=1",
                                     "--array=0-1", deploy + "sweep-array.sbatch", "job.json"}, 60);
  ASSERT_TRUE(array.ok()) << array.err;
  const std::string array_id = array.out.substr(0, array.out.find_first_of(";\n"));
  auto result = [&](const std::string& rel) {
    std::ifstream in(work / rel / "result.json");
    return in ? json::parse(in, nullptr, false) : json();
  };
  ASSERT_TRUE(eventually([&] {
    return result("one").is_object() && result("sweep/" + array_id + "/0").is_object() &&
           result("sweep/" + array_id + "/1").is_object();
  }, 300)) << run_command({"squeue"}, 10).out << file_text((work / ("brisance-" + one.out.substr(0, one.out.find('\n')) + ".out")).string());
  EXPECT_EQ(result("one")["status"], "succeeded");
  const json r0 = result("sweep/" + array_id + "/0"), r1 = result("sweep/" + array_id + "/1");
  EXPECT_EQ(r0["job"]["seed"], 1);
  EXPECT_EQ(r1["job"]["seed"], 2);
  EXPECT_NE(r0["state_hash"], r1["state_hash"]) << "two replicas, one packing";
  std::cout << "[slurm examples] run-one.sbatch job " << one.out.substr(0, one.out.find('\n'))
            << ", sweep-array.sbatch array " << array_id << ": seeds 1, 2 -> state hashes " << r0["state_hash"]
            << ", " << r1["state_hash"] << "\n";
}

}  // namespace
}  // namespace brisance::server
