// `brisance run`: read, override and validate a job, refuse a folder that holds an unfinished
// run (or continue it with --resume), then run it in a session (engine/apps/run_session.h).
#include "engine/apps/cmd_run.h"

#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "engine/api/run_files.h"
#include "engine/api/run_job.h"
#include "engine/api/rank_split.h"
#include "engine/apps/cli_args.h"
#include "engine/apps/job_input.h"
#include "engine/apps/mpi_launch.h"
#include "engine/apps/run_session.h"
#include "engine/common/error.h"
#include "engine/io/job_schema.h"
#include "engine/io/json_file.h"
#include "engine/io/result_file.h"

namespace brisance {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

constexpr const char* kRunUsage =
    "usage: brisance run JOB.json [--out DIR] [--threads N] [--set key.path=value ...]\n"
    "                    [--concurrent-replicas on|off] [--resume | --fresh] [--quiet]\n"
    "\n"
    "Runs one simulation described by JOB.json (schemas/job.schema.json; \"-\" reads stdin).\n"
    "\n"
    "  --out DIR           the run's folder (default: runs/<job name>): result.json, log.txt,\n"
    "                      history.csv, progress.json, checkpoint.bin while unfinished, VTK\n"
    "                      snapshots (job output.vtk_*) in DIR/vtk/ with DIR/snapshots.pvd\n"
    "  --threads N         OpenMP threads (default: OpenMP's choice); results do not depend on it\n"
    "  --concurrent-replicas on|off\n"
    "                      on: several replicas left and several threads run as many replicas\n"
    "                      at once as there are threads, a share of the threads each (peak\n"
    "                      memory that many replicas'); off (default): one after another with\n"
    "                      all the threads. Results are the same, only the timings differ; not\n"
    "                      a job field, the job_hash ignores it (docs/speed.md, \"Tasks\")\n"
    "  --set PATH=VALUE    override one job field by its dotted path, repeatable, e.g.\n"
    "                      --set scene.particle_diameter_mm=0.05 --set scene.size_mm.0=2\n"
    "                      (VALUE is JSON when it parses, else a string)\n"
    "  --resume            if DIR holds a checkpoint of this job, continue it (as `brisance\n"
    "                      resume DIR`); if DIR holds this job's finished result, only print it;\n"
    "                      else start the run. For batch scripts that may run more than once.\n"
    "  --fresh             start over even if DIR holds the checkpoint of an unfinished run\n"
    "  --no-snapshots      no VTK snapshots, whatever the job's output asks (a job service)\n"
    "  --quiet, -q         no progress line (warnings and errors still go to stderr)\n"
    "  --help, -h          this text\n"
    "\n"
    "Progress goes to stderr and DIR/log.txt, a summary to stdout. A new run removes the files an\n"
    "earlier run left in DIR. Exit 0 ok, 2 bad job or option (nothing is written), 3 the run\n"
    "failed (the partial result is written, with status \"failed\"), 4 stopped by SIGTERM,\n"
    "SIGUSR2 or Ctrl-C after writing DIR/checkpoint.bin (status \"interrupted\"; `brisance resume DIR`\n"
    "continues it to the same result). A second Ctrl-C kills the run at once. SIGUSR1 cancels\n"
    "the run without a checkpoint (status \"cancelled\", exit 3).\n"
    "\n"
    "Over several processes: mpirun -np R brisance run JOB.json [--threads T] splits the scene\n"
    "into R subdomains (T OpenMP threads each); the result has the same state_hash as on one\n"
    "process. Rank 0 writes the result, the log and the progress; a failure on any rank stops all\n"
    "with its reason (docs/mpi.md). Checkpoints gather the ranks' parts into the one-process\n"
    "checkpoint, which `brisance resume` continues on any number of ranks. mpirun kills the\n"
    "ranks 1 s after forwarding SIGTERM: stop a split run with SIGUSR2 (forwarded, no kill).\n";

struct RunOptions {
  std::string job_path;
  std::string out_dir;
  int threads = 0;
  bool concurrent_replicas = false;
  std::vector<std::string> sets;
  bool quiet = false;
  bool help = false;
  bool resume = false;
  bool fresh = false;
  bool snapshots = true;
  int argc = 0;  ///< the command line, for the run log
  char** argv = nullptr;
};

RunOptions parse_options(int argc, char** argv) {
  RunOptions o;
  o.argc = argc;
  o.argv = argv;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    std::string value;
    if (cli::is_help(arg)) {
      o.help = true;
    } else if (arg == "--quiet" || arg == "-q") {
      o.quiet = true;
    } else if (arg == "--resume") {
      o.resume = true;
    } else if (arg == "--fresh") {
      o.fresh = true;
    } else if (arg == "--no-snapshots") {
      o.snapshots = false;
    } else if (cli::option_value(argc, argv, i, "--out", value)) {
      if (value.empty()) throw InputError("--out", "needs a directory name");
      o.out_dir = value;
    } else if (cli::option_value(argc, argv, i, "--threads", value)) {
      o.threads = static_cast<int>(cli::parse_int("--threads", value, 1, 4096));
    } else if (cli::option_value(argc, argv, i, "--concurrent-replicas", value)) {
      o.concurrent_replicas = cli::parse_on_off("--concurrent-replicas", value);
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
  if (o.resume && o.fresh) throw InputError("--fresh", "contradicts --resume; pass one of them");
  return o;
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

/// One run: on one process (`split` null), or as one rank of several (rank 0 alone reports and
/// writes; the calls into run_job are the same on every rank).
int run_once(const RunOptions& options, RankSplit* split) {
  const bool root = !split || split->rank() == 0;
  const json validated = load_job(options.job_path, options.sets);

  const fs::path out_dir = options.out_dir.empty()
                               ? fs::path("runs") / sanitize_name(validated["name"].get<std::string>())
                               : fs::path(options.out_dir);
  if (root) check_out_dir(out_dir);
  SessionOptions session;
  session.split = split;
  session.out_dir = out_dir;
  session.threads = options.threads;
  session.concurrent_replicas = options.concurrent_replicas;
  session.quiet = options.quiet;
  session.snapshots = options.snapshots;
  session.command = "run";
  session.job = validated;

  std::error_code ec;
  const bool has_checkpoint = fs::exists(out_dir / run_files::kCheckpoint, ec);
  if (has_checkpoint && options.resume) {
    CheckpointContents checkpoint = read_run_checkpoint(out_dir);
    const std::string mine = job_hash(validated), theirs = checkpoint.run.value("job_hash", "");
    if (mine != theirs)
      throw InputError("--resume", (out_dir / run_files::kCheckpoint).string() +
                                       " is the checkpoint of another job (job_hash " + theirs + ", this job " +
                                       mine + "); pass --fresh to start this job over in " + out_dir.string());
    session.command = "run --resume (continuing from the checkpoint)";
    session.append_log = true;
    return run_session(options.argc, options.argv, session, [&](const RunControl& control) {
      return resume_job(std::move(checkpoint), out_dir, control);
    });
  }
  if (has_checkpoint && !options.fresh)
    throw InputError("--out", out_dir.string() + " holds the checkpoint of an unfinished run; continue it with "
                              "`brisance resume " + out_dir.string() +
                              "` (or `run --resume`), or pass --fresh to start over");
  if (options.resume && root)
    if (const auto done = run_files::finished_result(out_dir, job_hash(validated))) {
      std::printf("already finished; nothing to run\n");
      std::fputs(summary_text(*done, out_dir / run_files::kResult).c_str(), stdout);
      return 0;
    }
  return run_session(options.argc, options.argv, session,
                     [&](const RunControl& control) { return run_job(validated, control); });
}


}  // namespace

int cmd_run(int argc, char** argv) {
  const RunOptions options = parse_options(argc, argv);
  if (options.help) {
    std::fputs(kRunUsage, stdout);
    return 0;
  }
  if (launched_by_mpirun())
    return run_as_rank([&](RankSplit* split) { return run_once(options, split); });
  return run_once(options, nullptr);
}

}  // namespace brisance
