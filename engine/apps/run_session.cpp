#include "engine/apps/run_session.h"

#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <omp.h>

#include "engine/api/rank_split.h"
#include "engine/api/run_files.h"
#include "engine/apps/run_log.h"
#include "engine/io/job_schema.h"
#include "engine/io/result_file.h"

namespace brisance {

namespace {

namespace fs = std::filesystem;
using nlohmann::json;

std::atomic<bool> g_interrupt{false}, g_cancel{false};

extern "C" void on_interrupt(int signal) {
  g_interrupt.store(true);
  // A second Ctrl-C is not caught: it kills the process. SIGTERM stays caught (a batch
  // system or service manager may send it twice; the checkpoint is written once).
  if (signal == SIGINT) std::signal(SIGINT, SIG_DFL);
}

extern "C" void on_cancel(int) { g_cancel.store(true); }

/// While the run goes: SIGINT and SIGTERM stop it after a checkpoint, SIGUSR1 cancels it
/// (a job service's cancel: no checkpoint, status "cancelled"). SIGUSR2 stops it after a
/// checkpoint too: mpirun forwards it to every rank without killing them a second later, as it
/// does after forwarding SIGTERM. Restores the previous handlers.
class SignalGuard {
 public:
  SignalGuard()
      : int_(std::signal(SIGINT, on_interrupt)),
        term_(std::signal(SIGTERM, on_interrupt)),
        usr1_(std::signal(SIGUSR1, on_cancel)),
        usr2_(std::signal(SIGUSR2, on_interrupt)) {}
  ~SignalGuard() {
    std::signal(SIGINT, int_);
    std::signal(SIGTERM, term_);
    std::signal(SIGUSR1, usr1_);
    std::signal(SIGUSR2, usr2_);
  }
  SignalGuard(const SignalGuard&) = delete;
  SignalGuard& operator=(const SignalGuard&) = delete;

