#include "server/executors/run_ending.h"

#include <signal.h>

#include <cmath>
#include <cstring>

#include "server/executors/job_resources.h"

namespace brisance::server {

namespace {

using Kind = ExecutionOutcome::Kind;

std::string mib(double bytes) { return std::to_string(static_cast<long long>(std::llround(bytes / (1 << 20)))) + " MiB"; }

bool mentions_memory(const std::string& s) {
  for (const char* phrase : {"bad_alloc", "Cannot allocate memory", "out of memory", "Out Of Memory",
                             "Thread creation failed", "oom-kill", "OOM"})
    if (s.find(phrase) != std::string::npos) return true;
  return false;
}

std::string signal_text(int sig) {
  const char* name = ::strsignal(sig);
  return "signal " + std::to_string(sig) + " (" + (name ? name : "?") + ")";
}

std::string with_detail(std::string reason, const RunEnding& e) {
  if (!e.stderr_line.empty() && reason.find(e.stderr_line) == std::string::npos)
    reason += "; stderr: " + e.stderr_line;
  if (!e.where.empty()) reason += " (see " + e.where + ")";
  return reason;
}

std::string text_field(const nlohmann::json& doc, const char* key) {
  return doc.contains(key) && doc[key].is_string() ? doc[key].get<std::string>() : std::string("?");
}

nlohmann::json partial(const RunEnding& e) { return e.result ? *e.result : nlohmann::json(); }

bool out_of_memory(const RunEnding& e) {
  if (e.slurm_state == "OUT_OF_MEMORY") return true;
  if (mentions_memory(e.stderr_line)) return true;
  const bool fatal_signal = e.signal == SIGKILL || e.signal == SIGSEGV || e.signal == SIGABRT || e.signal == SIGBUS;
  return fatal_signal && e.memory_limit_bytes > 0 && e.max_rss_bytes >= 0.9 * double(e.memory_limit_bytes);
}

std::string memory_reason(const RunEnding& e) {
  std::string r = "out of memory: the run needed more than ";
  if (e.memory_limit_bytes > 0)
    r += "its limit of " + mib(double(e.memory_limit_bytes)) + " (limits.memory_fraction × " +
         mib(double(physical_ram_bytes())) + " of RAM, counting its data and thread stacks)";
  else
    r += "the memory it was given";
  if (e.max_rss_bytes > 0) r += "; peak resident " + mib(e.max_rss_bytes);
  if (e.slurm_state == "OUT_OF_MEMORY") r += "; Slurm: OUT_OF_MEMORY";
  return r + "; use larger particles, a smaller scene or a larger limits.memory_fraction";
}

}  // namespace

ExecutionOutcome job_outcome(const RunEnding& e) {
  const bool succeeded = e.result && text_field(*e.result, "status") == "succeeded";
  if (succeeded && (!e.exit_code || *e.exit_code == 0)) return {Kind::succeeded, *e.result, ""};

  if (e.cancel_sent)
    return {Kind::cancelled, partial(e),
            e.killed_after_timeout ? "cancelled (it did not stop when asked and was killed)" : "cancelled"};
  if (e.slurm_state.rfind("CANCELLED", 0) == 0)
    return {Kind::cancelled, partial(e), "cancelled outside the service (Slurm: " + e.slurm_state + ")"};
  if (e.stop_sent) return {Kind::requeue, nullptr, "stopped by the service; re-queued"};
  if (e.slurm_state == "NODE_FAIL" || e.slurm_state == "BOOT_FAIL" || e.slurm_state == "PREEMPTED" ||
      e.slurm_state == "REQUEUED")
    return {Kind::requeue, nullptr, "Slurm: " + e.slurm_state + " (not the job's doing); re-queued"};
  if (e.slurm_state == "TIMEOUT")
    return {Kind::failed, partial(e),
            with_detail("reached its Slurm time limit (resources.time_limit_min, or the partition's)", e)};
  if (out_of_memory(e)) return {Kind::failed, partial(e), with_detail(memory_reason(e), e)};
  const bool outside_stop =
      (e.exit_code && *e.exit_code == kExitInterrupted) ||
      e.signal == SIGTERM || e.signal == SIGINT || e.signal == SIGHUP;
  if (outside_stop)
    return {Kind::requeue, nullptr,
            "stopped from outside the service (" +
                (e.signal ? signal_text(e.signal) : "exit status " + std::to_string(*e.exit_code)) +
                "); re-queued"};
  if (e.exit_code && *e.exit_code == 2)
    return {Kind::failed, nullptr, with_detail("invalid job (exit status 2)", e)};
  if (e.exit_code && *e.exit_code == 3) {
    std::string why = e.stderr_line.empty() ? "the run failed (exit status 3)" : e.stderr_line;
    return {Kind::failed, partial(e), with_detail(why, e)};
  }
  if (e.signal == SIGKILL)
    return {Kind::failed, partial(e),
            with_detail("killed by " + signal_text(e.signal) +
                            " from outside (the kernel's OOM killer or an administrator)", e)};
  if (e.signal)
    return {Kind::failed, partial(e), with_detail("crashed: killed by " + signal_text(e.signal), e)};
  if (e.exit_code && *e.exit_code == 0)
    return {Kind::failed, nullptr, with_detail("exited with status 0 but left no result.json", e)};
  if (e.exit_code)
    return {Kind::failed, partial(e), with_detail("exited with status " + std::to_string(*e.exit_code), e)};
  if (e.result)  // Slurm forgot the job, but the run left its own account
    return {Kind::failed, partial(e),
            with_detail("ended with status " + text_field(*e.result, "status") + ": " +
                            text_field(*e.result, "error"), e)};
  return {Kind::failed, nullptr,
          with_detail("ended without a result, and Slurm no longer knows how" +
                          (e.slurm_state.empty() ? std::string() : " (state " + e.slurm_state + ")"), e)};
}

}  // namespace brisance::server
