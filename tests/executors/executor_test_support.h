#pragma once
// Shared by the executor tests: a temporary spool, jobs as the store would hand them over, and
// a context whose cancel/stop flags a test sets.
#include <atomic>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "engine/io/job_schema.h"
#include "server/executors/executor.h"

namespace brisance::server::testing {

inline std::filesystem::path fresh_dir(const std::string& what) {
  std::random_device rd;
  auto p = std::filesystem::temp_directory_path() /
           ("brisance_" + what + "_" + std::to_string(rd()) + std::to_string(rd()));
  std::filesystem::create_directories(p);
  return p;
}

/// A folder removed at scope exit.
struct ScratchDir {
  std::filesystem::path path = fresh_dir("executor_test");
  ~ScratchDir() {
    std::error_code ec;
    std::filesystem::remove_all(path, ec);
  }
};

/// The job as the store holds it once claimed: validated, hashed, attempt 1.
inline JobRecord claimed(std::int64_t id, const nlohmann::json& job) {
  const nlohmann::json valid = validate_job(job);
  JobRecord r;
  r.id = id;
  r.name = valid.value("name", "unnamed");
  r.spec_json = valid.dump();
  r.spec_hash = job_hash(valid);
  r.state = JobState::running;
  r.attempts = 1;
  return r;
}

/// An expanding fcc box of `size_mm`, 0.1 mm particles, run for `t_end_us`.
inline nlohmann::json box_job(const std::string& name, double size_mm, double t_end_us) {
  return {{"name", name},
          {"seed", 3},
          {"scene", {{"kind", "box"}, {"size_mm", {size_mm, size_mm, size_mm}},
                     {"particle_diameter_mm", 0.1}, {"packing", "fcc"}}},
          {"load", {{"kind", "expansion"}, {"strain_rate_per_s", 3000.0}}},
          {"run", {{"t_end_us", t_end_us}, {"progress_interval_s", 0.1}}}};
}

/// A JSON file's document; null when the file is missing or not JSON (yet).
inline nlohmann::json read_json(const std::filesystem::path& f) {
  std::ifstream in(f);
  return in ? nlohmann::json::parse(in, nullptr, false) : nlohmann::json();
}

/// Flags and callbacks a test drives; counts progress reports and records the stored handle.
struct TestContext {
  std::atomic<bool> cancel{false}, stop{false}, halt{false};
  std::mutex mutex;
  std::vector<Progress> progress;
  std::string ref;

  ExecutionContext make(int threads = 1) {
    ExecutionContext c;
    c.threads = threads;
    c.cancel = &cancel;
    c.stop = &stop;
    c.halt = &halt;
    c.on_progress = [this](const Progress& p) {
      std::lock_guard lock(mutex);
      progress.push_back(p);
    };
    c.record_ref = [this](const std::string& r) {
      std::lock_guard lock(mutex);
      ref = r;
    };
    return c;
  }
  std::size_t progress_count() {
    std::lock_guard lock(mutex);
    return progress.size();
  }
};

inline const char* kind_name(ExecutionOutcome::Kind k) {
  switch (k) {
    case ExecutionOutcome::Kind::succeeded: return "succeeded";
    case ExecutionOutcome::Kind::failed: return "failed";
    case ExecutionOutcome::Kind::cancelled: return "cancelled";
    case ExecutionOutcome::Kind::requeue: return "requeue";
    case ExecutionOutcome::Kind::detached: return "detached";
  }
  return "?";
}

}  // namespace brisance::server::testing
