#include "engine/apps/cmd_serve.h"

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <optional>
#include <string_view>

#include "engine/apps/cli_args.h"
#include "server/auth.h"
#include "server/service_app.h"

namespace brisance {

namespace {
constexpr const char* kHelp = R"(usage: brisance serve --db FILE [options]

The job service: submit jobs with curl, watch them, query stored results (README: "Job service").

  --db FILE            SQLite database (created if missing; WAL mode)
  --host ADDR          address to listen on (default 127.0.0.1: loopback only)
  --port N             TCP port, 0 = any free port (default 8080)
  --workers N          jobs run at the same time (default 1; with --executor slurm:
                       jobs handed to Slurm at a time, default 16; 0 stores jobs
                       without running them, e.g. for benchmarks)
  --threads N          OpenMP threads per job (default 0 = OpenMP default; under
                       Slurm 1); a job's resources.threads_per_rank overrides it
  --concurrent-replicas on|off
                       on: a job's replicas run as many at once as it has threads
                       (`brisance run --help`; peak memory that many replicas', above
                       the memory estimate); off (default): one after another.
                       Results are the same either way
  --executor E         where jobs run (default local):
                         local   each job in its own `brisance run` child process;
                                 a crash or running out of memory
                                 (limits.memory_fraction) fails that job only
                         slurm   each job as an sbatch job; needs --spool on a file
                                 system the compute nodes share
                         thread  inside this process (no isolation)
  --spool DIR          the jobs' working folders, DIR/job-<id>/ (default DB.spool)
  --keep-spool         keep the folders of succeeded and cancelled jobs (a failed
                       job's folder is always kept: its stderr.txt explains it)
  --partition P        slurm: the partition to submit to (default: the cluster's)
  --sbatch-arg ARG     slurm: one more #SBATCH line, repeatable, e.g.
                       --sbatch-arg=--account=rock --sbatch-arg=--qos=short
  --srun-arg ARG       slurm: an srun option for jobs with resources.ranks > 1,
                       repeatable (default --mpi=pmix: Open MPI's ranks need a PMI)
  --poll S             slurm: seconds between squeue checks (default 5)
  --run-binary PATH    the brisance that runs the jobs (default: this one; under
                       Slurm it must be the same path on the compute nodes)
  --max-queue N        queued jobs accepted before POST /v1/jobs answers 503 (default 1000)
  --max-body BYTES     largest request body, counted while it arrives whatever the transfer
                       encoding; larger ones get 413 (default 1048576)
  --max-particles N    refuse jobs whose scene is estimated above N particles (default
                       5000000; 0 = only the job's own limits.max_particles)
  --max-particle-steps N  refuse jobs estimated above N particle-steps (particles × time
                       steps × replicas; default 1e12, about 3 h at 1e8 particle-steps/s;
                       0 = no cap)
  --max-job-memory MIB refuse jobs whose run is estimated above MIB mebibytes (default 0 =
                       80 % of RAM divided by --workers)
  --max-replicas N     refuse jobs with more replicas (default 32)
  --token-file FILE    require 'Authorization: Bearer TOKEN' on every request, TOKEN being
                       the file's first line (or set BRISANCE_TOKEN_FILE, or BRISANCE_TOKEN
                       to the token itself). Browsers log in with any user and the token as
                       password.
  --token T            as --token-file, with the token on the command line (visible to other
                       users until it is parsed; prefer --token-file)
  --allow-no-token     serve on a non-loopback --host without a token (refused otherwise)
  --max-connections N  open client connections; beyond them 503 + Retry-After (default 256)
  --header-timeout S   seconds a client may take to send a request's line and headers
                       (default 10; 408 after)
  --body-timeout S     seconds a client may take to send a request's body (default 30)
  --idle-timeout S     seconds an idle keep-alive connection stays open (default 5)
  --http-threads N     threads running request handlers (default 4); slow or idle clients
                       never occupy them
  --max-fit-rows N     rows a POST /v1/fits table may have (default 5000; 400 beyond)
  --fit-timeout S      wall seconds a fit may run before it is stopped (default 10; 422)
  --max-fits N         fits running at once (default 2; 503 + Retry-After beyond)
  --grace S            on SIGTERM, seconds running jobs get before they are stopped and
                       re-queued (default 10); with --executor local they are asked at
                       once to stop (writing a checkpoint they resume from) and killed
                       after S seconds; Slurm jobs keep running
  --help               this text

Prints "listening on http://HOST:PORT" once ready. A job running when the process died is
re-queued at the next start without spending an attempt (with --executor thread, where the
job may have been the cause, it is failed after 3 such attempts). Slurm jobs keep running
while the service is down; the next start follows them again.
)";
// A count that may be written 1e12 (particle-steps are too many digits to type).
double parse_amount(const char* option, const std::string& text, double lo, double hi) {
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (text.empty() || *end != '\0' || !(v >= lo && v <= hi))
    throw InputError(option, "\"" + text + "\" is not allowed; expected a number from " +
                                 std::to_string(static_cast<long long>(lo)) + " to 1e18, e.g. 1e12");
  return v;
}

// Overwrites the token in the process's argument area, so /proc/PID/cmdline (ps) no longer
// shows it once parsed. `arg` is "--token=T" or, after "--token", "T" itself.
void hide_option_value(char* arg, std::string_view option) {
  std::string_view a(arg);
  char* value = arg;
  if (a.size() > option.size() && a.substr(0, option.size()) == option && a[option.size()] == '=')
    value = arg + option.size() + 1;
  std::memset(value, 'x', std::strlen(value));
}

// The token from, in this order: --token-file, --token, BRISANCE_TOKEN_FILE, BRISANCE_TOKEN.
std::optional<std::string> service_token(const std::optional<std::string>& arg,
                                         const std::optional<std::string>& file) {
  BRISANCE_VERIFY(!(arg && file), "--token", "give either --token or --token-file, not both");
  std::optional<std::string> path = file;
  const char* option = "--token-file";
  if (!path && !arg) {
    if (const char* f = std::getenv("BRISANCE_TOKEN_FILE"); f && *f) {
      path = f;
      option = "BRISANCE_TOKEN_FILE";
    }
  }
  if (path) {
    try {
      std::string token = server::read_token_file(*path);
      if (server::readable_by_others(*path))
        std::fprintf(stderr, "brisance serve: warning: the token file %s is readable by other "
                             "users (chmod 600 it)\n", path->c_str());
      return token;
    } catch (const std::runtime_error& e) {
      throw InputError(option, e.what());
    }
  }
  if (arg) {
    std::fprintf(stderr, "brisance serve: warning: --token puts the token on the command line, "
                         "where other users may see it while the service starts; prefer "
                         "--token-file\n");
    return arg;
  }
  if (const char* t = std::getenv("BRISANCE_TOKEN"); t && *t) return std::string(t);
  return std::nullopt;
}

}  // namespace

int cmd_serve(int argc, char** argv) {
  server::ServeOptions o;
  std::optional<std::string> token_arg, token_file;
  bool have_db = false, have_workers = false, have_threads = false;
  for (int i = 1; i < argc; ++i) {
    std::string v;
    if (cli::is_help(argv[i])) {
      std::fputs(kHelp, stdout);
      return 0;
    } else if (cli::option_value(argc, argv, i, "--db", v)) {
      BRISANCE_VERIFY(!v.empty(), "--db", "needs a file name");
      o.db_path = v;
      have_db = true;
    } else if (cli::option_value(argc, argv, i, "--host", v)) {
      BRISANCE_VERIFY(!v.empty(), "--host", "needs an address, e.g. 127.0.0.1");
      o.host = v;
    } else if (cli::option_value(argc, argv, i, "--port", v)) {
      o.port = static_cast<int>(cli::parse_int("--port", v, 0, 65535));
    } else if (cli::option_value(argc, argv, i, "--workers", v)) {
      o.workers = static_cast<int>(cli::parse_int("--workers", v, 0, 4096));
      have_workers = true;
    } else if (cli::option_value(argc, argv, i, "--threads", v)) {
      o.threads_per_job = static_cast<int>(cli::parse_int("--threads", v, 0, 1024));
      have_threads = true;
    } else if (cli::option_value(argc, argv, i, "--concurrent-replicas", v)) {
      o.concurrent_replicas = cli::parse_on_off("--concurrent-replicas", v);
    } else if (cli::option_value(argc, argv, i, "--executor", v)) {
      BRISANCE_VERIFY(v == "local" || v == "slurm" || v == "thread", "--executor",
                      "'" + v + "' is not one of local, slurm, thread");
      o.executor.kind = v;
    } else if (cli::option_value(argc, argv, i, "--spool", v)) {
      BRISANCE_VERIFY(!v.empty(), "--spool", "needs a folder");
      o.executor.spool = v;
    } else if (std::string_view(argv[i]) == "--keep-spool") {
      o.executor.keep_spool = true;
    } else if (cli::option_value(argc, argv, i, "--partition", v)) {
      BRISANCE_VERIFY(!v.empty(), "--partition", "needs a partition name");
      o.executor.partition = v;
    } else if (cli::option_value(argc, argv, i, "--sbatch-arg", v)) {
      BRISANCE_VERIFY(v.rfind("--", 0) == 0 && v.find('\n') == std::string::npos, "--sbatch-arg",
                      "'" + v + "' must be one sbatch option such as --account=NAME");
      o.executor.sbatch_args.push_back(v);
    } else if (cli::option_value(argc, argv, i, "--srun-arg", v)) {
      BRISANCE_VERIFY(v.rfind("--", 0) == 0 && v.find('\n') == std::string::npos, "--srun-arg",
                      "'" + v + "' must be one srun option such as --mpi=pmi2");
      o.executor.srun_args.push_back(v);
    } else if (cli::option_value(argc, argv, i, "--poll", v)) {
      char* end = nullptr;
      const double s = std::strtod(v.c_str(), &end);
      BRISANCE_VERIFY(!v.empty() && *end == '\0' && s >= 0.1 && s <= 3600, "--poll",
                      "'" + v + "' must be seconds from 0.1 to 3600");
      o.executor.slurm_poll_s = s;
    } else if (cli::option_value(argc, argv, i, "--run-binary", v)) {
      BRISANCE_VERIFY(!v.empty(), "--run-binary", "needs a path");
      o.executor.binary = v;
    } else if (cli::option_value(argc, argv, i, "--max-queue", v)) {
      o.max_queue = cli::parse_int("--max-queue", v, 1, 10'000'000);
    } else if (cli::option_value(argc, argv, i, "--max-body", v)) {
      o.http.max_body_bytes = static_cast<std::size_t>(cli::parse_int("--max-body", v, 1024, 1L << 30));
    } else if (cli::option_value(argc, argv, i, "--max-particles", v)) {
      o.max_particles = static_cast<std::uint64_t>(
          cli::parse_int("--max-particles", v, 0, 4'000'000'000'000'000'000L));
    } else if (cli::option_value(argc, argv, i, "--max-particle-steps", v)) {
      o.max_particle_steps = parse_amount("--max-particle-steps", v, 0, 1e18);
    } else if (cli::option_value(argc, argv, i, "--max-job-memory", v)) {
      o.max_job_memory_bytes =
          static_cast<double>(cli::parse_int("--max-job-memory", v, 0, 1L << 30)) * (1 << 20);
    } else if (cli::option_value(argc, argv, i, "--max-replicas", v)) {
      o.max_replicas = static_cast<int>(cli::parse_int("--max-replicas", v, 1, 100));
    } else if (cli::option_value(argc, argv, i, "--token", v)) {
      BRISANCE_VERIFY(!v.empty(), "--token", "must not be empty");
      token_arg = v;
      hide_option_value(argv[i], "--token");
    } else if (cli::option_value(argc, argv, i, "--token-file", v)) {
      BRISANCE_VERIFY(!v.empty(), "--token-file", "needs a file name");
      token_file = v;
    } else if (std::string_view(argv[i]) == "--allow-no-token") {
      o.allow_public_without_token = true;
    } else if (cli::option_value(argc, argv, i, "--max-connections", v)) {
      o.http.max_connections = static_cast<int>(cli::parse_int("--max-connections", v, 1, 100000));
    } else if (cli::option_value(argc, argv, i, "--header-timeout", v)) {
      o.http.header_timeout_s = static_cast<double>(cli::parse_int("--header-timeout", v, 1, 3600));
    } else if (cli::option_value(argc, argv, i, "--body-timeout", v)) {
      o.http.body_timeout_s = static_cast<double>(cli::parse_int("--body-timeout", v, 1, 86400));
    } else if (cli::option_value(argc, argv, i, "--idle-timeout", v)) {
      o.http.idle_timeout_s = static_cast<double>(cli::parse_int("--idle-timeout", v, 1, 3600));
    } else if (cli::option_value(argc, argv, i, "--http-threads", v)) {
      o.http.handler_threads = static_cast<int>(cli::parse_int("--http-threads", v, 1, 1024));
    } else if (cli::option_value(argc, argv, i, "--max-fit-rows", v)) {
      o.fits.max_rows = static_cast<std::size_t>(cli::parse_int("--max-fit-rows", v, 10, 10'000'000));
    } else if (cli::option_value(argc, argv, i, "--fit-timeout", v)) {
      o.fits.timeout_s = static_cast<double>(cli::parse_int("--fit-timeout", v, 1, 86400));
    } else if (cli::option_value(argc, argv, i, "--max-fits", v)) {
      o.fits.max_concurrent = static_cast<int>(cli::parse_int("--max-fits", v, 1, 64));
    } else if (cli::option_value(argc, argv, i, "--grace", v)) {
      o.shutdown_grace_s = static_cast<double>(cli::parse_int("--grace", v, 0, 86400));
    } else {
      cli::unknown_option(argv[i], "serve");
    }
  }
  BRISANCE_VERIFY(have_db, "--db", "is required: the SQLite file that holds jobs and results");
  o.token = service_token(token_arg, token_file);
  if (o.executor.kind == "slurm") {
    if (!have_workers) o.workers = 16;
    if (!have_threads) o.threads_per_job = 1;
  } else {
    BRISANCE_VERIFY(o.executor.partition.empty() && o.executor.sbatch_args.empty() &&
                        o.executor.srun_args.empty(),
                    "--partition", "--sbatch-arg and --srun-arg apply to --executor slurm only");
  }
  try {
    return server::run_service(o);
  } catch (const InputError&) {
    throw;
  } catch (const server::StoreError& e) {
    throw InputError("--db", e.what());
  } catch (const std::runtime_error& e) {
    // Only start-up failures reach here (address in use, bad host); requests never throw out.
    throw InputError("--port", e.what());
  }
}

}  // namespace brisance
