#include "server/executors/thread_executor.h"

#include "server/executors/job_resources.h"

namespace brisance::server {

void ThreadExecutor::check(const nlohmann::json& job) const {
  if (job_resources(job).ranks > 1)
    throw InputError("/resources/ranks",
                     "this service runs jobs inside its own process (--executor thread), one rank "
                     "each; ranks > 1 needs --executor local or slurm");
}

ExecutionOutcome ThreadExecutor::run(const JobRecord& job, const ExecutionContext& ctx) {
  const nlohmann::json spec = nlohmann::json::parse(job.spec_json);
  RunControl control;
  control.threads = job_resources(spec).threads(ctx.threads);
  control.concurrent_replicas = ctx.concurrent_replicas;
  control.progress_interval_s = 0.5;  // also how often a cancel is noticed
  control.cancel = ctx.halt;
  control.on_progress = ctx.on_progress;
  using Kind = ExecutionOutcome::Kind;
  try {
    return {Kind::succeeded, run_(spec, control), ""};
  } catch (const RunCancelled& e) {
    if (ctx.cancel && ctx.cancel->load())
      return {Kind::cancelled, e.result(), std::string("cancelled: ") + e.what()};
    return {Kind::requeue, nullptr, "stopped by the service"};
  } catch (const RunFailure& e) {
    return {Kind::failed, e.result(), e.what()};
  } catch (const InputError& e) {
    return {Kind::failed, nullptr, "invalid job at " + e.pointer() + ": " + e.what()};
  }
}

}  // namespace brisance::server
