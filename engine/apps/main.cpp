// brisance: one binary, sub-commands (DESIGN §1, §7). Exit codes: 0 ok, 2 bad input
// (InputError), 3 the run failed (RunError or a failing verification).
#include <cstdio>
#include <exception>
#include <string>
#include <string_view>

#include "engine/apps/cli_args.h"
#include "engine/apps/cmd_pack.h"
#include "engine/apps/cmd_plot.h"
#include "engine/apps/cmd_resume.h"
#include "engine/apps/cmd_run.h"
#include "engine/apps/cmd_schema.h"
#include "engine/apps/cmd_sweep.h"
#include "engine/apps/cmd_verify.h"
#include "engine/common/error.h"

#include "engine/apps/cmd_fit.h"
#include "engine/apps/cmd_serve.h"
#include "engine/common/version.h"

namespace brisance {
namespace {

constexpr const char* kUsage =
    "usage: brisance <command> [options]\n"
    "\n"
    "Beam-lattice DEM (HiDEM model) for blast fracture, with fragment size distribution fits.\n"
    "\n"
    "commands:\n"
    "  run JOB.json [--out DIR] [--threads N] [--set key.path=value ...] [--quiet]\n"
    "                       run one simulation; writes DIR/result.json, log.txt, history.csv\n"
    "  resume DIR [--threads N] [--quiet]\n"
    "                       continue a stopped run from DIR/checkpoint.bin\n"
    "  sweep JOB.json --set key.path=v1,v2,... [--set ...] [--out DIR]\n"
    "                       run a grid of jobs; one folder per point and DIR/summary.csv\n"
    "  pack JOB.json --out FILE\n"
    "                       build the scene once, for scene.packing_file\n"
    "  plot DIR [--format svg|png|both]\n"
    "                       plot a run: n(s) and MPF with the fit, energies, fracture vs time\n"
    "  fit FILE.csv --kind sieve|fragments [--fine LO:HI --inter LO:HI] [--x-min MM] [--json]\n"
    "                       fit a fragment size distribution\n"
    "  verify [--json] [--slow] [--only NAME]\n"
    "                       the physics verification table, pass/fail per case\n"
    "  schema [job|result] [--markdown]\n"
    "                       the JSON schemas; --markdown: the job reference\n"
    "  serve --db FILE [--host 127.0.0.1] [--port 8080] [--workers N]\n"
    "                       the job service (HTTP)\n"
    "\n"
    "  brisance <command> --help    options of one command\n"
    "  brisance --version           version and git commit\n"
    "\n"
    "exit codes: 0 ok, 2 bad input (the message names the field), 3 the run failed,\n"
    "            4 the run was stopped (SIGTERM, Ctrl-C) after writing a checkpoint\n";

int dispatch(int argc, char** argv) {
  if (argc < 2) {
    std::fputs(kUsage, stderr);
    return 2;
  }
  const std::string_view command = argv[1];
  if (cli::is_help(command) || command == "help") {
    std::fputs(kUsage, stdout);
    return 0;
  }
  if (command == "--version" || command == "version") {
    // "MPI" only in a build that splits runs over ranks: the job service checks for it.
    std::printf("brisance %s (git %s%s)\n", version(), git_commit(), BRISANCE_MPI ? ", MPI" : "");
    return 0;
  }
  // Sub-commands see argv[0] = their own name.
  if (command == "run") return cmd_run(argc - 1, argv + 1);
  if (command == "resume") return cmd_resume(argc - 1, argv + 1);
  if (command == "sweep") return cmd_sweep(argc - 1, argv + 1);
  if (command == "pack") return cmd_pack(argc - 1, argv + 1);
  if (command == "plot") return cmd_plot(argc - 1, argv + 1);
  if (command == "schema") return cmd_schema(argc - 1, argv + 1);
  if (command == "fit") return cmd_fit(argc - 1, argv + 1);
  if (command == "verify") return cmd_verify(argc - 1, argv + 1);
  if (command == "serve") return cmd_serve(argc - 1, argv + 1);
  std::fprintf(stderr, "error: unknown command \"%s\"\n\n", argv[1]);
  std::fputs(kUsage, stderr);
  return 2;
}

}  // namespace
}  // namespace brisance

int main(int argc, char** argv) {
  try {
    return brisance::dispatch(argc, argv);
  } catch (const brisance::InputError& e) {
    std::fprintf(stderr, "error: %s: %s\n", e.pointer().c_str(), e.what());
    return 2;
  } catch (const brisance::RunError& e) {
    std::fprintf(stderr, "run failed: %s\n", e.what());
    return 3;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "internal error: %s\n", e.what());
    return 3;
  }
}
