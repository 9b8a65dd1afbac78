// `brisance run`: read, override and validate a job, run it with a progress line, write the
// result atomically and print a summary.
#include "engine/apps/cmd_run.h"

#include <unistd.h>

#include <atomic>
#include <cmath>
#include <csignal>
#include <cstdlib>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <iterator>
#include <string>
#include <vector>

#include "engine/api/run_job.h"
#include "engine/api/rank_split.h"
#include "engine/apps/cli_args.h"
#include "engine/common/error.h"
#include "engine/io/job_schema.h"
#include "engine/io/json_file.h"
#include "engine/io/overrides.h"
#include "engine/io/result_file.h"
#if BRISANCE_MPI
#include "engine/parallel/comm.h"
#include "engine/parallel/mpi_run.h"
#endif

namespace brisance {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

constexpr const char* kRunUsage =
    "usage: brisance run JOB.json [--out DIR] [--threads N] [--set key.path=value ...] [--quiet]\n"
    "\n"
    "Runs one simulation described by JOB.json (schemas/job.schema.json; \"-\" reads stdin).\n"
    "\n"
    "  --out DIR           where result.json is written (default: runs/<job name>), and\n"
    "                      VTK snapshots (job output.vtk_*): DIR/vtk/, DIR/snapshots.pvd\n"
    "  --threads N         OpenMP threads (default: OpenMP's choice)\n"
    "  --set PATH=VALUE    override one job field by its dotted path, repeatable, e.g.\n"
    "                      --set scene.particle_diameter_mm=0.05 --set scene.size_mm.0=2\n"
    "                      (VALUE is JSON when it parses, else a string)\n"
    "  --quiet, -q         no progress line\n"
    "  --help, -h          this text\n"
    "\n"
    "Progress goes to stderr, a summary to stdout. Exit 0 ok, 2 bad job or option (nothing is\n"
    "written), 3 the run failed (the partial result is written, with status \"failed\").\n"
    "Ctrl-C stops the run cleanly; a second Ctrl-C kills it.\n"
    "\n"
    "Over several processes: mpirun -np R brisance run JOB.json [--threads T] splits the scene\n"
    "into R subdomains (T OpenMP threads each); the result has the same state_hash as on one\n"
    "process. Rank 0 writes the result and the progress; a failure on any rank stops all with\n"
    "its reason (docs/mpi.md).\n";

struct RunOptions {
  std::string job_path;
  std::string out_dir;
  int threads = 0;
  std::vector<std::string> sets;
  bool quiet = false;
  bool help = false;
};

RunOptions parse_options(int argc, char** argv) {
  RunOptions o;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    std::string value;
    if (cli::is_help(arg)) {
      o.help = true;
    } else if (arg == "--quiet" || arg == "-q") {
      o.quiet = true;
    } else if (cli::option_value(argc, argv, i, "--out", value)) {
      if (value.empty()) throw InputError("--out", "needs a directory name");
      o.out_dir = value;
    } else if (cli::option_value(argc, argv, i, "--threads", value)) {
      o.threads = static_cast<int>(cli::parse_int("--threads", value, 1, 4096));
    } else if (cli::option_value(argc, argv, i, "--set", value)) {
      o.sets.push_back(value);
    } else if (arg.size() > 1 && arg[0] == '-') {
      cli::unknown_option(arg, "run");
    } else if (o.job_path.empty()) {
      o.job_path = arg;
    } else {
      throw InputError(arg, "a second job file; `brisance run` takes one JOB.json");
    }
  }
  if (!o.help && o.job_path.empty()) throw InputError("JOB.json", "missing; usage: brisance run JOB.json [options]");
  return o;
}

json read_job(const std::string& path) {
  if (path == "-") {
    std::string text((std::istreambuf_iterator<char>(std::cin)), std::istreambuf_iterator<char>());
    return parse_json_text(text, "<stdin>");
  }
  return read_json_file(path);
}

/// Refuses an output location that cannot be created, before the run rather than after it.
/// Creates nothing.
void check_out_dir(const fs::path& dir) {
  std::error_code ec;
  if (fs::exists(dir, ec) && !fs::is_directory(dir, ec))
    throw InputError("--out", dir.string() + " exists and is not a directory");
  fs::path probe = fs::absolute(dir, ec);
  while (!probe.empty() && !fs::exists(probe, ec) && probe != probe.parent_path()) probe = probe.parent_path();
  if (!fs::is_directory(probe, ec))
    throw InputError("--out", "cannot create " + dir.string() + ": " + probe.string() + " is not a directory");
  if (::access(probe.c_str(), W_OK | X_OK) != 0)
    throw InputError("--out", "cannot create " + dir.string() + ": " + probe.string() + " is not writable");
}

