#pragma once
// Child processes of the service: a job's `brisance run` (in its own process group, with a
// memory limit, dying with the thread that started it) and the short Slurm commands whose
// output is read back. fork/exec rather than posix_spawn because the child needs a resource
// limit, a parent-death signal and its inherited descriptors closed before exec.
#include <sys/types.h>

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace brisance::server {

struct ChildSpec {
  std::vector<std::string> argv;  ///< argv[0]: a path, or a name looked up in PATH
  std::filesystem::path working_dir;              ///< empty: the service's
  std::filesystem::path stdout_path, stderr_path;  ///< appended to; empty: /dev/null
  std::uint64_t data_limit_bytes = 0;             ///< RLIMIT_DATA; 0: none
  std::vector<std::pair<std::string, std::string>> env;  ///< set in the child's environment
  int keep_fd = -1;  ///< stays open in the child as descriptor 3 (e.g. a lock it must hold)
  /// SIGTERM to the child when the thread that started it ends (the service died). Thread, not
  /// process: start children from threads that outlive them.
  bool die_with_parent = true;
};

struct ChildExit {
  int wait_status = 0;
  double max_rss_bytes = 0;  ///< peak resident memory (getrusage of the reaped child)
  bool exited() const;
  int exit_code() const;  ///< -1 when killed by a signal
  int signal() const;     ///< 0 when it exited
  /// "exit status 3", "signal 9 (Killed)"
  std::string describe() const;
};

class ChildProcess {
 public:
  /// Starts the child; throws std::system_error when fork or exec fails (exec errors are
  /// reported back through a close-on-exec pipe, so a missing binary throws here).
  explicit ChildProcess(const ChildSpec& spec);
  /// A child still running is killed (its process group, SIGKILL) and reaped.
  ~ChildProcess();
  ChildProcess(const ChildProcess&) = delete;
  ChildProcess& operator=(const ChildProcess&) = delete;

  pid_t pid() const { return pid_; }
  /// Sends `sig` to the child's process group (the child and what it started, e.g. MPI ranks).
  void signal(int sig);
  /// Reaps the child if it has ended.
  std::optional<ChildExit> try_wait();
  /// Waits at most `seconds` for the child to end.
  std::optional<ChildExit> wait_for(double seconds);

 private:
  pid_t pid_ = -1;
  bool reaped_ = false;
};

/// `name`'s full path found in PATH, or "" when it is not there (a name with a '/' is kept).
std::string find_on_path(const std::string& name);

/// The outcome of a short command run to completion.
struct CommandResult {
  int exit_code = -1;  ///< -1: killed (timeout) or could not start
  std::string out, err;
  bool ok() const { return exit_code == 0; }
};

/// Runs `argv` (argv[0] looked up in PATH) with `env` added, collects stdout and stderr (each
/// capped at 1 MiB), kills it after `timeout_s`. Never throws for a failing command: a
/// command that cannot start gives exit_code -1 and the reason in `err`.
CommandResult run_command(const std::vector<std::string>& argv, double timeout_s,
                          const std::vector<std::pair<std::string, std::string>>& env = {});

}  // namespace brisance::server
