// `brisance resume DIR`: read and check the checkpoint, then continue the run in a session
// (engine/apps/run_session.h), appending to its log.
#include "engine/apps/cmd_resume.h"

#include <cstdio>
#include <string>

#include "engine/api/run_files.h"
#include "engine/api/run_job.h"
#include "engine/apps/cli_args.h"
#include "engine/apps/mpi_launch.h"
#include "engine/apps/run_session.h"
#include "engine/common/error.h"
#include "engine/io/job_schema.h"

namespace brisance {
namespace {

constexpr const char* kResumeUsage =
    "usage: brisance resume DIR [--threads N] [--concurrent-replicas on|off] [--quiet]\n"
    "\n"
    "Continues the run whose checkpoint is DIR/checkpoint.bin (written by `brisance run --out\n"
    "DIR` every run.checkpoint_every_us / run.checkpoint_every_wall_s, and when SIGTERM or\n"
    "Ctrl-C stopped it) to the result the run would have given without the stop: the same\n"
    "state_hash, energies and history, for any thread count. The job is the one in the\n"
    "checkpoint; the log, history and snapshots continue in DIR. Under mpirun -np R the run\n"
    "continues split over R ranks (any R: a checkpoint does not depend on how the run that\n"
    "wrote it was split), to the same state_hash.\n"
    "\n"
    "  --threads N         OpenMP threads (default: OpenMP's choice)\n"
    "  --concurrent-replicas on|off\n"
    "                      on: several replicas left and several threads run as many replicas\n"
    "                      at once as there are threads, a share of the threads each (peak\n"
    "                      memory that many replicas'); off (default): one after another with\n"
    "                      all the threads. Results are the same, only the timings differ; not\n"
    "                      a job field, the job_hash ignores it (docs/speed.md, \"Tasks\")\n"
    "  --quiet, -q         no progress line (warnings and errors still go to stderr)\n"
    "  --help, -h          this text\n"
    "\n"
    "Exit 0 ok, 2 no usable checkpoint (missing, damaged, written by another checkpoint format;\n"
    "nothing is written), 3 the run failed, 4 stopped again with a new checkpoint.\n";

}  // namespace

int cmd_resume(int argc, char** argv) {
  std::string dir;
  int threads = 0;
  bool concurrent_replicas = false;
  bool quiet = false;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    std::string value;
    if (cli::is_help(arg)) {
      std::fputs(kResumeUsage, stdout);
      return 0;
    } else if (arg == "--quiet" || arg == "-q") {
      quiet = true;
    } else if (cli::option_value(argc, argv, i, "--threads", value)) {
      threads = static_cast<int>(cli::parse_int("--threads", value, 1, 4096));
    } else if (cli::option_value(argc, argv, i, "--concurrent-replicas", value)) {
      concurrent_replicas = cli::parse_on_off("--concurrent-replicas", value);
    } else if (arg.size() > 1 && arg[0] == '-') {
      cli::unknown_option(arg, "resume");
    } else if (dir.empty()) {
      dir = arg;
    } else {
      throw InputError(arg, "a second folder; `brisance resume` takes one DIR");
    }
  }
  if (dir.empty()) throw InputError("DIR", "missing; usage: brisance resume DIR [options]");

  // Under mpirun every rank reads the checkpoint (the folder must be visible to all, as the job
  // file is to `run`) and takes its share; any number of ranks continues the same run.
  const auto once = [&](RankSplit* split) {
    CheckpointContents checkpoint = read_run_checkpoint(dir);
    SessionOptions session;
    session.split = split;
    session.out_dir = dir;
    session.threads = threads;
    session.concurrent_replicas = concurrent_replicas;
    session.quiet = quiet;
    session.append_log = true;
    session.command = "resume";
    session.job = validate_job(checkpoint.run["job"]);
    return run_session(argc, argv, session, [&](const RunControl& control) {
      return resume_job(std::move(checkpoint), dir, control);
    });
  };
  return launched_by_mpirun() ? run_as_rank(once) : once(nullptr);
}

}  // namespace brisance
