#include "engine/apps/cmd_serve.h"

#include <cstdint>
#include <cstdio>
#include <cstdlib>

#include "engine/apps/cli_args.h"
#include "server/service_app.h"

namespace brisance {

namespace {
constexpr const char* kHelp = R"(usage: brisance serve --db FILE [options]

The job service: submit jobs with curl, watch them, query stored results (README: "Job service").

  --db FILE            SQLite database (created if missing; WAL mode)
  --host ADDR          address to listen on (default 127.0.0.1: loopback only)
  --port N             TCP port, 0 = any free port (default 8080)
  --workers N          simulations run at the same time (default 1; 0 stores jobs
                       without running them, e.g. for benchmarks)
  --threads N          OpenMP threads per simulation (default 0 = OpenMP default)
  --max-queue N        queued jobs accepted before POST /v1/jobs answers 503 (default 1000)
  --max-body BYTES     largest request body; larger ones get 413 (default 1048576)
  --max-particles N    refuse jobs whose scene is estimated above N particles (default
                       5000000; 0 = only the job's own limits.max_particles)
  --token T            require 'Authorization: Bearer T' on every request
                       (or set BRISANCE_TOKEN in the environment)
  --http-threads N     threads answering HTTP requests (default 8)
  --grace S            on SIGTERM, seconds running jobs may take to finish before they are
                       stopped and re-queued (default 10)
  --help               this text

Prints "listening on http://HOST:PORT" once ready. A job running when the process died is
re-queued at the next start (after 3 interrupted attempts it is marked failed).
)";
}  // namespace

int cmd_serve(int argc, char** argv) {
  server::ServeOptions o;
  if (const char* t = std::getenv("BRISANCE_TOKEN"); t && *t) o.token = t;
  bool have_db = false;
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
      o.workers = static_cast<int>(cli::parse_int("--workers", v, 0, 256));
    } else if (cli::option_value(argc, argv, i, "--threads", v)) {
      o.threads_per_job = static_cast<int>(cli::parse_int("--threads", v, 0, 1024));
    } else if (cli::option_value(argc, argv, i, "--max-queue", v)) {
      o.max_queue = cli::parse_int("--max-queue", v, 1, 10'000'000);
    } else if (cli::option_value(argc, argv, i, "--max-body", v)) {
      o.max_body_bytes = static_cast<std::size_t>(cli::parse_int("--max-body", v, 1024, 1L << 30));
    } else if (cli::option_value(argc, argv, i, "--max-particles", v)) {
      o.max_particles = static_cast<std::uint64_t>(
          cli::parse_int("--max-particles", v, 0, 4'000'000'000'000'000'000L));
    } else if (cli::option_value(argc, argv, i, "--token", v)) {
      BRISANCE_VERIFY(!v.empty(), "--token", "must not be empty");
      o.token = v;
    } else if (cli::option_value(argc, argv, i, "--http-threads", v)) {
      o.http_threads = static_cast<int>(cli::parse_int("--http-threads", v, 1, 1024));
    } else if (cli::option_value(argc, argv, i, "--grace", v)) {
      o.shutdown_grace_s = static_cast<double>(cli::parse_int("--grace", v, 0, 86400));
    } else {
      cli::unknown_option(argv[i], "serve");
    }
  }
  BRISANCE_VERIFY(have_db, "--db", "is required: the SQLite file that holds jobs and results");
  try {
    return server::run_service(o);
  } catch (const server::StoreError& e) {
    throw InputError("--db", e.what());
  } catch (const std::runtime_error& e) {
    // Only start-up failures reach here (address in use, bad host); requests never throw out.
    throw InputError("--port", e.what());
  }
}

}  // namespace brisance
