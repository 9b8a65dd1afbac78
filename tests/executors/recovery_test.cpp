// What a service start does with the jobs a dead service left `running`, per executor: a run in
// its own process gets its attempt back, an in-process run does not (it may have been the
// cause), a Slurm run with a stored job id is followed again, never re-queued.
#include <gtest/gtest.h>

#include "executor_test_support.h"
#include "server/store.h"

namespace brisance::server {
namespace {

using testing::ScratchDir;

NewJob new_job(const std::string& name) {
  NewJob j;
  j.name = name;
  j.spec_json = "{}";
  j.spec_hash = name;
  j.scene_kind = "box";
  return j;
}

TEST(Recovery, AChildProcessRunGetsItsAttemptBackAndAnInProcessRunDoesNot) {
  ScratchDir d;
  Store s({(d.path / "s.db").string()});
  const auto local = s.insert_job(new_job("local"), 100).id;
  const auto thread = s.insert_job(new_job("thread"), 100).id;
  ASSERT_EQ(s.claim_next("local")->id, local);
  ASSERT_EQ(s.claim_next("thread")->id, thread);
  // The service dies here, three times over.
  for (int restart = 1; restart <= 3; ++restart) {
    RecoveryReport r = s.recover_interrupted(3);
    EXPECT_EQ(s.find_job(local)->attempts, 0) << "restart " << restart;
    if (restart < 3) {
      EXPECT_EQ(r.requeued, 2);
      EXPECT_EQ(s.find_job(thread)->attempts, restart);
    }
    EXPECT_EQ(s.claim_next("local")->id, local);
    if (restart < 3) {
      EXPECT_EQ(s.claim_next("thread")->id, thread);
    }
  }
  RecoveryReport last = s.recover_interrupted(3);
  EXPECT_EQ(s.find_job(local)->state, JobState::queued);
  EXPECT_EQ(s.find_job(thread)->state, JobState::failed);
  EXPECT_NE(s.find_job(thread)->error->find("inside it"), std::string::npos);
  EXPECT_EQ(last.failed, 0);  // it failed at the third recovery already
}

TEST(Recovery, ASlurmRunWithAStoredJobIdIsFollowedAgainNotRequeued) {
  ScratchDir d;
  Store s({(d.path / "s.db").string()});
  const auto submitted = s.insert_job(new_job("submitted"), 100).id;
  const auto unsubmitted = s.insert_job(new_job("died before sbatch"), 100).id;
  ASSERT_EQ(s.claim_next("slurm")->id, submitted);
  s.set_executor_ref(submitted, "4242");
  ASSERT_EQ(s.claim_next("slurm")->id, unsubmitted);

  // A service with another executor leaves the Slurm job alone: running it here would run it twice.
  RecoveryReport elsewhere = s.recover_interrupted(3, "");
  EXPECT_EQ(elsewhere.left_elsewhere, 1);
  EXPECT_TRUE(elsewhere.reattach.empty());
  EXPECT_EQ(s.find_job(submitted)->state, JobState::running);
  EXPECT_EQ(s.find_job(unsubmitted)->state, JobState::queued);
  EXPECT_EQ(s.find_job(unsubmitted)->attempts, 0);

  RecoveryReport slurm = s.recover_interrupted(3, "slurm");
  ASSERT_EQ(slurm.reattach.size(), 1u);
  EXPECT_EQ(slurm.reattach[0].id, submitted);
  EXPECT_EQ(slurm.reattach[0].executor_ref.value_or(""), "4242");
  EXPECT_EQ(slurm.reattach[0].attempts, 1);
  EXPECT_EQ(s.find_job(submitted)->state, JobState::running);
}

TEST(Recovery, AClaimForgetsThePreviousRunsHandle) {
  ScratchDir d;
  Store s({(d.path / "s.db").string()});
  const auto id = s.insert_job(new_job("node failure"), 100).id;
  s.claim_next("slurm");
  s.set_executor_ref(id, "77");
  s.requeue_running(id);  // e.g. NODE_FAIL: run it again
  auto again = s.claim_next("slurm");
  ASSERT_TRUE(again);
  EXPECT_FALSE(again->executor_ref.has_value());
  EXPECT_EQ(again->executor.value_or(""), "slurm");
}

}  // namespace
}  // namespace brisance::server
