#pragma once
// The queue's consumers: worker threads that claim queued jobs from the store (the store is the
// queue, so nothing acknowledged lives only in memory), run them through the executor, store
// progress periodically and the outcome at the end. HTTP handler threads never run simulations.
// Jobs an earlier service left running under an executor that outlives it (Slurm) get a thread
// of their own that follows them again.
#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <thread>
#include <vector>

#include "server/executors/executor.h"
#include "server/store.h"

namespace brisance::server {

struct WorkerOptions {
  int workers = 1;
  int threads_per_job = 0;            ///< ExecutionContext::threads (0: OpenMP default)
  bool concurrent_replicas = false;   ///< ExecutionContext::concurrent_replicas
  double progress_save_interval_s = 1.0;
  double idle_poll_s = 1.0;              ///< re-check the store even without a notification
};

/// What a worker knows about its running job, fresher than the store.
struct LiveProgress {
  double progress = 0;
  double simulated_us = 0;
  double t_end_us = 0;
  double eta_s = 0;
  double particle_steps_per_s = 0;
  std::uint64_t broken_beams = 0;
};

class WorkerPool {
 public:
  WorkerPool(Store& store, Executor& executor, WorkerOptions options);
  ~WorkerPool();
  WorkerPool(const WorkerPool&) = delete;
  WorkerPool& operator=(const WorkerPool&) = delete;

  /// Starts the workers, and one follower thread per job in `reattach` (running jobs with a
  /// stored executor handle, from Store::recover_interrupted).
  void start(const std::vector<JobRecord>& reattach = {});
  /// Throws InputError when this pool's executor cannot run the validated job.
  void check_runnable(const nlohmann::json& validated_job) const { executor_.check(validated_job); }
  /// A job was queued: wake one idle worker.
  void notify();
  /// Asks the running job `id` to stop at its next check; false if it does not run here.
  bool cancel_running(std::int64_t id);
  std::optional<LiveProgress> live_progress(std::int64_t id);
  int running_count();

  /// Stops claiming; waits up to `grace_s` for running jobs (at once when the executor
  /// stops_at_once: it bounds the stop by the grace itself), then asks the executor to stop them:
  /// they go back in the queue without spending an attempt (or, under Slurm, keep running for
  /// the next service to follow); joins the threads.
  void shutdown(double grace_s);

 private:
  struct Running {
    std::atomic<bool> cancel{false};
    std::atomic<bool> stop{false};
    std::atomic<bool> halt{false};  ///< cancel || stop
    LiveProgress live;
  };
  void worker_loop();
  void run_one(const JobRecord& job);

  Store& store_;
  Executor& executor_;
  WorkerOptions options_;
  std::vector<std::thread> threads_;
  std::mutex mutex_;
  std::condition_variable wake_;
  std::condition_variable idle_;
  bool stopping_ = false;
  int pending_notifications_ = 0;
  std::map<std::int64_t, std::shared_ptr<Running>> running_;
};

}  // namespace brisance::server