std::atomic<bool> g_cancel{false};

extern "C" void on_sigint(int) {
  g_cancel.store(true);
  // A second Ctrl-C is not caught: it kills the process.
  std::signal(SIGINT, SIG_DFL);
}

/// Restores the previous SIGINT disposition when the run ends.
class SigintGuard {
 public:
  SigintGuard() : previous_(std::signal(SIGINT, on_sigint)) {}
  ~SigintGuard() { std::signal(SIGINT, previous_); }
  SigintGuard(const SigintGuard&) = delete;
  SigintGuard& operator=(const SigintGuard&) = delete;

 private:
  void (*previous_)(int);
};

std::string duration_text(double s) {
  char buf[32];
  if (!std::isfinite(s) || s < 0) return "?";
  if (s < 90)
    std::snprintf(buf, sizeof buf, "%.0f s", s);
  else if (s < 5400)
    std::snprintf(buf, sizeof buf, "%.0f min", s / 60);
  else
    std::snprintf(buf, sizeof buf, "%.1f h", s / 3600);
  return buf;
}

/// One progress line on stderr: rewritten in place on a terminal, one line per update otherwise
/// (so logs stay readable).
class ProgressLine {
 public:
  ProgressLine(int replicas) : tty_(::isatty(STDERR_FILENO) == 1), replicas_(replicas) {}

  void update(const Progress& p) {
    char line[256];
    std::string replica;
    if (replicas_ > 1) replica = " replica " + std::to_string(p.replica + 1) + "/" + std::to_string(replicas_);
    std::snprintf(line, sizeof line, "[%5.1f%%]%s t = %.3g / %.3g µs | %.3g particle-steps/s | %llu broken beams | ETA %s",
                  100.0 * p.fraction, replica.c_str(), p.simulated_us, p.t_end_us, p.particle_steps_per_s,
                  static_cast<unsigned long long>(p.broken_beams), duration_text(p.eta_s).c_str());
    if (tty_) {
      std::fprintf(stderr, "\r%s\033[K", line);
      drawn_ = true;
    } else {
      std::fprintf(stderr, "%s\n", line);
    }
    std::fflush(stderr);
  }

  /// Ends an in-place line so later output starts on a fresh line.
  void finish() {
    if (drawn_) std::fputc('\n', stderr);
    drawn_ = false;
  }

