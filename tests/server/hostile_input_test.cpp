// Hostile request content against a real `brisance serve`: huge names, numbers outside a
// double, invalid UTF-8, duplicate keys, unphysical magnitudes, and the small protocol details
// (405 + Allow, Retry-After, Content-Type, empty keys, encoded slashes, auth scheme case,
// exact counters). Every refusal is a 4xx JSON answer naming what was wrong.
#include "hostile_support.h"

namespace brisance::server {
namespace {

using namespace testing;
using nlohmann::json;

constexpr const char* kJsonType = "Content-Type: application/json\r\n";

json error_of(const TimedResponse& t) { return json::parse(t.response.body, nullptr, false); }

TimedResponse post_job(int port, const std::string& body, const std::string& headers = kJsonType) {
  return timed_request(port, "POST", "/v1/jobs", headers, body);
}

TEST(ServiceHostile, LongNamesAreRefusedAndListingsStaySmall) {
  TempDir dir;
  ServerProcess srv(dir.file("s.db"), dir.file("log"), {"--workers", "0"});
  ASSERT_GT(srv.port(), 0) << srv.log();
  json job = small_job(1);
  job["name"] = std::string(1'000'000, 'n');
  const std::string body = job.dump();
  int refused = 0;
  for (int i = 0; i < 100; ++i) {
    auto t = post_job(srv.port(), body);
    refused += t.status == 400;
    if (i == 0) {
      json e = error_of(t);
      EXPECT_EQ(e.value("pointer", ""), "/name") << t.response.body.substr(0, 300);
      EXPECT_NE(e.value("message", "").find("at most 200 characters"), std::string::npos)
          << e.value("message", "");
      EXPECT_LT(t.response.body.size(), 1000u) << "the refusal echoes the whole name";
    }
  }
  EXPECT_EQ(refused, 100);
  job["name"] = std::string(200, 'n');
  EXPECT_EQ(post_job(srv.port(), job.dump()).status, 202);
  for (int i = 0; i < 4; ++i) EXPECT_EQ(timed_request(srv.port(), "GET", "/v1/jobs?limit=1000").status, 200);
  const std::size_t peak = peak_rss_bytes(srv.pid());
  measure("server peak RSS after 100 jobs with 1 MB names and 4 listings", double(peak) / (1 << 20), "MiB");
  EXPECT_LT(peak, std::size_t(100) << 20);
}

TEST(ServiceHostile, HugeNumbersAndInvalidUtf8Get400WithOurOwnMessage) {
  TempDir dir;
  ServerProcess srv(dir.file("s.db"), dir.file("log"), {"--workers", "0"});
  ASSERT_GT(srv.port(), 0) << srv.log();
  for (const std::string& body :
       {std::string(R"({"seed": 1e400})"), std::string(R"({"run": {"t_end_us": -1e400}})"),
        std::string(R"([1e400])"), std::string("{\"name\": \"caf\xc3\"}"),
        std::string("{\"name\": \"\xff\xfe\"}"), std::string("{\"na\xe9me\": 1}"),
        std::string(R"({"name": "a", "name": "b"})"), std::string(100000, '[')}) {
    auto t = post_job(srv.port(), body);
    json e = error_of(t);
    EXPECT_EQ(t.status, 400) << body.substr(0, 40) << ": " << t.response.body;
    ASSERT_TRUE(e.is_object()) << body.substr(0, 40) << ": " << t.response.body;
    EXPECT_EQ(e.value("error", ""), "malformed_json") << body.substr(0, 40);
    const std::string m = e.value("message", "");
    EXPECT_EQ(m.find("[json.exception"), std::string::npos) << "library text leaks: " << m;
  }
  // in query strings and headers too
  EXPECT_EQ(timed_request(srv.port(), "GET", "/v1/results?scene=%FF%FE").status, 400);
  EXPECT_EQ(timed_request(srv.port(), "GET", "/v1/results?min_alpha=1e400").status, 400);
  auto key = post_job(srv.port(), small_job(1).dump(), std::string(kJsonType) + "Idempotency-Key: \xff\r\n");
  EXPECT_EQ(key.status, 400) << key.response.body;
}

TEST(ServiceHostile, UnphysicalMagnitudesAreRefusedNamingFieldValueAndRange) {
  TempDir dir;
  ServerProcess srv(dir.file("s.db"), dir.file("log"), {"--workers", "0"});
  ASSERT_GT(srv.port(), 0) << srv.log();
  struct Case {
    const char* pointer;
    double value;
    const char* range;
  };
  for (const Case& c : {Case{"/material/density_kg_m3", 1e308, "<= 30000"},
                        Case{"/material/density_kg_m3", 1e-300, ">= 1"},
                        Case{"/load/strain_rate_per_s", -1e300, ">= -1000000"},
                        Case{"/material/E_GPa", 1e30, "<= 2000"},
                        Case{"/material/friction", 1e200, "<= 10"},
                        Case{"/load/vod_m_s", 1e9, "<= 20000"}}) {
    json job = small_job(1);
    job[json::json_pointer(c.pointer)] = c.value;
    auto t = post_job(srv.port(), job.dump());
    json e = error_of(t);
    EXPECT_EQ(t.status, 400) << c.pointer;
    EXPECT_EQ(e.value("pointer", ""), c.pointer) << t.response.body;
    EXPECT_NE(e.value("message", "").find(c.range), std::string::npos) << e.value("message", "");
  }
}

TEST(ServiceHostile, ProtocolDetailsAreAnsweredCorrectly) {
  TempDir dir;
  ServerProcess srv(dir.file("s.db"), dir.file("log"),
                    {"--workers", "0", "--max-queue", "1", "--token", "tok"});
  ASSERT_GT(srv.port(), 0) << srv.log();
  const std::string a = auth("tok");
  {  // a known path under another method
    auto t = timed_request(srv.port(), "PUT", "/v1/jobs", a);
    EXPECT_EQ(t.status, 405);
    EXPECT_EQ(t.response.header("Allow"), "POST, GET, HEAD");
    EXPECT_EQ(timed_request(srv.port(), "DELETE", "/healthz", a).status, 405);
  }
  {  // Content-Type of a job
    auto t = post_job(srv.port(), small_job(1).dump(), a + "Content-Type: text/plain\r\n");
    EXPECT_EQ(t.status, 415);
    EXPECT_EQ(error_of(t).value("pointer", ""), "Content-Type");
    EXPECT_EQ(post_job(srv.port(), small_job(1).dump(), a + "Content-Type: application/json; charset=utf-8\r\n").status, 202);
  }
  {  // a full queue says when to come back
    auto t = post_job(srv.port(), small_job(2).dump(), a + kJsonType);
    EXPECT_EQ(t.status, 503);
    EXPECT_FALSE(t.response.header("Retry-After").empty());
  }
  {  // an empty Idempotency-Key is refused, not ignored
    auto t = post_job(srv.port(), small_job(3).dump(), a + kJsonType + "Idempotency-Key: \r\n");
    EXPECT_EQ(t.status, 400);
    EXPECT_EQ(error_of(t).value("pointer", ""), "Idempotency-Key");
  }
  // %2F is part of a segment, not a separator
  EXPECT_EQ(timed_request(srv.port(), "GET", "/v1/jobs%2F1", a).status, 404);
  EXPECT_EQ(timed_request(srv.port(), "GET", "/v1/jobs/1%2Fresult", a).status, 404);
  EXPECT_EQ(timed_request(srv.port(), "GET", "/v1/jobs/1", a).status, 200);
  // the auth scheme is case-insensitive (RFC 7235)
  EXPECT_EQ(timed_request(srv.port(), "GET", "/healthz", "Authorization: bearer tok\r\n").status, 200);
  EXPECT_EQ(timed_request(srv.port(), "GET", "/healthz", "Authorization: BEARER tok\r\n").status, 200);
  EXPECT_EQ(timed_request(srv.port(), "GET", "/healthz", "Authorization: Bearer tok2\r\n").status, 401);
  // HEAD answers the headers of GET
  auto head = timed_request(srv.port(), "HEAD", "/healthz", a);
  EXPECT_EQ(head.status, 200);
  EXPECT_TRUE(head.response.body.empty());
}

TEST(ServiceHostile, MetricsCountersArePrintedExactly) {
  TempDir dir;
  ServerProcess srv(dir.file("s.db"), dir.file("log"));
  ASSERT_GT(srv.port(), 0) << srv.log();
  // A real run of about 1400 particles for 1000+ steps: over a million particle-steps.
  auto sub = post_job(srv.port(), real_job(1.0, 10).dump());
  ASSERT_EQ(sub.status, 202) << sub.response.body;
  ASSERT_TRUE(eventually([&] {
    auto st = json::parse(timed_request(srv.port(), "GET", "/v1/jobs/1").response.body, nullptr, false);
    return st.is_object() && st.value("state", "") == "succeeded";
  }, std::chrono::seconds(120)));
  json result = json::parse(timed_request(srv.port(), "GET", "/v1/jobs/1/result").response.body);
  const auto particles = result["replicas"][0]["particles"].get<std::uint64_t>();
  const auto steps = result["replicas"][0]["steps"].get<std::uint64_t>();
  ASSERT_GT(particles * steps, 1'000'000u);
  const std::string metrics = timed_request(srv.port(), "GET", "/metrics").response.body;
  EXPECT_NE(metrics.find("brisance_particle_steps_total " + std::to_string(particles * steps) + "\n"),
            std::string::npos)
      << metrics;
}

}  // namespace
}  // namespace brisance::server
