#pragma once
// `thread`: run_job on the worker thread, inside the service process. No isolation (a crashing
// job takes the service with it), so a service death during such a run counts as an attempt.
// The service tests use it with a stand-in run function.
#include "server/engine_hooks.h"
#include "server/executors/executor.h"

namespace brisance::server {

class ThreadExecutor : public Executor {
 public:
  explicit ThreadExecutor(RunFunction run) : run_(std::move(run)) {}
  const char* name() const override { return "thread"; }
  void check(const nlohmann::json& job) const override;
  ExecutionOutcome run(const JobRecord& job, const ExecutionContext& ctx) override;

 private:
  RunFunction run_;
};

}  // namespace brisance::server
