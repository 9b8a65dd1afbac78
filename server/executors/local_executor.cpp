#include "server/executors/local_executor.h"

#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <thread>

#include "engine/api/run_files.h"
#include "server/executors/child_process.h"
#include "server/executors/job_resources.h"
#include "server/executors/run_ending.h"
#include "server/service_log.h"

namespace brisance::server {

namespace {

using Clock = SteadyClock;

}  // namespace

LocalExecutor::LocalExecutor(LocalExecutorOptions options)
    : options_(std::move(options)), spool_(options_.spool), mpi_(runs_mpi(options_.binary.string())) {}

void LocalExecutor::check(const nlohmann::json& job) const {
  check_ranks(job, mpi_, options_.binary.string());
  const JobResources r = job_resources(job);
  if (r.ranks > 1 && !options_.mpi_launcher.empty() && find_on_path(options_.mpi_launcher[0]).empty())
    throw InputError("/resources/ranks", "ranks = " + std::to_string(r.ranks) + " needs " +
                                             options_.mpi_launcher[0] +
                                             ", which this service cannot find on its PATH");
}

std::vector<std::string> LocalExecutor::command(const JobRecord& job, const nlohmann::json& spec, int threads,
                                                bool concurrent_replicas) const {
  const JobResources r = job_resources(spec);
  const auto dir = spool_.job_dir(job.id);
  std::vector<std::string> argv;
  if (r.ranks > 1) {
    argv = options_.mpi_launcher;
    argv.push_back(std::to_string(r.ranks));
    if (::geteuid() == 0) argv.push_back("--allow-run-as-root");
    if (r.ranks > static_cast<int>(std::thread::hardware_concurrency())) argv.push_back("--oversubscribe");
  }
  argv.insert(argv.end(), {options_.binary.string(), "run", (dir / "spec.json").string(), "--out",
                           spool_.run_dir(job.id).string(), "--quiet", "--no-snapshots"});
  if (concurrent_replicas) argv.insert(argv.end(), {"--concurrent-replicas", "on"});
  // A re-queued job continues from the checkpoint its stopped run left (run.checkpoint_every_us,
  // or the one written when it was stopped), on any number of ranks.
  argv.push_back("--resume");
  if (const int t = r.threads(threads); t > 0) {
    argv.push_back("--threads");
    argv.push_back(std::to_string(t));
  }
  return argv;
}

ExecutionOutcome LocalExecutor::run(const JobRecord& job, const ExecutionContext& ctx) {
  using Kind = ExecutionOutcome::Kind;
  const nlohmann::json spec = nlohmann::json::parse(job.spec_json);
  const auto dir = spool_.prepare(job.id, job.spec_json);

  // A child left over from a service that died may still be writing its checkpoint here.
  SpoolLock lock(dir);
  for (auto waited = Clock::now(), told = waited; !lock.acquire(options_.poll_s);) {
    if (ctx.cancel && ctx.cancel->load()) return {Kind::cancelled, nullptr, "cancelled"};
    if (ctx.stop && ctx.stop->load()) return {Kind::requeue, nullptr, "stopped by the service"};
    if (seconds_since(told) >= 30) {
      told = Clock::now();
      log_line("job " + std::to_string(job.id) + ": waiting " + std::to_string(int(seconds_since(waited))) +
               " s for an earlier run of it to release " + (dir / "lock").string());
    }
  }
  if (auto done = spool_.finished_result(job.id, job.spec_hash)) {
    log_line("job " + std::to_string(job.id) + ": stored the result its earlier run left in " + dir.string());
    return {Kind::succeeded, *done, ""};
  }
  spool_.forget_result(job.id);

  const int ranks = job_resources(spec).ranks;
  ChildSpec cs;
  cs.argv = command(job, spec, ctx.threads, ctx.concurrent_replicas);
  cs.working_dir = dir;
  cs.stdout_path = dir / "stdout.txt";
  cs.stderr_path = dir / "stderr.txt";
  // Every rank of a ranked job runs here and gets the limit on its own: they share the fraction.
  cs.data_limit_bytes = memory_limit_bytes(spec) / static_cast<std::uint64_t>(std::max(1, ranks));
  cs.keep_fd = lock.fd();
  spool_.mark_attempt(job.id, job.attempts, "local: " + cs.argv[0] + " " + cs.argv[1] + " ...");
  ChildProcess child(cs);

  RunEnding ending;
  ending.memory_limit_bytes = cs.data_limit_bytes;
  ending.where = (dir / "stderr.txt").string();
  std::uint64_t last_step = ~std::uint64_t{0};
  double last_fraction = -1;
  Clock::time_point asked_at;
  std::optional<ChildExit> exit;
  while (!(exit = child.wait_for(options_.poll_s))) {
    if (auto p = run_files::read_progress(spool_.run_dir(job.id)); p && ctx.on_progress && (p->step != last_step || p->fraction != last_fraction)) {
      last_step = p->step;
      last_fraction = p->fraction;
      ctx.on_progress(*p);
    }
    const bool asked = ending.cancel_sent || ending.stop_sent;
    if (!asked && ctx.cancel && ctx.cancel->load()) {
      child.signal(SIGUSR1);  // brisance run: cancel without a checkpoint, partial result
      ending.cancel_sent = true;
    } else if (!asked && ctx.stop && ctx.stop->load()) {
      // mpirun kills its ranks a second after forwarding SIGTERM, before they can write the
      // checkpoint; SIGUSR2 it forwards and waits, and brisance stops on it as on SIGTERM.
      child.signal(ranks > 1 ? SIGUSR2 : SIGTERM);
      ending.stop_sent = true;
    }
    if (!asked && (ending.cancel_sent || ending.stop_sent)) asked_at = Clock::now();
    const double patience = ending.cancel_sent ? options_.cancel_kill_after_s : options_.stop_kill_after_s;
    if (asked && !ending.killed_after_timeout && seconds_since(asked_at) > patience) {
      child.signal(SIGKILL);
      ending.killed_after_timeout = true;
    }
  }
  ending.exit_code = exit->exited() ? std::optional<int>(exit->exit_code()) : std::nullopt;
  ending.signal = exit->signal();
  ending.max_rss_bytes = exit->max_rss_bytes;
  ending.stderr_line = spool_.stderr_reason(job.id);
  ending.result = spool_.result(job.id);
  ExecutionOutcome out = job_outcome(ending);
  log_line("job " + std::to_string(job.id) + ": child " + std::to_string(child.pid()) + " ended with " +
           exit->describe() + " (peak " + std::to_string(long(exit->max_rss_bytes / (1 << 20))) + " MiB)");
  return out;
}

void LocalExecutor::cleanup(const JobRecord& job, JobState final_state) {
  // A failed job's folder stays: its stderr.txt is what the reason points to.
  if (!options_.keep_spool && final_state != JobState::failed) spool_.remove(job.id);
}

}  // namespace brisance::server
