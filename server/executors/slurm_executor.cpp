#include "server/executors/slurm_executor.h"

#include <chrono>
#include <cstdio>
#include <functional>
#include <sstream>
#include <thread>

#include "engine/api/run_files.h"
#include "engine/io/json_file.h"
#include "server/executors/child_process.h"
#include "server/executors/job_resources.h"
#include "server/executors/run_ending.h"
#include "server/executors/slurm_script.h"
#include "server/service_log.h"

namespace brisance::server {

namespace {

using Clock = SteadyClock;

std::string trimmed(const std::string& s) {
  std::size_t b = s.find_first_not_of(" \t\r\n"), e = s.find_last_not_of(" \t\r\n");
  return b == std::string::npos ? "" : s.substr(b, e - b + 1);
}

std::string first_line(const std::string& s) { return trimmed(s.substr(0, s.find('\n'))); }

/// Slurm cannot be reached right now (the controller restarts, the network hiccups): retry.
bool transient(const CommandResult& r) {
  for (const char* m : {"Unable to contact", "Socket timed out", "Zero Bytes were transmitted",
                        "Connection refused", "Communication connection failure", "killed after"})
    if (r.err.find(m) != std::string::npos) return true;
  return r.exit_code == -1;
}

/// "3:0" → exit 3, signal 0.
void parse_exit_code(const std::string& text, std::optional<int>& exit_code, int& signal) {
  const auto colon = text.find(':');
  if (colon == std::string::npos) return;
  try {
    exit_code = std::stoi(text.substr(0, colon));
    signal = std::stoi(text.substr(colon + 1));
    if (signal != 0) exit_code.reset();
  } catch (const std::exception&) {
    exit_code.reset();
    signal = 0;
  }
}

bool is_final(const std::string& state) {
  for (const char* s : {"COMPLETED", "FAILED", "CANCELLED", "TIMEOUT", "OUT_OF_MEMORY", "NODE_FAIL",
                        "PREEMPTED", "BOOT_FAIL", "DEADLINE", "SPECIAL_EXIT", "REVOKED"})
    if (state.rfind(s, 0) == 0) return true;
  return false;
}

void sleep_s(double s) { std::this_thread::sleep_for(std::chrono::duration<double>(s)); }

}  // namespace

SlurmExecutor::SlurmExecutor(SlurmExecutorOptions options)
    : options_(std::move(options)), spool_(options_.spool), mpi_(runs_mpi(options_.binary.string())) {
  char buf[16];
  std::snprintf(buf, sizeof buf, "%06zx", std::hash<std::string>{}(spool_.root().string()) & 0xffffff);
  tag_ = buf;
}

void SlurmExecutor::check(const nlohmann::json& job) const {
  check_ranks(job, mpi_, options_.binary.string());
}

std::string SlurmExecutor::slurm_name(std::int64_t id) const {
  return "brisance-" + tag_ + "-" + std::to_string(id);
}

std::optional<std::string> SlurmExecutor::queue_state(const std::string& slurm_id) const {
  CommandResult r = run_command({"squeue", "-h", "-j", slurm_id, "-o", "%T"}, options_.command_timeout_s);
  if (r.ok()) return first_line(r.out);
  // A job Slurm has purged: squeue refuses the id.
  if (r.err.find("Invalid job id") != std::string::npos) return std::string();
  return std::nullopt;
}

SlurmExecutor::FinalState SlurmExecutor::final_state(const std::string& slurm_id) const {
  FinalState f;
  // Accounting first (it keeps every job); without slurmdbd sacct says so and fails.
  CommandResult acct = run_command({"sacct", "-n", "-X", "-P", "-j", slurm_id, "-o", "State,ExitCode"},
                                   options_.command_timeout_s);
  if (acct.ok() && !first_line(acct.out).empty()) {
    const std::string line = first_line(acct.out);
    const auto bar = line.find('|');
    f.state = line.substr(0, bar);
    f.state = f.state.substr(0, f.state.find(' '));  // "CANCELLED by 0"
    if (bar != std::string::npos) parse_exit_code(line.substr(bar + 1), f.exit_code, f.signal);
    return f;
  }
  // The controller remembers a finished job for MinJobAge (300 s by default).
  CommandResult ctl = run_command({"scontrol", "show", "job", "-o", slurm_id}, options_.command_timeout_s);
  if (ctl.ok()) {
    std::istringstream words(ctl.out);
    std::string w;
    while (words >> w) {
      if (w.rfind("JobState=", 0) == 0) f.state = w.substr(9);
      if (w.rfind("ExitCode=", 0) == 0) parse_exit_code(w.substr(9), f.exit_code, f.signal);
    }
  }
  return f;
}

std::string SlurmExecutor::find_by_name(const std::string& name) const {
  CommandResult r = run_command({"squeue", "-h", "--name=" + name, "-o", "%i"}, options_.command_timeout_s);
  return r.ok() ? first_line(r.out) : "";
}

std::string SlurmExecutor::submit(const JobRecord& job, const nlohmann::json& spec, int threads,
                                  const ExecutionContext& ctx, std::string& error) const {
  const JobResources res = job_resources(spec);
  SlurmScriptInput in;
  in.job_id = job.id;
  in.job_name = job.name;
  in.slurm_name = slurm_name(job.id);
  in.dir = spool_.job_dir(job.id).string();
  in.out_dir = spool_.run_dir(job.id).string();
  in.binary = options_.binary.string();
  in.ranks = res.ranks;
  in.threads = std::max(1, res.threads(threads));
  in.time_limit_min = res.time_limit_min;
  in.partition = options_.partition;
  in.sbatch_args = options_.sbatch_args;
  in.srun_args = options_.srun_args;
  // A Slurm requeue (preemption, node failure) or a resubmission continues from the checkpoint,
  // on any number of ranks.
  in.run_args.push_back("--resume");
  if (ctx.concurrent_replicas) in.run_args.insert(in.run_args.end(), {"--concurrent-replicas", "on"});
  if (spec.contains("/limits/memory_fraction"_json_pointer))
    in.memory_fraction = spec["limits"]["memory_fraction"].get<double>();
  const auto script = spool_.job_dir(job.id) / "run.sh";
  write_file_atomic(script, slurm_job_script(in));
  spool_.mark_attempt(job.id, job.attempts, "slurm: sbatch " + script.string());
  for (auto t0 = Clock::now();;) {
    CommandResult r = run_command({"sbatch", "--parsable", script.string()}, options_.command_timeout_s);
    if (r.ok()) {
      std::string id = first_line(r.out);
      return id.substr(0, id.find(';'));  // "123;cluster"
    }
    if (!transient(r)) {
      error = "sbatch refused the job: " + trimmed(r.err);
      return "";
    }
    if ((ctx.cancel && ctx.cancel->load()) || (ctx.stop && ctx.stop->load())) {
      error = "sbatch could not reach Slurm: " + trimmed(r.err);
      return "";
    }
    log_line("job " + std::to_string(job.id) + ": sbatch cannot reach Slurm (" + first_line(r.err) +
             "), retrying; " + std::to_string(int(seconds_since(t0))) + " s so far");
    sleep_s(options_.poll_s);
  }
}

ExecutionOutcome SlurmExecutor::run(const JobRecord& job, const ExecutionContext& ctx) {
  using Kind = ExecutionOutcome::Kind;
  const nlohmann::json spec = nlohmann::json::parse(job.spec_json);
  const std::string tag = "job " + std::to_string(job.id) + ": ";
  std::string slurm_id = job.executor_ref.value_or("");
  if (slurm_id.empty()) {
    spool_.prepare(job.id, job.spec_json);
    if (auto done = spool_.finished_result(job.id, job.spec_hash)) {
      log_line(tag + "stored the result its earlier Slurm run left in " + spool_.job_dir(job.id).string());
      return {Kind::succeeded, *done, ""};
    }
    slurm_id = find_by_name(slurm_name(job.id));
    if (!slurm_id.empty()) {
      log_line(tag + "found its Slurm job " + slurm_id + " from an earlier service; following it");
    } else {
      if (ctx.cancel && ctx.cancel->load()) return {Kind::cancelled, nullptr, "cancelled before submission"};
      spool_.forget_result(job.id);
      std::string error;
      slurm_id = submit(job, spec, ctx.threads, ctx, error);
      if (slurm_id.empty()) {
        if (ctx.stop && ctx.stop->load()) return {Kind::requeue, nullptr, error};
        if (ctx.cancel && ctx.cancel->load()) return {Kind::cancelled, nullptr, "cancelled: " + error};
        return {Kind::failed, nullptr, error};
      }
      log_line(tag + "submitted as Slurm job " + slurm_id);
    }
    if (ctx.record_ref) ctx.record_ref(slurm_id);
  }

  RunEnding ending;
  ending.memory_limit_bytes = memory_limit_bytes(spec);
  ending.where = (spool_.job_dir(job.id) / "stderr.txt").string();
  std::string last_state;
  Clock::time_point cancel_at, last_complaint = Clock::now();
  std::uint64_t last_step = ~std::uint64_t{0};
  for (;;) {
    if (ctx.stop && ctx.stop->load())
      return {Kind::detached, nullptr, "Slurm job " + slurm_id + " goes on; the next service follows it"};
    std::optional<std::string> state = queue_state(slurm_id);
    if (!state) {
      if (seconds_since(last_complaint) > 60) {
        log_line(tag + "squeue fails for Slurm job " + slurm_id + "; still trying");
        last_complaint = Clock::now();
      }
    } else {
      if (*state != last_state) {
        log_line(tag + "Slurm job " + slurm_id + " " + (state->empty() ? "has left the queue" : *state));
        last_state = *state;
      }
      if (state->empty() || is_final(*state)) break;
      if (*state == "RUNNING" && ctx.on_progress)
        if (auto p = run_files::read_progress(spool_.run_dir(job.id)); p && p->step != last_step) {
          last_step = p->step;
          ctx.on_progress(*p);
        }
      if (ctx.cancel && ctx.cancel->load() && !ending.cancel_sent) {
        // A running job gets SIGUSR1 (brisance run: cancel, partial result); a pending one is removed.
        if (*state == "PENDING")
          run_command({"scancel", slurm_id}, options_.command_timeout_s);
        else
          run_command({"scancel", "--signal=USR1", "--full", slurm_id}, options_.command_timeout_s);
        ending.cancel_sent = true;
        cancel_at = Clock::now();
        log_line(tag + "cancel: scancel Slurm job " + slurm_id);
      } else if (ending.cancel_sent && !ending.killed_after_timeout &&
                 seconds_since(cancel_at) > options_.kill_after_s) {
        run_command({"scancel", slurm_id}, options_.command_timeout_s);
        ending.killed_after_timeout = true;
      }
    }
    sleep_s(ending.cancel_sent ? std::min(options_.poll_s, 1.0) : options_.poll_s);
  }
  FinalState f = final_state(slurm_id);
  log_line(tag + "Slurm job " + slurm_id + " ended: " + (f.state.empty() ? "state unknown" : f.state) +
           (f.exit_code ? ", exit " + std::to_string(*f.exit_code) : "") +
           (f.signal ? ", signal " + std::to_string(f.signal) : ""));
  ending.slurm_state = f.state;
  ending.exit_code = f.exit_code;
  ending.signal = f.signal;
  ending.stderr_line = spool_.stderr_reason(job.id);
  ending.result = spool_.result(job.id);
  return job_outcome(ending);
}

void SlurmExecutor::cleanup(const JobRecord& job, JobState final_state) {
  if (!options_.keep_spool && final_state != JobState::failed) spool_.remove(job.id);
}

}  // namespace brisance::server
