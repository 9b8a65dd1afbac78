// Acceptance with the real engine: the service runs the same run_job as `brisance run`, and a
// `brisance serve` killed with SIGKILL mid-run finishes the job after a restart, exactly once.
#include <fstream>
#include <iostream>

#include "server/sqlite_db.h"
#include "server_process.h"
#include "server_test_support.h"

namespace brisance::server {
namespace {

using namespace testing;
using nlohmann::json;

/// A small real simulation: an expanding fcc box.
json engine_job(const std::string& name, double size_mm, double t_end_us) {
  return {{"name", name},
          {"seed", 5},
          {"scene", {{"kind", "box"}, {"size_mm", {size_mm, size_mm, size_mm}},
                     {"particle_diameter_mm", 0.1}, {"packing", "fcc"}}},
          {"load", {{"kind", "expansion"}, {"strain_rate_per_s", 3000.0}}},
          {"run", {{"t_end_us", t_end_us}, {"progress_interval_s", 0.2}}}};
}

std::int64_t submit(httplib::Client& c, const json& job) {
  auto res = c.Post("/v1/jobs", job.dump(), "application/json");
  EXPECT_TRUE(res) << httplib::to_string(res.error());
  if (!res) return 0;
  EXPECT_EQ(res->status, 202) << res->body;
  return json::parse(res->body).value("id", std::int64_t{0});
}

TEST(ServiceEngine, SubmitSucceedsAndTheResultIsFoundByAFilter) {
  TempDir dir;
  TestServer srv(dir.file("s.db"), engine_hooks());
  auto c = srv.client();
  std::int64_t id = submit(*c, engine_job("acceptance-real", 1.0, 2.0));
  ASSERT_GT(id, 0);
  ASSERT_TRUE(eventually([&] {
    std::string s = job_state(*c, id);
    return s == "succeeded" || s == "failed";
  }, std::chrono::seconds(120)));
  json st = get_json(*c, "/v1/jobs/" + std::to_string(id));
  ASSERT_EQ(st["state"], "succeeded") << st.dump();

  json result = get_json(*c, "/v1/jobs/" + std::to_string(id) + "/result");
  ASSERT_TRUE(result.contains("fragments")) << result.dump().substr(0, 500);
  EXPECT_EQ(srv.app().store().result_rows_for(id), 1);

  json q = get_json(*c, "/v1/results?scene=box&name=acceptance-real&seed=5");
  ASSERT_EQ(q["results"].size(), 1u) << q.dump();
  const json& row = q["results"][0];
  EXPECT_EQ(row["job_id"], id);
  // the stored columns are the result document's values
  EXPECT_EQ(row["fragment_count"], result["fragments"]["count"]);
  if (result.contains("/fit/alpha"_json_pointer) && result["fit"]["alpha"].is_number()) {
    EXPECT_DOUBLE_EQ(row["alpha"].get<double>(), result["fit"]["alpha"].get<double>());
    double a = row["alpha"].get<double>();
    json in_range = get_json(*c, "/v1/results?min_alpha=" + std::to_string(a - 0.01) +
                                     "&max_alpha=" + std::to_string(a + 0.01));
    EXPECT_EQ(in_range["results"].size(), 1u);
    json out_of_range = get_json(*c, "/v1/results?min_alpha=" + std::to_string(a + 0.01));
    EXPECT_EQ(out_of_range["results"].size(), 0u);
  } else {
    EXPECT_TRUE(row["alpha"].is_null());
  }
  EXPECT_EQ(get_json(*c, "/v1/results?scene=cylinder")["results"].size(), 0u);
  auto csv = c->Get(("/v1/jobs/" + std::to_string(id) + "/fsd.csv").c_str());
  ASSERT_TRUE(csv);
  EXPECT_EQ(csv->status, 200);
  EXPECT_EQ(csv->body.substr(0, 4), "s,n\n");
}

std::string db_state(const std::string& db, std::int64_t id, int* attempts = nullptr) {
  Connection c(db, false, 5000);
  auto s = c.prepare("SELECT state, attempts FROM jobs WHERE id = ?1");
  s.bind(1, id);
  if (!s.step()) return "";
  if (attempts) *attempts = static_cast<int>(s.int64(1));
  return s.text(0);
}

std::int64_t db_result_rows(const std::string& db, std::int64_t id) {
  Connection c(db, false, 5000);
  auto s = c.prepare("SELECT count(*) FROM results WHERE job_id = ?1");
  s.bind(1, id);
  s.step();
  return s.int64(0);
}

TEST(ServiceCrash, KillNineWhileRunningThenRestartCompletesWithExactlyOneResult) {
  TempDir dir;
  const std::string db = dir.file("crash.db"), log1 = dir.file("serve1.log"),
                    log2 = dir.file("serve2.log");
  std::int64_t id = 0;
  {
    ServerProcess first(db, log1);
    ASSERT_GT(first.port(), 0) << "brisance serve did not start; see " << log1;
    httplib::Client c("127.0.0.1", first.port());
    c.set_read_timeout(30);
    id = submit(c, engine_job("crash-test", 1.0, 100.0));
    ASSERT_GT(id, 0);
    // Kill once the run has reported progress, i.e. well inside the simulation.
    json seen;
    ASSERT_TRUE(eventually([&] {
      seen = get_json(c, "/v1/jobs/" + std::to_string(id));
      return seen.is_object() && seen["state"] == "running" && seen["progress"].get<double>() > 0;
    }, std::chrono::seconds(120))) << "the job never reported progress";
    EXPECT_NE(first.signal_and_wait(SIGKILL, std::chrono::seconds(10)), -1);
    std::cout << "[kill -9] at progress " << seen["progress"] << ", simulated_us "
              << seen["simulated_us"] << ", run_s " << seen["timings"]["run_s"] << "\n";
  }
  int attempts = 0;
  ASSERT_EQ(db_state(db, id, &attempts), "running")
      << "the job finished before the kill landed; make the crash-test job longer";
  EXPECT_EQ(attempts, 1);
  EXPECT_EQ(db_result_rows(db, id), 0);

  ServerProcess second(db, log2);
  ASSERT_GT(second.port(), 0) << "brisance serve did not restart; see " << log2;
  httplib::Client c("127.0.0.1", second.port());
  c.set_read_timeout(30);
  ASSERT_TRUE(eventually([&] {
    std::string s = job_state(c, id);
    return s == "succeeded" || s == "failed";
  }, std::chrono::seconds(300)));
  json st = get_json(c, "/v1/jobs/" + std::to_string(id));
  EXPECT_EQ(st["state"], "succeeded") << st.dump();
  // The run was a child process: the service's death was not its doing, so the attempt it
  // lost is given back.
  EXPECT_EQ(st["attempts"], 1);
  std::cout << "[restart] job " << id << " " << st["state"] << " after attempt " << st["attempts"]
            << ", second run " << st["timings"]["run_s"] << " s\n";
  json q = get_json(c, "/v1/results?name=crash-test");
  EXPECT_EQ(q["results"].size(), 1u) << q.dump();
  int exit_status = second.signal_and_wait(SIGTERM, std::chrono::seconds(30));
  ASSERT_NE(exit_status, -1) << "brisance serve did not stop on SIGTERM";
  EXPECT_TRUE(WIFEXITED(exit_status) && WEXITSTATUS(exit_status) == 0);
  EXPECT_EQ(db_result_rows(db, id), 1);
  std::ifstream in(log2);
  std::stringstream text;
  text << in.rdbuf();
  EXPECT_NE(text.str().find("1 re-queued"), std::string::npos) << text.str();
}

TEST(ServiceCrash, SigtermRequeuesARunningJobWithoutSpendingAnAttempt) {
  TempDir dir;
  const std::string db = dir.file("term.db"), log = dir.file("serve.log");
  ServerProcess srv(db, log);
  ASSERT_GT(srv.port(), 0) << "brisance serve did not start; see " << log;
  httplib::Client c("127.0.0.1", srv.port());
  c.set_read_timeout(30);
  std::int64_t id = submit(c, engine_job("term-test", 1.0, 100.0));
  ASSERT_TRUE(eventually([&] {
    json st = get_json(c, "/v1/jobs/" + std::to_string(id));
    return st.is_object() && st["state"] == "running" && st["progress"].get<double>() > 0;
  }, std::chrono::seconds(120)));
  int exit_status = srv.signal_and_wait(SIGTERM, std::chrono::seconds(60));
  ASSERT_NE(exit_status, -1) << "brisance serve did not stop on SIGTERM";
  EXPECT_TRUE(WIFEXITED(exit_status) && WEXITSTATUS(exit_status) == 0);
  int attempts = -1;
  std::string state = db_state(db, id, &attempts);
  // --grace 0: the run is stopped at its next check and put back in the queue.
  EXPECT_EQ(state, "queued");
  EXPECT_EQ(attempts, 0);
}

}  // namespace
}  // namespace brisance::server