 private:
  void (*int_)(int);
  void (*term_)(int);
  void (*usr1_)(int);
  void (*usr2_)(int);
};

const json* at(const json& doc, const char* pointer) {
  const json::json_pointer p(pointer);
  if (!doc.contains(p)) return nullptr;
  const json& v = doc.at(p);
  return v.is_null() ? nullptr : &v;
}

std::string number_text(const json& doc, const char* pointer, const char* format = "%.4g") {
  const json* v = at(doc, pointer);
  if (!v || !v->is_number()) return "n/a";
  char buf[64];
  if (v->is_number_integer())
    std::snprintf(buf, sizeof buf, "%lld", static_cast<long long>(v->get<std::int64_t>()));
  else
    std::snprintf(buf, sizeof buf, format, v->get<double>());
  return buf;
}

std::string line(const char* format, const std::string& a, const std::string& b = "",
                 const std::string& c = "") {
  char buf[512];
  std::snprintf(buf, sizeof buf, format, a.c_str(), b.c_str(), c.c_str());
  return buf;
}

void remove_checkpoint(const fs::path& dir) {
  std::error_code ec;
  fs::remove(dir / run_files::kCheckpoint, ec);
}

}  // namespace

std::string summary_text(const json& result, const fs::path& written) {
  std::string s;
  s += line("result     %s\n", written.string());
  s += line("status     %s\n", result.value("status", std::string("?")));
  s += line("particles  %s   beams %s   (%s beams/particle)\n", number_text(result, "/scene/particles"),
            number_text(result, "/scene/beams"), number_text(result, "/scene/beams_per_particle", "%.3g"));
  s += line("steps      %s   dt %s s (%s dt_crit)\n", number_text(result, "/timing/steps"),
            number_text(result, "/dt_s", "%.3g"), number_text(result, "/dt_over_dt_crit", "%.2f"));
  s += line("fragments  %s   largest %s of the mass\n", number_text(result, "/fragments/count"),
            number_text(result, "/fragments/largest_mass_fraction", "%.3g"));
  if (const json* fit = at(result, "/fit"); fit && fit->is_object()) {
    if (fit->contains("alpha") && (*fit)["alpha"].is_number())
      s += line("fit        %s: alpha = %s +- %s\n", fit->value("selected", std::string("?")),
                number_text(*fit, "/alpha"), number_text(*fit, "/alpha_err", "%.2g"));
    else
      s += line("fit        %s: %s\n", fit->value("status", std::string("not done")),
                fit->value("reason", std::string("")));
  }
  s += line("energy     balance error %s\n", number_text(result, "/energy/balance_error", "%.3g"));
  s += line("wall time  %s s   (%s particle-steps/s)\n", number_text(result, "/timing/wall_s", "%.3g"),
            number_text(result, "/timing/particle_steps_per_s", "%.3g"));
  s += line("           scene build %s s, stepping %s s, %s simulated µs per wall s\n",
            number_text(result, "/timing/scene_build_s", "%.3g"), number_text(result, "/timing/run_s", "%.3g"),
            number_text(result, "/timing/simulated_us_per_s", "%.3g"));
  return s;
}

int run_session(int argc, char** argv, const SessionOptions& options,
                const std::function<json(const RunControl&)>& body) {
  if (options.split && options.split->rank() != 0) {
    // Another rank: the same calls, no files, no output; it ends as rank 0 does.
    RunControl control;
    control.threads = options.threads;
    control.concurrent_replicas = options.concurrent_replicas;
    control.ranks = options.split;
    control.snapshots = options.snapshots;
    control.interrupt = &g_interrupt;
    control.cancel = &g_cancel;
    g_interrupt.store(false);
    g_cancel.store(false);
    SignalGuard signals;
    try {
      body(control);
    } catch (const RunFailure& failure) {
      // Stopped by a signal after the checkpoint rank 0 wrote: every rank exits as it does.
      const auto* interrupted = dynamic_cast<const RunInterrupted*>(&failure);
      return interrupted && interrupted->checkpoint_written() ? kExitInterrupted : 3;
    }
    return 0;
  }
  const int replicas = options.job.value("replicas", 1);
  RunLog log(options.out_dir / run_files::kLog, options.append_log, options.quiet, replicas);
  RunControl control;
  control.threads = options.threads;
  control.concurrent_replicas = options.concurrent_replicas;
  control.progress_interval_s = options.job["run"]["progress_interval_s"].get<double>();
  control.interrupt = &g_interrupt;
  control.cancel = &g_cancel;
  control.ranks = options.split;
  control.snapshots = options.snapshots;
  control.output_dir = options.out_dir.string();
  control.on_progress = [&log](const Progress& p) { log.progress(p); };
  control.on_event = [&log](EventLevel level, const std::string& m) { log.event(level, m); };
  const int threads = options.threads > 0 ? options.threads : omp_get_max_threads();
  log.header(argc, argv, options.command, threads, options.job, options.out_dir);

  g_interrupt.store(false);
  g_cancel.store(false);
  SignalGuard signals;
  const auto t0 = std::chrono::steady_clock::now();
  auto wall = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(); };
  json result;
  try {
    result = body(control);
  } catch (const RunFailure& failure) {
    json partial = failure.result();
    if (!partial.is_object()) partial = json::object();
    if (!partial.contains("status")) partial["status"] = "failed";
    if (!partial.contains("error") || partial["error"].is_null()) partial["error"] = failure.what();
    if (!partial.contains("job")) partial["job"] = options.job;
    const fs::path written = write_result(options.out_dir, partial);
    const auto* interrupted = dynamic_cast<const RunInterrupted*>(&failure);
    const bool resumable = interrupted && interrupted->checkpoint_written();
    if (resumable) {
      log.event(EventLevel::warning, std::string(failure.what()) + "; continue with `brisance resume " +
                                         options.out_dir.string() + "`");
    } else {
      log.error(failure.what());
      // Resuming a failed run would fail the same way: the checkpoint has served.
      if (!interrupted) remove_checkpoint(options.out_dir);
    }
    log.event(EventLevel::info, "partial result: " + written.string());
    log.end(partial["status"].get<std::string>(), wall());
    return resumable ? kExitInterrupted : 3;
  }
  log.end_line();
  const fs::path written = write_result(options.out_dir, result);
  remove_checkpoint(options.out_dir);
  // A result that breaks its own schema is a bug worth seeing, not a reason to lose the run.
  for (const auto& problem : validate_result(result))
    log.event(EventLevel::warning, "result.json does not match the result schema: " + problem);
  const std::string summary = summary_text(result, written);
  std::fputs(summary.c_str(), stdout);
  std::fflush(stdout);
  log.file_only(summary);
  log.end("succeeded", wall());
  return 0;
}

}  // namespace brisance
