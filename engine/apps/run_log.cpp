#include "engine/apps/run_log.h"

#include <sys/utsname.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <mutex>
#include <sstream>

#include <spdlog/logger.h>
#include <spdlog/pattern_formatter.h>
#include <spdlog/sinks/base_sink.h>
#include <spdlog/sinks/basic_file_sink.h>

#include "engine/common/utc_time.h"
#include "engine/common/version.h"
#include "engine/io/job_schema.h"

namespace brisance {

namespace {

constexpr const char* kProgressLogger = "progress";

}  // namespace

/// stderr: the progress logger's lines in place on a terminal; other lines on their own line,
/// warnings and errors prefixed. --quiet drops progress and info lines.
class TerminalSink : public spdlog::sinks::base_sink<std::mutex> {
 public:
  explicit TerminalSink(bool quiet) : tty_(::isatty(STDERR_FILENO) == 1), quiet_(quiet) {}

 protected:
  void sink_it_(const spdlog::details::log_msg& msg) override {
    const std::string text(msg.payload.data(), msg.payload.size());
    if (msg.logger_name == kProgressLogger) {
      if (quiet_) return;
      if (tty_) {
        std::fprintf(stderr, "\r%s\033[K", text.c_str());
        drawn_ = true;
      } else {
        std::fprintf(stderr, "%s\n", text.c_str());
      }
      return;
    }
    if (quiet_ && msg.level < spdlog::level::warn) return;
    if (drawn_) std::fputc('\n', stderr);
    drawn_ = false;
    const char* prefix = msg.level == spdlog::level::warn ? "warning: "
                         : msg.level >= spdlog::level::err ? "run failed: " : "";
    std::fprintf(stderr, "%s%s\n", prefix, text.c_str());
  }
  void flush_() override { std::fflush(stderr); }

 public:
  /// Ends an in-place line so later output starts on a fresh line.
  void end_line() {
    std::lock_guard lock(mutex_);
    if (drawn_) std::fputc('\n', stderr);
    drawn_ = false;
  }

 private:
  bool tty_, quiet_;
  bool drawn_ = false;
};

namespace {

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

/// argv as a shell would need it typed again.
std::string quoted_command_line(int argc, char** argv) {
  std::string s = "brisance";
  for (int i = 0; i < argc; ++i) {
    const std::string a = argv[i];
    const bool plain = !a.empty() && a.find_first_not_of("ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz"
                                                         "0123456789_-+=.,/:@%") == std::string::npos;
    s += ' ';
    if (plain) {
      s += a;
      continue;
    }
    s += '\'';
    for (char c : a) s += c == '\'' ? std::string("'\\''") : std::string(1, c);
    s += '\'';
  }
  return s;
}

}  // namespace

std::string progress_text(const Progress& p, int replicas) {
  char line[256];
  std::string replica;
  if (replicas > 1) replica = " replica " + std::to_string(p.replica + 1) + "/" + std::to_string(replicas);
  if (p.stage != "run") {
    std::snprintf(line, sizeof line, "[%5.1f%%]%s building the scene: %s %3.0f%%", 100.0 * p.fraction,
                  replica.c_str(), p.stage.c_str(), 100.0 * p.stage_fraction);
    return line;
  }
  std::snprintf(line, sizeof line,
                "[%5.1f%%]%s t = %.3g / %.3g µs | %.3g µs/s at dt %.2f dt_crit | %.3g particle-steps/s | "
                "%llu broken beams | ETA %s",
                100.0 * p.fraction, replica.c_str(), p.simulated_us, p.t_end_us, p.simulated_us_per_s,
                p.dt_over_dt_crit, p.particle_steps_per_s,
                static_cast<unsigned long long>(p.broken_beams), duration_text(p.eta_s).c_str());
  return line;
}

RunLog::RunLog(const std::filesystem::path& file, bool append, bool quiet, int replicas)
    : replicas_(replicas) {
  std::error_code ec;
  std::filesystem::create_directories(file.parent_path(), ec);
  std::shared_ptr<spdlog::sinks::sink> file_sink;
  try {
    file_sink = std::make_shared<spdlog::sinks::basic_file_sink_mt>(file.string(), !append);
  } catch (const spdlog::spdlog_ex& e) {
    throw InputError(file.string(), std::string("cannot open the run log: ") + e.what());
  }
  file_sink->set_formatter(std::make_unique<spdlog::pattern_formatter>(
      "%Y-%m-%dT%H:%M:%S.%eZ %-7l %v", spdlog::pattern_time_type::utc));
  auto terminal = std::make_shared<TerminalSink>(quiet);
  terminal_ = terminal;
  log_ = std::make_shared<spdlog::logger>("brisance", spdlog::sinks_init_list{terminal, file_sink});
  progress_ = std::make_shared<spdlog::logger>(kProgressLogger, spdlog::sinks_init_list{terminal, file_sink});
  file_ = std::make_shared<spdlog::logger>("file", file_sink);
  // A crash must not lose the log's last lines, and `tail -f log.txt` should see them.
  for (auto* l : {&log_, &progress_, &file_}) (*l)->flush_on(spdlog::level::info);
}

RunLog::~RunLog() { end_line(); }

void RunLog::end_line() {
  if (auto t = terminal_) t->end_line();
}

void RunLog::header(int argc, char** argv, const std::string& command, int threads,
                    const nlohmann::json& job, const std::filesystem::path& out_dir) {
  char host[256] = "?";
  ::gethostname(host, sizeof host - 1);
  utsname u{};
  ::uname(&u);
  const char* wait_policy = std::getenv("OMP_WAIT_POLICY");
  file_->info("brisance {} (git {}) {}", version(), git_commit(), command);
  file_->info("command line: {}", quoted_command_line(argc, argv));
  file_->info("started: {}", utc_timestamp());
  file_->info("host: {} ({} {} {}), pid {}", host, u.sysname, u.release, u.machine, ::getpid());
  file_->info("build: {} {}, flags: {}", compiler(), build_type(), compile_flags());
  file_->info("threads: {} (OpenMP{})", threads,
              wait_policy ? std::string(", OMP_WAIT_POLICY=") + wait_policy : std::string());
  file_->info("job: \"{}\", job_hash {}, seed {}, replicas {}", job.value("name", std::string()),
              job_hash(job), job.value("seed", 0), job.value("replicas", 1));
  file_->info("output: {}", std::filesystem::absolute(out_dir).string());
}

void RunLog::progress(const Progress& p) { progress_->info("{}", progress_text(p, replicas_)); }

void RunLog::event(EventLevel level, const std::string& message) {
  if (level == EventLevel::warning)
    log_->warn("{}", message);
  else
    log_->info("{}", message);
}

void RunLog::error(const std::string& message) { log_->error("{}", message); }

void RunLog::file_only(const std::string& text) {
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) file_->info("{}", line);
}

void RunLog::end(const std::string& status, double wall_s) {
  end_line();
  file_->info("ended: {}, status {}, wall time {:.3g} s", utc_timestamp(), status, wall_s);
}

}  // namespace brisance