 private:
  bool tty_;
  int replicas_;
  bool drawn_ = false;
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

void print_summary(const json& result, const fs::path& written) {
  std::printf("result     %s\n", written.c_str());
  std::printf("status     %s\n", result.value("status", std::string("?")).c_str());
  std::printf("particles  %s   beams %s   (%s beams/particle)\n", number_text(result, "/scene/particles").c_str(),
              number_text(result, "/scene/beams").c_str(), number_text(result, "/scene/beams_per_particle", "%.3g").c_str());
  std::printf("steps      %s   dt %s s\n", number_text(result, "/timing/steps").c_str(),
              number_text(result, "/dt_s", "%.3g").c_str());
  std::printf("fragments  %s   largest %s of the mass\n", number_text(result, "/fragments/count").c_str(),
              number_text(result, "/fragments/largest_mass_fraction", "%.3g").c_str());
  if (const json* fit = at(result, "/fit"); fit && fit->is_object()) {
    if (fit->contains("alpha") && (*fit)["alpha"].is_number())
      std::printf("fit        %s: alpha = %s +- %s\n", fit->value("selected", std::string("?")).c_str(),
                  number_text(*fit, "/alpha").c_str(), number_text(*fit, "/alpha_err", "%.2g").c_str());
    else
      std::printf("fit        %s: %s\n", fit->value("status", std::string("not done")).c_str(),
                  fit->value("reason", std::string("")).c_str());
  }
  std::printf("energy     balance error %s\n", number_text(result, "/energy/balance_error", "%.3g").c_str());
  std::printf("wall time  %s s   (%s particle-steps/s)\n", number_text(result, "/timing/wall_s", "%.3g").c_str(),
              number_text(result, "/timing/particle_steps_per_s", "%.3g").c_str());
}

/// True when mpirun (Open MPI, or another PMI launcher) started this process.
bool launched_by_mpirun() {
  for (const char* v : {"OMPI_COMM_WORLD_SIZE", "PMIX_RANK", "PMI_RANK", "PMI_SIZE"})
    if (std::getenv(v)) return true;
  return false;
}

/// One run: on one process (`split` null), or as one rank of several (rank 0 alone reports and
/// writes; the calls into run_job are the same on every rank).
int run_once(const RunOptions& options, RankSplit* split) {
  const bool root = !split || split->rank() == 0;
  json job = read_job(options.job_path);
  if (!job.is_object()) throw InputError("/", "a job must be a JSON object ({...})");
  for (const auto& assignment : options.sets) apply_override(job, assignment);
  const json validated = validate_job(job);

  const fs::path out_dir = options.out_dir.empty()
                               ? fs::path("runs") / sanitize_name(validated["name"].get<std::string>())
                               : fs::path(options.out_dir);
  if (root) check_out_dir(out_dir);

  ProgressLine progress(validated.value("replicas", 1));
  RunControl control;
  control.threads = options.threads;
  control.progress_interval_s = validated["run"]["progress_interval_s"].get<double>();
  control.cancel = &g_cancel;
  control.ranks = split;
  if (root) control.output_dir = out_dir.string();  // VTK snapshots, when the job asks for them
  if (!options.quiet && root)
    control.on_progress = [&progress](const Progress& p) { progress.update(p); };

  g_cancel.store(false);
  SigintGuard sigint;
  json result;
  try {
    result = run_job(validated, control);
  } catch (const RunFailure& failure) {
    progress.finish();
    if (!root) return 3;  // every rank ends the same way; rank 0 writes and tells
    json partial = failure.result();
    if (!partial.is_object()) partial = json::object();
    if (!partial.contains("status")) partial["status"] = "failed";
    if (!partial.contains("error") || partial["error"].is_null()) partial["error"] = failure.what();
    if (!partial.contains("job")) partial["job"] = validated;
    const fs::path written = write_result(out_dir, partial);
    std::fprintf(stderr, "run %s: %s\npartial result: %s\n", g_cancel.load() ? "cancelled" : "failed",
                 failure.what(), written.c_str());
    return 3;
  }
  progress.finish();
  if (!root) return 0;

  const fs::path written = write_result(out_dir, result);
  if (!options.quiet) {
    // A result that breaks its own schema is a bug worth seeing, not a reason to lose the run.
    for (const auto& problem : validate_result(result))
      std::fprintf(stderr, "warning: result.json does not match the result schema: %s\n", problem.c_str());
  }
  print_summary(result, written);
  return 0;
}

#if BRISANCE_MPI
/// One rank of `mpirun -np R brisance run`. A failure that not every rank meets (a rank out of
/// memory, a message that failed) would leave the others waiting forever: the failing rank tells
/// rank 0 (which is then told at its next wait), rank 0 writes what it can and ends every rank.
int run_as_rank(const RunOptions& options) {
  parallel::MpiSession session;
  parallel::Comm comm;
  if (comm.size() == 1) return run_once(options, nullptr);
  parallel::MpiRankSplit split(comm);
  int code = 3;
  std::string reason;
  try {
    return run_once(options, &split);
  } catch (const parallel::RankFailure& e) {
    reason = e.what();
  } catch (const InputError& e) {
    code = 2;
    reason = e.pointer() + ": " + e.what();
  } catch (const std::exception& e) {
    reason = e.what();
  }
  if (comm.rank() != 0) {
    comm.report_failure(reason);
    // Rank 0 ends the job; should it be unable to, this rank does after a grace period.
    for (int waited_s = 0; waited_s < 60; ++waited_s) ::sleep(1);
    comm.abort(code);
  }
  std::fprintf(stderr, "%s: %s\n", code == 2 ? "error" : "run failed", reason.c_str());
  comm.abort(code);
}
#endif

}  // namespace

int cmd_run(int argc, char** argv) {
  const RunOptions options = parse_options(argc, argv);
  if (options.help) {
    std::fputs(kRunUsage, stdout);
    return 0;
  }
  if (launched_by_mpirun()) {
#if BRISANCE_MPI
    return run_as_rank(options);
#else
    throw InputError("mpirun", "this brisance was built without MPI (-DBRISANCE_MPI=OFF): mpirun "
                               "would start independent copies of the same run; rebuild with "
                               "Open MPI (libopenmpi-dev) found, or run without mpirun");
#endif
  }
  return run_once(options, nullptr);
}

}  // namespace brisance
