// Operations under hostile use against a real `brisance serve`: expensive fits, a second
// service through another name of the same database, jobs beyond the per-job budget, public
// binds and tokens, and the job page behind a token.
#include <sys/stat.h>

#include <filesystem>
#include <fstream>

#include "hostile_support.h"

namespace brisance::server {
namespace {

using namespace testing;
using nlohmann::json;

constexpr const char* kJsonType = "Content-Type: application/json\r\n";

std::string ns_table(int rows) {
  json n_s = json::array();
  for (int s = 1; s <= rows; ++s) n_s.push_back({s, std::max(1.0, std::floor(1e6 * std::pow(s, -1.8)))});
  return json{{"n_s", n_s}}.dump();
}

std::string sieve_table(int rows) {
  std::string csv = "mesh_mm,mpf_percent\n";
  for (int i = 0; i < rows; ++i) {
    const double x = 0.01 * std::exp(i * std::log(1e4) / (rows - 1));
    char row[64];
    std::snprintf(row, sizeof row, "%.5g,%.4g\n", x,
                  std::max(1e-4, 100 * (1 - std::exp(-std::pow(x / 5, 0.8)))));
    csv += row;
  }
  return csv;
}

TEST(ServiceHostile, FitsHaveRowTimeAndStopLimits) {
  TempDir dir;
  ServerProcess srv(dir.file("s.db"), dir.file("log"), {"--workers", "0", "--fit-timeout", "1"});
  ASSERT_GT(srv.port(), 0) << srv.log();
  {  // 60k rows (about 1 MB): refused before any fitting
    auto t = timed_request(srv.port(), "POST", "/v1/fits", "Content-Type: text/csv\r\n",
                           sieve_table(60000), 10);
    measure("answer to a 60k-row sieving table", t.seconds, "s");
    EXPECT_EQ(t.status, 400) << t.response.body;
    EXPECT_EQ(json::parse(t.response.body, nullptr, false).value("error", ""), "too_many_rows");
    EXPECT_LT(t.seconds, 1.0);
  }
  {  // 3000 n(s) rows: a fit of tens of seconds, stopped at --fit-timeout
    auto t = timed_request(srv.port(), "POST", "/v1/fits", kJsonType, ns_table(3000), 20);
    measure("answer to a 3000-row n(s) fit (--fit-timeout 1)", t.seconds, "s");
    EXPECT_EQ(t.status, 422) << t.response.body;
    EXPECT_EQ(json::parse(t.response.body, nullptr, false).value("error", ""), "fit_too_long");
    EXPECT_LT(t.seconds, 3.0);
  }
  {  // a small table still fits, and the service answers others while fits run
    auto t = timed_request(srv.port(), "POST", "/v1/fits", "Content-Type: text/csv\r\n",
                           sieve_table(30), 20);
    EXPECT_EQ(t.status, 200) << t.response.body;
  }
}

TEST(ServiceHostile, SigtermDuringALongFitExitsAtOnce) {
  TempDir dir;
  ServerProcess srv(dir.file("s.db"), dir.file("log"), {"--workers", "0", "--fit-timeout", "600"});
  ASSERT_GT(srv.port(), 0) << srv.log();
  std::thread fit([&] { timed_request(srv.port(), "POST", "/v1/fits", kJsonType, ns_table(3000), 30); });
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  auto health = timed_request(srv.port(), "GET", "/healthz", "", "", 2);
  measure("/healthz while a long fit runs", health.seconds, "s");
  EXPECT_EQ(health.status, 200);
  const auto t0 = SteadyClock::now();
  const int status = srv.signal_and_wait(SIGTERM, std::chrono::seconds(30));
  measure("SIGTERM to exit during a long fit (--grace 0)", seconds_since(t0), "s");
  fit.join();
  EXPECT_NE(status, -1);
  EXPECT_LT(seconds_since(t0), 1.0 + 1.0);
}

TEST(ServiceHostile, ASecondServiceThroughAnotherNameOfTheDatabaseIsRefused) {
  TempDir dir;
  const std::string db = dir.file("s.db");
  ServerProcess first(db, dir.file("log1"), {"--workers", "0"});
  ASSERT_GT(first.port(), 0) << first.log();
  std::filesystem::create_symlink(db, dir.file("link.db"));
  std::filesystem::create_hard_link(db, dir.file("hard.db"));
  for (const char* name : {"link.db", "hard.db"}) {
    ServerProcess second(dir.file(name), dir.file(std::string(name) + ".log"), {"--workers", "0"});
    EXPECT_EQ(second.port(), 0) << name << " started a second service";
    EXPECT_TRUE(eventually([&] { return !second.alive(); }, std::chrono::seconds(10)));
    EXPECT_EQ(second.exit_code(), 2) << second.log();
    EXPECT_NE(second.log().find("another brisance serve"), std::string::npos) << second.log();
  }
}

TEST(ServiceHostile, JobsBeyondThePerJobBudgetAreRefusedAtSubmission) {
  TempDir dir;
  ServerProcess srv(dir.file("s.db"), dir.file("log"), {"--workers", "0"});
  ASSERT_GT(srv.port(), 0) << srv.log();
  {  // about 4.8 million particles for 1e6 µs
    json job = real_job(15.0, 1e6);
    auto t = timed_request(srv.port(), "POST", "/v1/jobs", kJsonType, job.dump());
    measure("answer to a 4.8M-particle, 1e6 µs job", t.seconds, "s");
    json e = json::parse(t.response.body, nullptr, false);
    EXPECT_EQ(t.status, 400) << t.response.body;
    EXPECT_EQ(e.value("error", ""), "too_much_work") << t.response.body;
    EXPECT_EQ(e.value("pointer", ""), "/run/t_end_us");
    EXPECT_NE(e.value("message", "").find("--max-particle-steps"), std::string::npos);
  }
  {
    json job = real_job(1.0, 10);
    job["replicas"] = 100;
    auto t = timed_request(srv.port(), "POST", "/v1/jobs", kJsonType, job.dump());
    EXPECT_EQ(t.status, 400);
    EXPECT_EQ(json::parse(t.response.body, nullptr, false).value("pointer", ""), "/replicas");
  }
  {
    ServerProcess small(dir.file("m.db"), dir.file("mlog"), {"--workers", "0", "--max-job-memory", "64"});
    ASSERT_GT(small.port(), 0) << small.log();
    auto t = timed_request(small.port(), "POST", "/v1/jobs", kJsonType, real_job(9.0, 10).dump());
    EXPECT_EQ(t.status, 400) << t.response.body;
    EXPECT_EQ(json::parse(t.response.body, nullptr, false).value("error", ""), "too_much_memory");
  }
  // within the budget: accepted
  EXPECT_EQ(timed_request(srv.port(), "POST", "/v1/jobs", kJsonType, real_job(1.0, 10).dump()).status, 202);
}

TEST(ServiceHostile, APublicBindNeedsATokenAndTheTokenStaysOffTheCommandLine) {
  TempDir dir;
  {
    ServerProcess open(dir.file("a.db"), dir.file("alog"), {"--workers", "0", "--host", "0.0.0.0"});
    EXPECT_EQ(open.port(), 0);
    EXPECT_TRUE(eventually([&] { return !open.alive(); }, std::chrono::seconds(10)));
    EXPECT_EQ(open.exit_code(), 2);
    EXPECT_NE(open.log().find("no token"), std::string::npos) << open.log();
  }
  {
    ServerProcess allowed(dir.file("b.db"), dir.file("blog"),
                          {"--workers", "0", "--host", "0.0.0.0", "--allow-no-token"});
    EXPECT_GT(allowed.port(), 0) << allowed.log();
  }
  const std::string secret = "s3cret-on-the-command-line";
  {
    ServerProcess srv(dir.file("c.db"), dir.file("clog"), {"--workers", "0", "--token", secret});
    ASSERT_GT(srv.port(), 0) << srv.log();
    std::ifstream in("/proc/" + std::to_string(srv.pid()) + "/cmdline", std::ios::binary);
    std::stringstream cmdline;
    cmdline << in.rdbuf();
    EXPECT_EQ(cmdline.str().find(secret), std::string::npos) << "the token is visible in ps";
    EXPECT_EQ(timed_request(srv.port(), "GET", "/healthz", auth(secret)).status, 200);
  }
  const std::string file = dir.file("token");
  {
    std::ofstream(file) << "from-a-file\n";
    ::chmod(file.c_str(), 0600);
  }
  {
    ServerProcess srv(dir.file("d.db"), dir.file("dlog"), {"--workers", "0", "--token-file", file});
    ASSERT_GT(srv.port(), 0) << srv.log();
    EXPECT_EQ(timed_request(srv.port(), "GET", "/healthz").status, 401);
    EXPECT_EQ(timed_request(srv.port(), "GET", "/healthz", auth("from-a-file")).status, 200);
  }
  {
    ServerProcess srv(dir.file("e.db"), dir.file("elog"), {"--workers", "0"}, {"BRISANCE_TOKEN_FILE=" + file});
    ASSERT_GT(srv.port(), 0) << srv.log();
    EXPECT_EQ(timed_request(srv.port(), "GET", "/healthz").status, 401);
    EXPECT_EQ(timed_request(srv.port(), "GET", "/healthz", auth("from-a-file")).status, 200);
  }
}

TEST(ServiceHostile, TheJobPageWorksBehindATokenAndSaysWhatToDoAboutAFailure) {
  TempDir dir;
  ServerProcess srv(dir.file("s.db"), dir.file("log"), {"--token", "tok"});
  ASSERT_GT(srv.port(), 0) << srv.log();
  json job = real_job(1.0, 50);
  job["run"]["dt_safety"] = 10.0;  // far above the stable step: the run blows up at once
  job["unsafe"] = true;
  auto sub = timed_request(srv.port(), "POST", "/v1/jobs", auth("tok") + kJsonType, job.dump());
  ASSERT_EQ(sub.status, 202) << sub.response.body;
  ASSERT_TRUE(eventually([&] {
    auto st = json::parse(timed_request(srv.port(), "GET", "/v1/jobs/1", auth("tok")).response.body,
                          nullptr, false);
    return st.is_object() && st.value("state", "") == "failed";
  }, std::chrono::seconds(60)));
  // A browser without credentials is asked for them (Basic), an API client told about Bearer.
  auto ask = timed_request(srv.port(), "GET", "/v1/jobs/1/page");
  EXPECT_EQ(ask.status, 401);
  EXPECT_NE(ask.response.head.find("WWW-Authenticate: Basic"), std::string::npos) << ask.response.head;
  // Basic with any user name and the token as password: "user:tok".
  auto page = timed_request(srv.port(), "GET", "/v1/jobs/1/page", "Authorization: Basic dXNlcjp0b2s=\r\n");
  EXPECT_EQ(page.status, 200);
  EXPECT_NE(page.response.body.find("what to do"), std::string::npos) << page.response.body;
  EXPECT_NE(page.response.body.find("dt_safety"), std::string::npos);
  EXPECT_EQ(timed_request(srv.port(), "GET", "/v1/jobs/1/page", "Authorization: Basic dXNlcjp4eHg=\r\n").status, 401);
}

}  // namespace
}  // namespace brisance::server
