#include "server/worker_pool.h"

#include <chrono>
#include <cstdio>

namespace brisance::server {

namespace {
using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}
void log_line(const std::string& s) { std::fprintf(stderr, "brisance serve: %s\n", s.c_str()); }
}  // namespace

WorkerPool::WorkerPool(Store& store, RunFunction run, WorkerOptions options)
    : store_(store), run_(std::move(run)), options_(options) {}

WorkerPool::~WorkerPool() { shutdown(0); }

void WorkerPool::start() {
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
    idle_.wait_for(lock, std::chrono::duration<double>(grace_s), [&] { return running_.empty(); });
    for (auto& [id, r] : running_) {
      r->for_shutdown = true;
      r->cancel = true;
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
        job = store_.claim_next();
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
  // A DELETE may have landed between the claim and the registration above.
  if (auto now = store_.find_job(job.id); now && now->cancel_requested) running->cancel = true;

  RunControl control;
  control.threads = options_.threads_per_job;
  control.progress_interval_s = options_.cancel_check_interval_s;
  control.cancel = &running->cancel;
  Clock::time_point last_save = Clock::now();
  control.on_progress = [&](const Progress& p) {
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

  const Clock::time_point t0 = Clock::now();
  // The outer try keeps a store failure while recording the outcome from ending the process;
  // the job then stays `running` in the store and is re-queued at the next start.
  try {
    try {
      nlohmann::json spec = nlohmann::json::parse(job.spec_json);
      nlohmann::json result = run_(spec, control);
      if (!store_.finish_succeeded(job.id, result, seconds_since(t0)))
        log_line("job " + std::to_string(job.id) + ": result not stored (job no longer running)");
    } catch (const RunCancelled& e) {
      if (running->for_shutdown)
        store_.requeue_running(job.id);
      else
        store_.finish_unsuccessful(job.id, JobState::cancelled, std::string("cancelled: ") + e.what(),
                                   e.result(), seconds_since(t0));
    } catch (const RunFailure& e) {
      store_.finish_unsuccessful(job.id, JobState::failed, e.what(), e.result(), seconds_since(t0));
    } catch (const InputError& e) {
      store_.finish_unsuccessful(job.id, JobState::failed,
                                 "invalid job at " + e.pointer() + ": " + e.what(), nullptr,
                                 seconds_since(t0));
    } catch (const std::exception& e) {
      store_.finish_unsuccessful(job.id, JobState::failed,
                                 std::string("internal error: ") + e.what(), nullptr,
                                 seconds_since(t0));
    }
  } catch (const std::exception& e) {
    log_line("job " + std::to_string(job.id) + ": outcome not recorded: " + e.what());
  }
  std::lock_guard lock(mutex_);
  running_.erase(job.id);
  idle_.notify_all();
}

}  // namespace brisance::server
