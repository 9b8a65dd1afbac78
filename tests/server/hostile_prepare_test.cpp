// A job that is still building its scene must not keep DELETE or SIGTERM waiting: a job in a
// child process is stopped by signal (escalating to SIGKILL), a job on the service's own thread
// by the scene builder's cancel checks.
#include <cstdio>
#include <cstdlib>

#include "hostile_support.h"

namespace brisance::server {
namespace {

using namespace testing;
using nlohmann::json;

// An 8 mm box of 0.1 mm FCC particles (about 720k particles): a minute of scene building on a
// loaded 2-core machine, well inside the per-job budget (100 µs of simulated time).
json big_scene_job(int seed) { return real_job(8.0, 100, seed); }

json job_state(int port, int id) {
  return json::parse(timed_request(port, "GET", "/v1/jobs/" + std::to_string(id)).response.body,
                     nullptr, false);
}

bool preparing(int port, int id) {
  const json st = job_state(port, id);
  return st.is_object() && st.value("state", "") == "running" && st.value("simulated_us", 0.0) == 0;
}

// Whether the binary under test has `serve --executor` (an older one, BRISANCE_SERVE_BINARY,
// may not).
bool has_executor_flag() {
  const char* override_binary = std::getenv("BRISANCE_SERVE_BINARY");
  const std::string binary = override_binary && *override_binary ? override_binary : BRISANCE_BINARY;
  std::FILE* p = ::popen((binary + " serve --help 2>&1").c_str(), "r");
  if (!p) return false;
  std::string help;
  char buf[4096];
  while (std::size_t n = std::fread(buf, 1, sizeof buf, p)) help.append(buf, n);
  ::pclose(p);
  return help.find("--executor") != std::string::npos;
}

// DELETE and SIGTERM while the scene is being built, with jobs run by `executor`.
void cancel_and_stop_while_building(const std::string& executor) {
  TempDir dir;
  ServerProcess srv(dir.file("s.db"), dir.file("log"),
                    {"--grace", "1", "--threads", "1", "--executor", executor});
  ASSERT_GT(srv.port(), 0) << srv.log();
  const std::string type = "Content-Type: application/json\r\n";

  auto sub = timed_request(srv.port(), "POST", "/v1/jobs", type, big_scene_job(1).dump(), 30);
  ASSERT_EQ(sub.status, 202) << sub.response.body;
  ASSERT_TRUE(eventually([&] { return preparing(srv.port(), 1); }, std::chrono::seconds(30)));
  std::this_thread::sleep_for(std::chrono::seconds(1));  // well inside the scene building
  ASSERT_TRUE(preparing(srv.port(), 1)) << job_state(srv.port(), 1).dump();
  auto t0 = SteadyClock::now();
  EXPECT_EQ(timed_request(srv.port(), "DELETE", "/v1/jobs/1").status, 202);
  ASSERT_TRUE(eventually([&] { return job_state(srv.port(), 1).value("state", "") == "cancelled"; },
                         std::chrono::seconds(60)));
  const double cancel_s = seconds_since(t0);
  measure("--executor " + executor + ": DELETE to cancelled while a 720k-particle scene is being built",
          cancel_s, "s");
  EXPECT_LT(cancel_s, 5.0);

  sub = timed_request(srv.port(), "POST", "/v1/jobs", type, big_scene_job(2).dump(), 30);
  ASSERT_EQ(sub.status, 202) << sub.response.body;
  // SIGTERM as soon as the build is seen, not a second into it: the build takes about 2.8 s on
  // one idle thread, so what is left of it stays well above the bound below.
  ASSERT_TRUE(eventually([&] { return preparing(srv.port(), 2); }, std::chrono::seconds(30)));
  t0 = SteadyClock::now();
  const int status = srv.signal_and_wait(SIGTERM, std::chrono::seconds(60));
  const double took = seconds_since(t0);
  measure("--executor " + executor + ": SIGTERM to exit (--grace 1) while a 720k-particle scene is being built",
          took, "s");
  EXPECT_NE(status, -1) << "still running 60 s after SIGTERM";
  EXPECT_LT(took, 1 + 1.5);  // --grace 1, and a margin for a loaded machine
}

TEST(ServiceHostile, ScenesBeingBuiltAreCancelledAndStoppedAtOnce) {
  if (!has_executor_flag())
    GTEST_SKIP() << "this service has no serve --executor (jobs on its own threads, a scene "
                    "being built not cancellable)";
  cancel_and_stop_while_building("local");   // a child process, stopped by signal
  cancel_and_stop_while_building("thread");  // in this process: the builder's own cancel checks
}

}  // namespace
}  // namespace brisance::server
