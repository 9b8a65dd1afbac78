// How a run's ending becomes the job's state: the table the local and Slurm executors share.
#include <signal.h>

#include <gtest/gtest.h>

#include "executor_test_support.h"
#include "server/executors/run_ending.h"

namespace brisance::server {
namespace {

using testing::kind_name;
using Kind = ExecutionOutcome::Kind;

RunEnding exited(int code) {
  RunEnding e;
  e.exit_code = code;
  return e;
}

RunEnding slurm(const std::string& state, std::optional<int> code = std::nullopt, int sig = 0) {
  RunEnding e;
  e.slurm_state = state;
  e.exit_code = code;
  e.signal = sig;
  return e;
}

void expect(const RunEnding& e, Kind kind, const std::string& reason_has) {
  ExecutionOutcome o = job_outcome(e);
  EXPECT_EQ(kind_name(o.kind), std::string(kind_name(kind))) << o.reason;
  EXPECT_NE(o.reason.find(reason_has), std::string::npos) << "reason: " << o.reason;
}

TEST(RunEnding, ASucceededResultWinsOnlyWithExitZeroOrNoKnownStatus) {
  RunEnding e = exited(0);
  e.result = nlohmann::json{{"status", "succeeded"}};
  expect(e, Kind::succeeded, "");
  RunEnding forgotten = slurm("");  // Slurm purged the job, result.json tells
  forgotten.result = nlohmann::json{{"status", "succeeded"}};
  expect(forgotten, Kind::succeeded, "");
  RunEnding odd = exited(3);
  odd.result = nlohmann::json{{"status", "succeeded"}};
  odd.stderr_line = "run failed: x";
  expect(odd, Kind::failed, "run failed: x");
}

TEST(RunEnding, WhatTheServiceAskedForDecidesCancelAndRequeue) {
  RunEnding c = exited(3);
  c.cancel_sent = true;
  expect(c, Kind::cancelled, "cancelled");
  RunEnding k;
  k.signal = SIGKILL;
  k.cancel_sent = k.killed_after_timeout = true;
  expect(k, Kind::cancelled, "did not stop");
  RunEnding s;
  s.signal = SIGTERM;
  s.stop_sent = true;
  expect(s, Kind::requeue, "stopped by the service");
  expect(exited(kExitInterrupted), Kind::requeue, "stopped from outside");
  RunEnding t;
  t.signal = SIGTERM;
  expect(t, Kind::requeue, "signal 15");
}

TEST(RunEnding, MemoryIsNamedFromStderrThePeakOrSlurm) {
  RunEnding a = exited(3);
  a.stderr_line = "internal error: std::bad_alloc";
  a.memory_limit_bytes = 100 << 20;
  expect(a, Kind::failed, "out of memory: the run needed more than its limit of 100 MiB");
  RunEnding b;
  b.signal = SIGKILL;
  b.memory_limit_bytes = 100 << 20;
  b.max_rss_bytes = 99 << 20;
  expect(b, Kind::failed, "peak resident 99 MiB");
  RunEnding c;
  c.signal = SIGKILL;
  c.memory_limit_bytes = 100 << 20;
  c.max_rss_bytes = 10 << 20;  // far below the limit: not memory
  expect(c, Kind::failed, "killed by signal 9");
  expect(slurm("OUT_OF_MEMORY", 0, 9), Kind::failed, "Slurm: OUT_OF_MEMORY");
}

TEST(RunEnding, SlurmStates) {
  expect(slurm("TIMEOUT", 0, 15), Kind::failed, "time limit");
  expect(slurm("NODE_FAIL", 0, 0), Kind::requeue, "NODE_FAIL");
  expect(slurm("PREEMPTED", 0, 0), Kind::requeue, "PREEMPTED");
  expect(slurm("CANCELLED", 0, 15), Kind::cancelled, "outside the service");
  expect(slurm("FAILED", 0, 11), Kind::failed, "crashed: killed by signal 11");
  expect(slurm("", std::nullopt, 0), Kind::failed, "Slurm no longer knows");
  RunEnding gone = slurm("");
  gone.result = nlohmann::json{{"status", "failed"}, {"error", "energy blew up"}};
  expect(gone, Kind::failed, "energy blew up");
}

}  // namespace
}  // namespace brisance::server
