// The SQLite store on its own: migrations, the queue transitions, exactly-once results and the
// crash-recovery rule.
#include <gtest/gtest.h>

#include "server/store.h"
#include "server_test_support.h"

namespace brisance::server {
namespace {

using testing::TempDir;

NewJob new_job(const std::string& name, std::optional<std::string> key = std::nullopt,
               const std::string& hash = "h1") {
  NewJob j;
  j.name = name;
  j.spec_json = R"({"name":")" + name + R"("})";
  j.spec_hash = hash;
  j.scene_kind = "box";
  j.seed = 7;
  j.idempotency_key = std::move(key);
  return j;
}

TEST(Store, MigratesToTheLatestVersionAndReopens) {
  TempDir dir;
  {
    Store s({dir.file("a.db")});
    EXPECT_EQ(s.schema_version(), Store::latest_schema_version());
    s.insert_job(new_job("x"), 10);
  }
  Store again({dir.file("a.db")});
  EXPECT_EQ(again.schema_version(), Store::latest_schema_version());
  EXPECT_EQ(again.count_by_state()["queued"], 1);
}

TEST(Store, ClaimRunsOldestFirstAndCountsAttempts) {
  TempDir dir;
  Store s({dir.file("a.db")});
  auto a = s.insert_job(new_job("a"), 10);
  auto b = s.insert_job(new_job("b"), 10);
  auto first = s.claim_next();
  ASSERT_TRUE(first);
  EXPECT_EQ(first->id, a.id);
  EXPECT_EQ(first->state, JobState::running);
  EXPECT_EQ(first->attempts, 1);
  auto second = s.claim_next();
  ASSERT_TRUE(second);
  EXPECT_EQ(second->id, b.id);
  EXPECT_FALSE(s.claim_next());
}

TEST(Store, QueueBoundCountsOnlyQueuedJobs) {
  TempDir dir;
  Store s({dir.file("a.db")});
  EXPECT_EQ(s.insert_job(new_job("a"), 2).kind, InsertOutcome::Kind::created);
  EXPECT_EQ(s.insert_job(new_job("b"), 2).kind, InsertOutcome::Kind::created);
  EXPECT_EQ(s.insert_job(new_job("c"), 2).kind, InsertOutcome::Kind::queue_full);
  s.claim_next();
  EXPECT_EQ(s.insert_job(new_job("d"), 2).kind, InsertOutcome::Kind::created);
}

TEST(Store, IdempotencyKeyReturnsTheSameJobOrConflicts) {
  TempDir dir;
  Store s({dir.file("a.db")});
  auto a = s.insert_job(new_job("a", "key-1"), 10);
  auto again = s.insert_job(new_job("a", "key-1"), 10);
  EXPECT_EQ(again.kind, InsertOutcome::Kind::existing);
  EXPECT_EQ(again.id, a.id);
  auto other = s.insert_job(new_job("a", "key-1", "different-hash"), 10);
  EXPECT_EQ(other.kind, InsertOutcome::Kind::key_conflict);
  EXPECT_EQ(s.list_jobs(std::nullopt, 0, 100).size(), 1u);
}

TEST(Store, ResultIsStoredExactlyOnceWithItsColumns) {
  TempDir dir;
  Store s({dir.file("a.db")});
  auto a = s.insert_job(new_job("a"), 10);
  s.claim_next();
  nlohmann::json result = {{"fit", {{"alpha", 1.25}, {"alpha_err", 0.5}, {"selected", "eq3_2"}}},
                           {"timing", {{"wall_s", 2.0}, {"particle_steps_per_s", 10.0}}}};
  EXPECT_TRUE(s.finish_succeeded(a.id, result, 2.0));
  EXPECT_FALSE(s.finish_succeeded(a.id, result, 2.0));  // no longer running
  EXPECT_EQ(s.result_rows_for(a.id), 1);
  auto rows = s.query_results({});
  ASSERT_EQ(rows.size(), 1u);
  EXPECT_DOUBLE_EQ(rows[0]["alpha"].get<double>(), 1.25);
  EXPECT_EQ(rows[0]["fit_selected"], "eq3_2");
  EXPECT_EQ(rows[0]["seed"], 7);
  EXPECT_TRUE(rows[0]["beta"].is_null());
  EXPECT_DOUBLE_EQ(s.totals().particle_steps, 20.0);
  EXPECT_EQ(s.find_job(a.id)->state, JobState::succeeded);
}

TEST(Store, InterruptedJobsAreRequeuedUntilTheyRunOutOfAttempts) {
  TempDir dir;
  Store s({dir.file("a.db")});
  auto a = s.insert_job(new_job("a"), 10);
  for (int attempt = 1; attempt <= 3; ++attempt) {
    auto j = s.claim_next();
    ASSERT_TRUE(j);
    EXPECT_EQ(j->attempts, attempt);
    // the process "dies" here: the job stays running
    RecoveryReport r = s.recover_interrupted(3);
    if (attempt < 3) {
      EXPECT_EQ(r.requeued, 1);
      EXPECT_EQ(s.find_job(a.id)->state, JobState::queued);
    } else {
      EXPECT_EQ(r.failed, 1);
      auto f = s.find_job(a.id);
      EXPECT_EQ(f->state, JobState::failed);
      ASSERT_TRUE(f->error);
      EXPECT_NE(f->error->find("3 times"), std::string::npos) << *f->error;
    }
  }
}

TEST(Store, GracefulRequeueDoesNotSpendAnAttempt) {
  TempDir dir;
  Store s({dir.file("a.db")});
  auto a = s.insert_job(new_job("a"), 10);
  s.claim_next();
  s.requeue_running(a.id);
  auto j = s.find_job(a.id);
  EXPECT_EQ(j->state, JobState::queued);
  EXPECT_EQ(j->attempts, 0);
}

TEST(Store, CancelQueuedAtOnceRunningByRequest) {
  TempDir dir;
  Store s({dir.file("a.db")});
  auto a = s.insert_job(new_job("a"), 10);
  auto b = s.insert_job(new_job("b"), 10);
  s.claim_next();  // a runs
  EXPECT_EQ(s.request_cancel(b.id), CancelOutcome::cancelled);
  EXPECT_EQ(s.find_job(b.id)->state, JobState::cancelled);
  EXPECT_EQ(s.request_cancel(a.id), CancelOutcome::requested);
  EXPECT_TRUE(s.find_job(a.id)->cancel_requested);
  EXPECT_EQ(s.request_cancel(b.id), CancelOutcome::already_final);
  EXPECT_EQ(s.request_cancel(999), CancelOutcome::not_found);
  EXPECT_FALSE(s.claim_next());  // the cancelled job is never claimed
  // a crash with a cancel pending does not run the job again
  EXPECT_EQ(s.recover_interrupted(3).cancelled, 1);
  EXPECT_EQ(s.find_job(a.id)->state, JobState::cancelled);
}

TEST(Store, UsesWalMode) {
  TempDir dir;
  Store s({dir.file("a.db")});
  Connection c(dir.file("a.db"), false, 1000);
  auto st = c.prepare("PRAGMA journal_mode");
  ASSERT_TRUE(st.step());
  EXPECT_EQ(st.text(0), "wal");
}

}  // namespace
}  // namespace brisance::server
