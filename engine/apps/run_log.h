#pragma once
// The log of `brisance run` and `brisance resume`, through spdlog, to two places:
//   stderr       the progress line (rewritten in place on a terminal, one line per report
//                otherwise), events and warnings; --quiet keeps only warnings and errors
//   DIR/log.txt  everything, each line stamped with its UTC time: the header (command line,
//                host, build, threads, version), every progress line, every event, the
//                summary and the end (status, wall time). A resumed run appends to it.
#include <filesystem>
#include <memory>
#include <string>

#include "engine/api/run_job.h"

namespace spdlog {
class logger;
}

namespace brisance {

class TerminalSink;

class RunLog {
 public:
  RunLog(const std::filesystem::path& file, bool append, bool quiet, int replicas);
  ~RunLog();
  RunLog(const RunLog&) = delete;
  RunLog& operator=(const RunLog&) = delete;

  /// What ran, where and with which build.
  void header(int argc, char** argv, const std::string& command, int threads,
              const nlohmann::json& job, const std::filesystem::path& out_dir);
  void progress(const Progress& p);
  void event(EventLevel level, const std::string& message);
  void error(const std::string& message);
  /// Into the file only (the summary, already printed on stdout).
  void file_only(const std::string& text);
  void end(const std::string& status, double wall_s);
  /// Ends the in-place progress line on a terminal (before printing on stdout).
  void end_line();

 private:
  std::shared_ptr<spdlog::logger> log_, progress_, file_;
  std::shared_ptr<TerminalSink> terminal_;
  int replicas_;
};

/// Text of one progress report: "[ 12.3%] t = 1.23 / 10 µs | … | ETA 5 s".
std::string progress_text(const Progress& p, int replicas);

}  // namespace brisance
