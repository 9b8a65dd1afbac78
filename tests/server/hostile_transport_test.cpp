// The HTTP transport under clients that misbehave: oversized and endless bodies, lying lengths,
// header tricklers, idle keep-alive crowds, too many connections, and SIGTERM in the middle of
// all of it. Each test drives a real `brisance serve` over raw sockets.
#include <atomic>
#include <memory>

#include "hostile_support.h"

namespace brisance::server {
namespace {

using namespace testing;
using nlohmann::json;

constexpr std::size_t kMiB = 1 << 20;

TEST(ServiceHostile, AChunkedGigabyteIsCutAtTheBodyLimitAndMemoryStaysSmall) {
  TempDir dir;
  ServerProcess srv(dir.file("s.db"), dir.file("log"), {"--workers", "0"});
  ASSERT_GT(srv.port(), 0) << srv.log();
  RawClient c(srv.port());
  ASSERT_TRUE(c.send("POST /v1/jobs HTTP/1.1\r\nHost: x\r\nContent-Type: application/json\r\n"
                     "Transfer-Encoding: chunked\r\n\r\n"));
  const std::string chunk = "100000\r\n" + std::string(kMiB, ' ') + "\r\n";  // 1 MiB of blanks
  std::size_t sent = 0;
  std::optional<RawResponse> answer;
  for (int i = 0; i < 1024 && !answer; ++i) {  // up to 1 GiB
    if (c.readable()) answer = c.read_response(1);
    if (answer || !c.send(chunk, 10)) break;
    sent += kMiB;
  }
  if (!answer) answer = c.read_response(5);
  const std::size_t peak = peak_rss_bytes(srv.pid());
  measure("chunked body sent before the server stopped reading", double(sent) / kMiB, "MiB");
  measure("server peak RSS after a 1 GiB chunked body", double(peak) / kMiB, "MiB");
  ASSERT_TRUE(answer) << "no answer to an endless chunked body";
  EXPECT_EQ(answer->status, 413) << answer->head;
  EXPECT_EQ(json::parse(answer->body, nullptr, false).value("error", ""), "payload_too_large");
  EXPECT_LT(sent, 64 * kMiB);
  EXPECT_LT(peak, 100 * kMiB);
  EXPECT_EQ(timed_request(srv.port(), "GET", "/healthz").status, 200);
  const std::string metrics = timed_request(srv.port(), "GET", "/metrics").response.body;
  EXPECT_NE(metrics.find("brisance_http_bodies_too_large_total 1\n"), std::string::npos) << metrics;
}

TEST(ServiceHostile, AnOverLimitContentLengthIsRefusedFromTheHeaderAlone) {
  TempDir dir;
  ServerProcess srv(dir.file("s.db"), dir.file("log"), {"--workers", "0"});
  ASSERT_GT(srv.port(), 0) << srv.log();
  {  // 1 GiB announced, nothing sent: the 413 must not wait for the body
    auto t = timed_request(srv.port(), "POST", "/v1/jobs",
                           "Content-Type: application/json\r\nContent-Length: 1073741824\r\n", "", 3);
    measure("413 for Content-Length 1 GiB, no body sent", t.seconds, "s");
    EXPECT_EQ(t.status, 413) << t.response.head;
    EXPECT_LT(t.seconds, 1.0);
  }
  {  // with Expect: 100-continue the client learns it before sending anything
    RawClient c(srv.port());
    ASSERT_TRUE(c.send("POST /v1/jobs HTTP/1.1\r\nHost: x\r\nContent-Type: application/json\r\n"
                       "Content-Length: 1073741824\r\nExpect: 100-continue\r\n\r\n"));
    auto r = c.read_response(3);
    ASSERT_TRUE(r);
    EXPECT_EQ(r->status, 413) << "not a 100 Continue for a body that will be refused";
  }
  for (const char* length : {"-1", "12abc", "99999999999999999999999"}) {
    RawClient c(srv.port());
    const auto t0 = SteadyClock::now();
    ASSERT_TRUE(c.send(std::string("POST /v1/jobs HTTP/1.1\r\nHost: x\r\nContent-Length: ") +
                       length + "\r\n\r\n{}"));
    auto r = c.read_response(3);
    measure(std::string("answer to Content-Length ") + length, seconds_since(t0), "s");
    ASSERT_TRUE(r) << "Content-Length: " << length;
    EXPECT_EQ(r->status, 400) << length;
    EXPECT_LT(seconds_since(t0), 1.0) << length;
  }
  {  // a small body under a header that promises more: answered when the body time is up
    ServerProcess quick(dir.file("q.db"), dir.file("qlog"), {"--workers", "0", "--body-timeout", "1"});
    ASSERT_GT(quick.port(), 0) << quick.log();
    RawClient c(quick.port());
    ASSERT_TRUE(c.send("POST /v1/jobs HTTP/1.1\r\nHost: x\r\nContent-Type: application/json\r\n"
                       "Content-Length: 100\r\n\r\n{\"name\":"));
    const auto t0 = SteadyClock::now();
    auto r = c.read_response(5);
    measure("answer to a body shorter than its Content-Length (--body-timeout 1)",
            seconds_since(t0), "s");
    ASSERT_TRUE(r);
    EXPECT_EQ(r->status, 408);
  }
}

TEST(ServiceHostile, SixteenSlowClientsLeaveHealthzAnsweringWithinASecond) {
  TempDir dir;
  const std::string token = "hostile-token";
  ServerProcess srv(dir.file("s.db"), dir.file("log"), {"--workers", "0", "--token", token});
  ASSERT_GT(srv.port(), 0) << srv.log();
  std::vector<std::unique_ptr<Trickler>> slow;
  for (int i = 0; i < 16; ++i) slow.push_back(std::make_unique<Trickler>(srv.port(), 200, auth(token)));
  for (int i = 0; i < 16; ++i)  // and as many that connect and send nothing at all
    slow.push_back(std::make_unique<Trickler>(srv.port(), 1'000'000, ""));
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  double worst = 0;
  int answered = 0;
  for (int i = 0; i < 20; ++i) {
    auto t = timed_request(srv.port(), "GET", "/healthz", auth(token), "", 2);
    worst = std::max(worst, t.seconds);
    answered += t.status == 200;
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  measure("slowest of 20 /healthz among 32 slow clients", worst, "s");
  EXPECT_EQ(answered, 20);
  EXPECT_LT(worst, 1.0);
  // Without the token the answer is a quick 401, not a stall either.
  auto t = timed_request(srv.port(), "GET", "/healthz", "", "", 2);
  EXPECT_EQ(t.status, 401);
  EXPECT_LT(t.seconds, 1.0);
}

TEST(ServiceHostile, AHeaderTricklerIsCutOffAtTheHeaderTimeout) {
  TempDir dir;
  ServerProcess srv(dir.file("s.db"), dir.file("log"), {"--workers", "0", "--header-timeout", "1"});
  ASSERT_GT(srv.port(), 0) << srv.log();
  Trickler slow(srv.port(), 100);
  const auto t0 = SteadyClock::now();
  ASSERT_TRUE(eventually([&] { return slow.closed_by_server(); }, std::chrono::seconds(5)));
  measure("trickler cut off (--header-timeout 1)", seconds_since(t0), "s");
  EXPECT_LT(seconds_since(t0), 2.5);
}

TEST(ServiceHostile, IdleKeepAliveClientsHoldNoThreads) {
  TempDir dir;
  ServerProcess srv(dir.file("s.db"), dir.file("log"), {"--workers", "0", "--idle-timeout", "2"});
  ASSERT_GT(srv.port(), 0) << srv.log();
  // 32 clients, four times the handler threads, each makes one keep-alive request and idles.
  std::vector<std::unique_ptr<RawClient>> idle;
  for (int i = 0; i < 32; ++i) {
    idle.push_back(std::make_unique<RawClient>(srv.port()));
    ASSERT_TRUE(idle.back()->send(raw_request("GET", "/healthz")));
    auto r = idle.back()->read_response(5);
    ASSERT_TRUE(r);
    EXPECT_EQ(r->status, 200);
  }
  std::vector<double> latency;
  for (int i = 0; i < 50; ++i) latency.push_back(timed_request(srv.port(), "GET", "/v1/jobs").seconds);
  std::sort(latency.begin(), latency.end());
  const double p99 = latency[latency.size() * 99 / 100];
  measure("p99 of 50 requests beside 32 idle keep-alive clients", p99, "s");
  EXPECT_LT(p99, 0.5);
  // And the idle ones are closed after --idle-timeout.
  const auto t0 = SteadyClock::now();
  EXPECT_TRUE(idle.front()->wait_closed(5));
  measure("idle keep-alive connection closed after (--idle-timeout 2)", seconds_since(t0), "s");
}

TEST(ServiceHostile, ConnectionsBeyondTheLimitGet503ButHealthzStillAnswers) {
  TempDir dir;
  ServerProcess srv(dir.file("s.db"), dir.file("log"), {"--workers", "0", "--max-connections", "8"});
  ASSERT_GT(srv.port(), 0) << srv.log();
  std::vector<std::unique_ptr<Trickler>> held;
  for (int i = 0; i < 8; ++i) held.push_back(std::make_unique<Trickler>(srv.port(), 200));
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  auto t = timed_request(srv.port(), "GET", "/v1/jobs");
  EXPECT_EQ(t.status, 503);
  EXPECT_EQ(t.response.header("Retry-After"), "1");
  auto probe = timed_request(srv.port(), "GET", "/healthz");
  measure("/healthz with --max-connections 8 held by tricklers", probe.seconds, "s");
  EXPECT_EQ(probe.status, 200);
  EXPECT_LT(probe.seconds, 1.0);
  held.clear();
  EXPECT_TRUE(eventually([&] { return timed_request(srv.port(), "GET", "/healthz").status == 200; },
                         std::chrono::seconds(5)));
}

TEST(ServiceHostile, SigtermExitsWithinGracePlusOneSecondWhateverTheClientsDo) {
  TempDir dir;
  ServerProcess srv(dir.file("s.db"), dir.file("log"), {"--grace", "1", "--threads", "1"});
  ASSERT_GT(srv.port(), 0) << srv.log();
  // A real job that runs far longer than the test: SIGTERM must stop and re-queue it.
  auto sub = timed_request(srv.port(), "POST", "/v1/jobs", "Content-Type: application/json\r\n",
                           real_job(1.0, 1e5).dump());
  ASSERT_EQ(sub.status, 202) << sub.response.body;
  ASSERT_TRUE(eventually([&] {
    auto st = json::parse(timed_request(srv.port(), "GET", "/v1/jobs/1").response.body, nullptr, false);
    return st.is_object() && st.value("simulated_us", 0.0) > 0;
  }, std::chrono::seconds(60)));
  std::vector<std::unique_ptr<Trickler>> slow;
  for (int i = 0; i < 16; ++i) slow.push_back(std::make_unique<Trickler>(srv.port(), 200));
  std::vector<std::unique_ptr<RawClient>> others;
  for (int i = 0; i < 4; ++i) {  // half a body, then nothing
    others.push_back(std::make_unique<RawClient>(srv.port()));
    others.back()->send("POST /v1/jobs HTTP/1.1\r\nHost: x\r\nContent-Length: 1000\r\n\r\n{\"na");
  }
  for (int i = 0; i < 4; ++i) {  // many requests whose answers are never read
    others.push_back(std::make_unique<RawClient>(srv.port()));
    std::string burst;
    for (int k = 0; k < 200; ++k) burst += raw_request("GET", "/v1/jobs?limit=1000");
    others.back()->send(burst, 1);
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  const auto t0 = SteadyClock::now();
  const int status = srv.signal_and_wait(SIGTERM, std::chrono::seconds(20));
  const double took = seconds_since(t0);
  measure("SIGTERM to exit with --grace 1, a running job and 24 hostile clients", took, "s");
  EXPECT_NE(status, -1) << "still running 20 s after SIGTERM";
  EXPECT_LT(took, 1 + 1.0);
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << srv.log();
}

}  // namespace
}  // namespace brisance::server
