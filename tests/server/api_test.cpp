// The HTTP API against a real server on a loopback port, with the simulation replaced by a
// stand-in (fake_run) so these tests are about the service, not the physics.
#include <fstream>
#include <set>
#include <sstream>

#include "engine/analysis/fit_cli.h"
#include "server_test_support.h"

namespace brisance::server {
namespace {

using namespace testing;
using nlohmann::json;

std::int64_t submit(httplib::Client& c, const json& job, int expect_status = 202) {
  auto res = c.Post("/v1/jobs", job.dump(), "application/json");
  EXPECT_TRUE(res) << httplib::to_string(res.error());
  if (!res) return 0;
  EXPECT_EQ(res->status, expect_status) << res->body;
  json body = json::parse(res->body, nullptr, false);
  if (!body.contains("id")) return 0;
  EXPECT_EQ(res->get_header_value("Location"), "/v1/jobs/" + std::to_string(body["id"].get<std::int64_t>()));
  return body["id"].get<std::int64_t>();
}

/// Everything a client can see of the store, for "unchanged" comparisons.
std::string store_snapshot(httplib::Client& c) {
  json jobs = get_json(c, "/v1/jobs?limit=1000");
  for (auto& j : jobs["jobs"]) j.erase("timings");  // queued_s grows with the clock
  return jobs.dump() + get_json(c, "/v1/results?limit=1000").dump();
}

TEST(ServiceApi, SubmitRunsAndTheResultIsStoredAndQueryable) {
  TempDir dir;
  TestServer srv(dir.file("s.db"));
  auto c = srv.client();
  std::int64_t a = submit(*c, small_job(3));
  std::int64_t b = submit(*c, small_job(9));
  ASSERT_TRUE(eventually([&] { return job_state(*c, a) == "succeeded" && job_state(*c, b) == "succeeded"; }));

  json st = get_json(*c, "/v1/jobs/" + std::to_string(a));
  EXPECT_DOUBLE_EQ(st["progress"].get<double>(), 1.0);
  EXPECT_EQ(st["attempts"], 1);
  EXPECT_TRUE(st["timings"]["run_s"].is_number());
  json result = get_json(*c, "/v1/jobs/" + std::to_string(a) + "/result");
  EXPECT_DOUBLE_EQ(result["fit"]["alpha"].get<double>(), 1.3);

  // filter on a stored fit parameter: only job b (alpha 1.9) passes min_alpha=1.5
  json q = get_json(*c, "/v1/results?scene=box&min_alpha=1.5&order=-alpha&limit=10");
  ASSERT_EQ(q["results"].size(), 1u) << q.dump();
  EXPECT_EQ(q["results"][0]["job_id"], b);
  json all = get_json(*c, "/v1/results?scene=box&order=alpha");
  ASSERT_EQ(all["results"].size(), 2u);
  EXPECT_EQ(all["results"][0]["job_id"], a);
  EXPECT_EQ(get_json(*c, "/v1/results?scene=cylinder")["results"].size(), 0u);
}

TEST(ServiceApi, BadRequestsGetJson4xxAndLeaveTheStoreUnchanged) {
  TempDir dir;
  TestServer srv(dir.file("s.db"));
  auto c = srv.client();
  std::int64_t good = submit(*c, small_job(1));
  ASSERT_TRUE(eventually([&] { return job_state(*c, good) == "succeeded"; }));
  const std::string before = store_snapshot(*c);

  struct Bad {
    std::string what, body, pointer;
  };
  json wrong_type = small_job(1);
  wrong_type["seed"] = "one";
  json unknown = small_job(1);
  unknown["scene"]["colour"] = "red";
  json out_of_range = small_job(1);
  out_of_range["run"]["t_end_us"] = -5;
  json huge = small_job(1);
  huge["scene"]["size_mm"] = {1000.0, 1000.0, 1000.0};  // ~1e12 particles of 0.1 mm
  for (const Bad& bad : std::vector<Bad>{
           {"malformed JSON", R"({"name": "x", )", ""},
           {"not an object", "[1, 2]", ""},
           {"wrong type", wrong_type.dump(), "/seed"},
           {"unknown field", unknown.dump(), "/scene/colour"},
           {"out of range", out_of_range.dump(), "/run/t_end_us"},
           {"too many particles", huge.dump(), "/scene/particle_diameter_mm"},
       }) {
    auto res = c->Post("/v1/jobs", bad.body, "application/json");
    ASSERT_TRUE(res) << bad.what << ": " << httplib::to_string(res.error());
    EXPECT_EQ(res->status, 400) << bad.what;
    json err = json::parse(res->body, nullptr, false);
    ASSERT_TRUE(err.is_object()) << bad.what << ": " << res->body;
    EXPECT_TRUE(err["message"].is_string()) << bad.what;
    EXPECT_FALSE(err["error"].get<std::string>().empty()) << bad.what;
    if (!bad.pointer.empty()) {
      EXPECT_EQ(err["pointer"], bad.pointer) << bad.what << ": " << res->body;
    }
  }

  {  // a 10 MB body
    auto big = std::make_shared<httplib::Client>("127.0.0.1", srv.port());
    std::string body = R"({"name": ")" + std::string(10 << 20, 'x') + R"("})";
    auto res = big->Post("/v1/jobs", body, "application/json");
    ASSERT_TRUE(res) << httplib::to_string(res.error());
    EXPECT_EQ(res->status, 413);
    json err = json::parse(res->body, nullptr, false);
    EXPECT_EQ(err["error"], "payload_too_large") << res->body;
  }

  for (const char* query : {
           "/v1/results?scene=box%27%20OR%20%271%27%3D%271",  // box' OR '1'='1
           "/v1/results?scene=box%22%3B%20DROP%20TABLE%20results%3B--",
           "/v1/results?order=alpha%3B%20DELETE%20FROM%20jobs",
           "/v1/results?min_alpha=0%20OR%201%3D1",
           "/v1/results?limit=1%3B%20DROP%20TABLE%20jobs",
           "/v1/results?job_id%3D1%20OR%201=1",
           "/v1/jobs?state=queued%27--",
           "/v1/results?scene=box'%20OR%201=1",  // raw '=' inside the value
       }) {
    int status = 0;
    json err = get_json(*c, std::string(query), &status);
    EXPECT_GE(status, 400) << query;
    EXPECT_LT(status, 500) << query;
    EXPECT_TRUE(err.is_object() && err.contains("message")) << query << ": " << err.dump();
  }

  int status = 0;
  json health = get_json(*c, "/healthz", &status);
  EXPECT_EQ(status, 200);
  EXPECT_EQ(health["status"], "ok");
  EXPECT_EQ(store_snapshot(*c), before);
}

TEST(ServiceApi, CancelsAQueuedAndARunningJob) {
  TempDir dir;
  TestServer srv(dir.file("s.db"));
  auto c = srv.client();
  std::int64_t running = submit(*c, small_job(1, 500));  // 20 × 500 ms, far longer than the test
  ASSERT_TRUE(eventually([&] { return job_state(*c, running) == "running"; }));
  std::int64_t queued = submit(*c, small_job(2, 500));
  EXPECT_EQ(job_state(*c, queued), "queued");

  auto res = c->Delete(("/v1/jobs/" + std::to_string(queued)).c_str());
  ASSERT_TRUE(res);
  EXPECT_EQ(res->status, 202);
  EXPECT_EQ(job_state(*c, queued), "cancelled");

  res = c->Delete(("/v1/jobs/" + std::to_string(running)).c_str());
  ASSERT_TRUE(res);
  EXPECT_EQ(res->status, 202);
  EXPECT_TRUE(json::parse(res->body)["cancel_requested"].get<bool>());
  ASSERT_TRUE(eventually([&] { return job_state(*c, running) == "cancelled"; }));
  json st = get_json(*c, "/v1/jobs/" + std::to_string(running));
  EXPECT_LT(st["progress"].get<double>(), 1.0);
  EXPECT_NE(st["error"].get<std::string>().find("cancel"), std::string::npos);

  res = c->Delete(("/v1/jobs/" + std::to_string(running)).c_str());
  ASSERT_TRUE(res);
  EXPECT_EQ(res->status, 409);
  int status = 0;
  get_json(*c, "/v1/jobs/" + std::to_string(queued) + "/result", &status);
  EXPECT_EQ(status, 409);
  EXPECT_EQ(get_json(*c, "/v1/results")["results"].size(), 0u);
}

TEST(ServiceApi, IdempotencyKeyReturnsTheSameJob) {
  TempDir dir;
  TestServer srv(dir.file("s.db"), fake_engine(), [](ServeOptions& o) { o.workers = 0; });
  auto c = srv.client();
  httplib::Headers key = {{"Idempotency-Key", "run-42"}};
  auto r1 = c->Post("/v1/jobs", key, small_job(1).dump(), "application/json");
  auto r2 = c->Post("/v1/jobs", key, small_job(1).dump(), "application/json");
  ASSERT_TRUE(r1 && r2);
  EXPECT_EQ(r1->status, 202);
  EXPECT_EQ(r2->status, 200);
  EXPECT_EQ(json::parse(r1->body)["id"], json::parse(r2->body)["id"]);
  auto r3 = c->Post("/v1/jobs", key, small_job(2).dump(), "application/json");
  ASSERT_TRUE(r3);
  EXPECT_EQ(r3->status, 409);
  EXPECT_EQ(get_json(*c, "/v1/jobs")["jobs"].size(), 1u);
}

TEST(ServiceApi, FullQueueAnswers503) {
  TempDir dir;
  TestServer srv(dir.file("s.db"), fake_engine(), [](ServeOptions& o) {
    o.workers = 0;
    o.max_queue = 2;
  });
  auto c = srv.client();
  submit(*c, small_job(1));
  submit(*c, small_job(2));
  auto res = c->Post("/v1/jobs", small_job(3).dump(), "application/json");
  ASSERT_TRUE(res);
  EXPECT_EQ(res->status, 503);
  EXPECT_EQ(json::parse(res->body)["error"], "queue_full");
}

TEST(ServiceApi, ListIsPaged) {
  TempDir dir;
  TestServer srv(dir.file("s.db"), fake_engine(), [](ServeOptions& o) { o.workers = 0; });
  auto c = srv.client();
  std::set<std::int64_t> ids;
  for (int i = 0; i < 5; ++i) ids.insert(submit(*c, small_job(i)));
  std::set<std::int64_t> seen;
  std::string next = "/v1/jobs?limit=2";
  int pages = 0;
  while (!next.empty() && pages < 10) {
    json page = get_json(*c, next);
    for (const auto& j : page["jobs"]) seen.insert(j["id"].get<std::int64_t>());
    next = page["next"].is_string() ? page["next"].get<std::string>() : "";
    ++pages;
  }
  EXPECT_EQ(seen, ids);
  EXPECT_EQ(get_json(*c, "/v1/jobs?state=succeeded")["jobs"].size(), 0u);
}

TEST(ServiceApi, TokenIsRequiredWhenSet) {
  TempDir dir;
  TestServer srv(dir.file("s.db"), fake_engine(), [](ServeOptions& o) { o.token = "s3cret"; });
  auto c = srv.client();
  auto res = c->Get("/v1/jobs");
  ASSERT_TRUE(res);
  EXPECT_EQ(res->status, 401);
  c->set_bearer_token_auth("wrong");
  res = c->Get("/v1/jobs");
  ASSERT_TRUE(res);
  EXPECT_EQ(res->status, 401);
  c->set_bearer_token_auth("s3cret");
  res = c->Get("/v1/jobs");
  ASSERT_TRUE(res);
  EXPECT_EQ(res->status, 200);
}

TEST(ServiceApi, DownloadsPageAndMetricsOfAFinishedJob) {
  TempDir dir;
  TestServer srv(dir.file("s.db"));
  auto c = srv.client();
  std::int64_t id = submit(*c, small_job(4));
  ASSERT_TRUE(eventually([&] { return job_state(*c, id) == "succeeded"; }));
  std::string p = "/v1/jobs/" + std::to_string(id);

  auto fsd = c->Get((p + "/fsd.csv").c_str());
  ASSERT_TRUE(fsd);
  EXPECT_EQ(fsd->status, 200);
  EXPECT_EQ(fsd->body, "s,n\n1,10\n2,4\n4,1\n");
  auto mpf = c->Get((p + "/mpf.csv").c_str());
  ASSERT_TRUE(mpf);
  EXPECT_EQ(mpf->body.substr(0, 14), "x_mm,fraction\n");
  auto svg = c->Get((p + "/plot.svg").c_str());
  ASSERT_TRUE(svg);
  EXPECT_EQ(svg->status, 200) << svg->body;
  EXPECT_NE(svg->body.find("<svg"), std::string::npos);

  auto page = c->Get(p.c_str(), {{"Accept", "text/html,application/xhtml+xml"}});
  ASSERT_TRUE(page);
  EXPECT_EQ(page->status, 200);
  EXPECT_NE(page->get_header_value("Content-Type").find("text/html"), std::string::npos);
  EXPECT_NE(page->body.find("succeeded"), std::string::npos);
  EXPECT_NE(page->body.find("<svg"), std::string::npos);
  auto page2 = c->Get((p + "/page").c_str());
  ASSERT_TRUE(page2);
  EXPECT_EQ(page2->body, page->body);

  auto metrics = c->Get("/metrics");
  ASSERT_TRUE(metrics);
  EXPECT_NE(metrics->body.find("brisance_jobs{state=\"succeeded\"} 1\n"), std::string::npos)
      << metrics->body;
  EXPECT_NE(metrics->body.find("brisance_queue_length 0\n"), std::string::npos);
  EXPECT_NE(metrics->body.find("brisance_particle_steps_total"), std::string::npos);

  int status = 0;
  json err = get_json(*c, "/v1/jobs/999999", &status);
  EXPECT_EQ(status, 404);
  EXPECT_EQ(err["error"], "not_found");
  err = get_json(*c, "/v1/nothing-here", &status);
  EXPECT_EQ(status, 404);
  EXPECT_EQ(err["error"], "not_found");
}

TEST(ServiceApi, FitsAnUploadedSievingTable) {
  TempDir dir;
  TestServer srv(dir.file("s.db"), fake_engine(), [](ServeOptions& o) { o.workers = 0; });
  auto c = srv.client();
  std::ifstream in(std::string(BRISANCE_SOURCE_DIR) + "/tests/fixtures/sieve/E1_12gm.csv");
  ASSERT_TRUE(in);
  std::stringstream csv;
  csv << in.rdbuf();
  auto res = c->Post("/v1/fits", csv.str(), "text/csv");
  ASSERT_TRUE(res);
  EXPECT_EQ(res->status, 200) << res->body;
  json fit = json::parse(res->body, nullptr, false);
  EXPECT_TRUE(fit.contains("fit")) << res->body;

  res = c->Post("/v1/fits", "mesh_mm,mpf_percent\n1,abc\n", "text/csv");
  ASSERT_TRUE(res);
  EXPECT_EQ(res->status, 400) << res->body;
  res = c->Post("/v1/fits?fine=2:1", csv.str(), "text/csv");
  ASSERT_TRUE(res);
  EXPECT_EQ(res->status, 400);
  EXPECT_EQ(json::parse(res->body)["pointer"], "fine");
}

// POST /v1/fits takes the options of `brisance fit` (one parser, engine/analysis/fit_options.h):
// the same table and options give the same document as the command line.
TEST(ServiceApi, FitsTakeTheCommandLinesOptions) {
  TempDir dir;
  TestServer srv(dir.file("s.db"), fake_engine(), [](ServeOptions& o) { o.workers = 0; });
  auto c = srv.client();
  const std::string file = std::string(BRISANCE_SOURCE_DIR) + "/tests/fixtures/sieve/E1_12gm.csv";
  std::ifstream in(file);
  ASSERT_TRUE(in);
  std::stringstream csv;
  csv << in.rdbuf();
  auto res = c->Post("/v1/fits?regions=3&table_e=none&drop_row=18&drop_row=0.04&fit=none",
                     csv.str(), "text/csv");
  ASSERT_TRUE(res);
  ASSERT_EQ(res->status, 200) << res->body;
  std::ostringstream out, err;
  ASSERT_EQ(analysis::run_fit_command({file, "--kind", "sieve", "--json", "--regions", "3",
                                       "--table-e", "none", "--drop-row", "18", "--drop-row",
                                       "0.04", "--law", "none"},
                                      out, err),
            0)
      << err.str();
  const json served = json::parse(res->body), cli = json::parse(out.str());
  EXPECT_EQ(served, cli);
  EXPECT_EQ(served["sieve"]["dropped_rows"].size(), 2u);
  EXPECT_TRUE(served["regions"].contains("boulders"));
  EXPECT_TRUE(served["regions"]["auto"]["criteria"]["table_e_mm"].is_null())
      << served["regions"].dump().substr(0, 400);

  // Refusals name the parameter as the client spelled it.
  for (const auto& [query, pointer] : std::vector<std::pair<std::string, std::string>>{
           {"regions=4", "regions"}, {"table_e=2:1", "table_e"}, {"drop_row=-1", "drop_row"},
           {"x_min_mm=0", "x_min_mm"}, {"x_min=1", "x_min"}, {"regions=1&regions=2", "regions"}}) {
    res = c->Post("/v1/fits?" + query, csv.str(), "text/csv");
    ASSERT_TRUE(res);
    EXPECT_EQ(res->status, 400) << query << ": " << res->body;
    EXPECT_EQ(json::parse(res->body)["pointer"], pointer) << query << ": " << res->body;
  }
  // A mesh the table does not have is the fit's own input error.
  res = c->Post("/v1/fits?drop_row=17", csv.str(), "text/csv");
  ASSERT_TRUE(res);
  EXPECT_EQ(res->status, 400) << res->body;
  EXPECT_NE(res->body.find("nearest 18"), std::string::npos) << res->body;
  // n(s) input has no meshes: sieve-only options are refused, not ignored.
  res = c->Post("/v1/fits?drop_row=18", R"({"n_s":[[1,10],[2,5],[4,2]]})", "application/json");
  ASSERT_TRUE(res);
  EXPECT_EQ(res->status, 400) << res->body;
  EXPECT_EQ(json::parse(res->body)["pointer"], "drop_row");
}

// Every route the server registers appears, with its method, in schemas/openapi.yaml.
TEST(ServiceApi, EveryRegisteredRouteIsDocumentedInOpenApi) {
  TempDir dir;
  TestServer srv(dir.file("s.db"), fake_engine(), [](ServeOptions& o) { o.workers = 0; });
  std::ifstream in(std::string(BRISANCE_SOURCE_DIR) + "/schemas/openapi.yaml");
  ASSERT_TRUE(in);
  // A small reader of the layout used there: "  /path:" under "paths:", methods indented 4.
  std::set<std::string> documented;
  std::string line, path;
  bool in_paths = false;
  while (std::getline(in, line)) {
    if (line.rfind("paths:", 0) == 0) {
      in_paths = true;
      continue;
    }
    if (!line.empty() && line[0] != ' ' && line[0] != '#') in_paths = false;
    if (!in_paths) continue;
    if (line.rfind("  /", 0) == 0 && line.back() == ':') {
      path = line.substr(2, line.size() - 3);
    } else if (line.rfind("    ", 0) == 0 && line.size() > 4 && line[4] != ' ' && line.back() == ':') {
      std::string method = line.substr(4, line.size() - 5);
      if (method != "get" && method != "post" && method != "put" && method != "delete" &&
          method != "patch")
        continue;  // e.g. path-level "parameters:"
      for (auto& ch : method) ch = static_cast<char>(std::toupper(static_cast<unsigned char>(ch)));
      documented.insert(method + " " + path);
    }
  }
  ASSERT_FALSE(srv.app().routes().empty());
  for (const auto& r : srv.app().routes())
    EXPECT_TRUE(documented.count(r.method + " " + r.path)) << r.method << " " << r.path
                                                           << " is not in schemas/openapi.yaml";
  EXPECT_EQ(documented.size(), srv.app().routes().size()) << "openapi.yaml documents routes the server lacks";
}

}  // namespace
}  // namespace brisance::server

namespace brisance::server {
namespace {

using namespace testing;

TEST(ServiceApi, ASecondServiceOnTheSameDatabaseIsRefused) {
  TempDir dir;
  TestServer first(dir.file("s.db"), fake_engine(), [](ServeOptions& o) { o.workers = 0; });
  ServeOptions o;
  o.db_path = dir.file("s.db");
  o.port = 0;
  ServiceApp second(o, fake_engine());
  try {
    second.start();
    FAIL() << "a second service started on the same database";
  } catch (const StoreError& e) {
    EXPECT_NE(std::string(e.what()).find("another brisance serve"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace brisance::server
