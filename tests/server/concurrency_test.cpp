// Many clients at once: every acknowledged submission is stored exactly once.
#include <mutex>
#include <set>

#include "server_test_support.h"

namespace brisance::server {
namespace {

using namespace testing;
using nlohmann::json;

TEST(ServiceConcurrency, FiveHundredSubmissionsFromEightThreadsAreStoredExactlyOnce) {
  TempDir dir;
  // No workers: the test is about acknowledgement and storage, not about running 500 jobs.
  TestServer srv(dir.file("s.db"), fake_engine(), [](ServeOptions& o) {
    o.workers = 0;
    o.max_queue = 1000;
  });
  constexpr int kThreads = 8, kTotal = 500;
  std::mutex m;
  std::multiset<std::int64_t> acked_ids;
  std::set<std::string> acked_names;
  int transport_errors = 0, other_status = 0;
  std::vector<std::thread> threads;
  for (int t = 0; t < kThreads; ++t) {
    threads.emplace_back([&, t] {
      auto c = srv.client();
      for (int i = t; i < kTotal; i += kThreads) {
        json job = small_job(i);
        job["name"] = "concurrent-" + std::to_string(i);
        auto res = c->Post("/v1/jobs", job.dump(), "application/json");
        std::lock_guard lock(m);
        if (!res) {
          ++transport_errors;
        } else if (res->status == 202) {
          acked_ids.insert(json::parse(res->body)["id"].get<std::int64_t>());
          acked_names.insert(job["name"].get<std::string>());
        } else {
          ++other_status;
        }
      }
    });
  }
  for (auto& th : threads) th.join();
  EXPECT_EQ(transport_errors, 0);
  EXPECT_EQ(other_status, 0);
  ASSERT_EQ(acked_ids.size(), static_cast<std::size_t>(kTotal));
  EXPECT_EQ(std::set<std::int64_t>(acked_ids.begin(), acked_ids.end()).size(), acked_ids.size())
      << "an id was acknowledged twice";

  std::multiset<std::int64_t> stored_ids;
  std::multiset<std::string> stored_names;
  for (const auto& j : srv.app().store().list_jobs(std::nullopt, 0, 10 * kTotal)) {
    stored_ids.insert(j.id);
    stored_names.insert(j.name);
  }
  EXPECT_EQ(stored_ids, acked_ids);
  EXPECT_EQ(std::set<std::string>(stored_names.begin(), stored_names.end()), acked_names);
  EXPECT_EQ(stored_names.size(), acked_names.size()) << "a submission was stored twice";
}

}  // namespace
}  // namespace brisance::server
