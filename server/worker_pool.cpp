#include "server/worker_pool.h"

#include "server/service_log.h"

#include <chrono>
#include <cstdio>

namespace brisance::server {

namespace {
using Clock = SteadyClock;
}  // namespace

WorkerPool::WorkerPool(Store& store, Executor& executor, WorkerOptions options)
    : store_(store), executor_(executor), options_(options) {}

WorkerPool::~WorkerPool() { shutdown(0); }

void WorkerPool::start(const std::vector<JobRecord>& reattach) {
  for (const JobRecord& job : reattach) {
    log_line("job " + std::to_string(job.id) + ": following its " + executor_.name() + " run " +
             job.executor_ref.value_or("?") + " again");
    threads_.emplace_back([this, job] { run_one(job); });
  }
  for (int i = 0; i < options_.workers; ++i) threads_.emplace_back([this] { worker_loop(); });
}

void WorkerPool::notify() {
  std::lock_guard lock(mutex_);
  ++pending_notifications_;
  wake_.notify_one();
}

bool WorkerPool::cancel_running(std::int64_t id) {
  std::lock_guard lock(mutex_);
  auto it = running_.find(id);
  if (it == running_.end()) return false;
  it->second->cancel = true;
  it->second->halt = true;
  return true;
}

std::optional<LiveProgress> WorkerPool::live_progress(std::int64_t id) {
  std::lock_guard lock(mutex_);
  auto it = running_.find(id);
  if (it == running_.end()) return std::nullopt;
  return it->second->live;
}

int WorkerPool::running_count() {
  std::lock_guard lock(mutex_);
  return static_cast<int>(running_.size());
}

void WorkerPool::shutdown(double grace_s) {
  {
    std::unique_lock lock(mutex_);
    stopping_ = true;
    wake_.notify_all();
    if (!executor_.stops_at_once())
      idle_.wait_for(lock, std::chrono::duration<double>(grace_s), [&] { return running_.empty(); });
    for (auto& [id, r] : running_) {
      r->stop = true;
      r->halt = true;
    }
  }
  for (auto& t : threads_)
    if (t.joinable()) t.join();
  threads_.clear();
}

void WorkerPool::worker_loop() {
  for (;;) {
    // Drain the queue, then sleep until notified (or the poll interval passes).
    for (;;) {
      {
        std::lock_guard lock(mutex_);
        if (stopping_) return;
      }
      std::optional<JobRecord> job;
      try {
        job = store_.claim_next(executor_.name());
      } catch (const std::exception& e) {
        log_line(std::string("cannot claim a job: ") + e.what());
        break;
      }
      if (!job) break;
      run_one(*job);
    }
    std::unique_lock lock(mutex_);
    wake_.wait_for(lock, std::chrono::duration<double>(options_.idle_poll_s),
                   [&] { return stopping_ || pending_notifications_ > 0; });
    if (stopping_) return;
    if (pending_notifications_ > 0) --pending_notifications_;
  }
}

void WorkerPool::run_one(const JobRecord& job) {
  auto running = std::make_shared<Running>();
  {
    std::lock_guard lock(mutex_);
    running_[job.id] = running;
  }
  // A DELETE may have landed between the claim and the registration above (or, for a job
  // followed again after a restart, while no service ran).
  if (auto now = store_.find_job(job.id); now && now->cancel_requested) running->cancel = running->halt = true;

  ExecutionContext ctx;
  ctx.threads = options_.threads_per_job;
  ctx.concurrent_replicas = options_.concurrent_replicas;
  ctx.cancel = &running->cancel;
  ctx.stop = &running->stop;
  ctx.halt = &running->halt;
  Clock::time_point last_save = Clock::now();
  ctx.on_progress = [&](const Progress& p) {
    {
      std::lock_guard lock(mutex_);
      running->live = {p.fraction, p.simulated_us, p.t_end_us, p.eta_s, p.particle_steps_per_s,
                       p.broken_beams};
    }
    if (seconds_since(last_save) >= options_.progress_save_interval_s) {
      last_save = Clock::now();
      try {
        store_.save_progress(job.id, p.fraction, p.simulated_us, p.eta_s, p.particle_steps_per_s);
      } catch (const std::exception& e) {
        log_line("job " + std::to_string(job.id) + ": progress not saved: " + e.what());
      }
    }
  };
  ctx.record_ref = [&](const std::string& ref) { store_.set_executor_ref(job.id, ref); };

  const Clock::time_point t0 = Clock::now();
  const std::string tag = "job " + std::to_string(job.id) + ": ";
  // The outer try keeps a store failure while recording the outcome from ending the process;
  // the job then stays `running` in the store and is recovered at the next start.
  try {
    ExecutionOutcome out;
    try {
      out = executor_.run(job, ctx);
    } catch (const std::exception& e) {
      out = {ExecutionOutcome::Kind::failed, nullptr, std::string("internal error: ") + e.what()};
    }
    using Kind = ExecutionOutcome::Kind;
    std::optional<JobState> final_state;
    switch (out.kind) {
      case Kind::succeeded:
        if (store_.finish_succeeded(job.id, out.result, seconds_since(t0)))
          final_state = JobState::succeeded;
        else
          log_line(tag + "result not stored (job no longer running)");
        break;
      case Kind::failed:
      case Kind::cancelled:
        final_state = out.kind == Kind::failed ? JobState::failed : JobState::cancelled;
        store_.finish_unsuccessful(job.id, *final_state, out.reason, out.result, seconds_since(t0));
        break;
      case Kind::requeue:
        log_line(tag + out.reason);
        store_.requeue_running(job.id);
        break;
      case Kind::detached:
        log_line(tag + "left running (" + out.reason + ")");
        break;
    }
    if (final_state) executor_.cleanup(job, *final_state);
  } catch (const std::exception& e) {
    log_line(tag + "outcome not recorded: " + e.what());
  }
  std::lock_guard lock(mutex_);
  running_.erase(job.id);
  idle_.notify_all();
}

}  // namespace brisance::server
