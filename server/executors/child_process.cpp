#include "server/executors/child_process.h"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstring>
#include <system_error>
#include <thread>

extern char** environ;

namespace brisance::server {

namespace {

using Clock = std::chrono::steady_clock;

/// Everything the child needs, prepared before fork: between fork and exec only
/// async-signal-safe calls are allowed (the service is multi-threaded).
struct PreparedExec {
  std::vector<std::string> args, env_strings;
  std::vector<char*> argv, envp;
  std::string path;  ///< the program, resolved against PATH before fork

  PreparedExec(const std::vector<std::string>& a,
               const std::vector<std::pair<std::string, std::string>>& env)
      : args(a) {
    for (char** e = environ; e && *e; ++e) {
      std::string entry = *e;
      bool overridden = false;
      for (const auto& [k, v] : env)
        if (entry.compare(0, k.size() + 1, k + "=") == 0) overridden = true;
      if (!overridden) env_strings.push_back(std::move(entry));
    }
    for (const auto& [k, v] : env) env_strings.push_back(k + "=" + v);
    for (auto& s : args) argv.push_back(s.data());
    argv.push_back(nullptr);
    for (auto& s : env_strings) envp.push_back(s.data());
    envp.push_back(nullptr);
    path = find_on_path(args.at(0));
    if (path.empty()) path = args.at(0);  // exec fails with ENOENT, reported to the caller
  }
};

/// In the child, after fork: report errno through `report_fd` and exit.
[[noreturn]] void child_fail(int report_fd) {
  int e = errno;
  ssize_t ignored = ::write(report_fd, &e, sizeof e);
  (void)ignored;
  ::_exit(127);
}

/// In the child: the signal mask and SIGPIPE's disposition as a fresh process has them (the
/// service blocks SIGTERM/SIGINT in every thread and ignores SIGPIPE; exec keeps both), and
/// stdin from /dev/null, stdout and stderr to the given descriptors. False on failure.
bool reset_child(int out_fd, int err_fd) {
  sigset_t none;
  sigemptyset(&none);
  ::sigprocmask(SIG_SETMASK, &none, nullptr);
  struct sigaction dfl {};
  dfl.sa_handler = SIG_DFL;
  ::sigaction(SIGPIPE, &dfl, nullptr);
  const int in_fd = ::open("/dev/null", O_RDONLY);
  return in_fd >= 0 && ::dup2(in_fd, 0) >= 0 && ::dup2(out_fd, 1) >= 0 && ::dup2(err_fd, 2) >= 0;
}

/// In the parent: waits for the child's exec; 0 when it ran, else the errno the child reported
/// through the close-on-exec pipe `report_fd` (which this closes).
int exec_errno(int report_fd) {
  int child_errno = 0;
  ssize_t n;
  do {
    n = ::read(report_fd, &child_errno, sizeof child_errno);
  } while (n < 0 && errno == EINTR);
  ::close(report_fd);
  return n > 0 ? (child_errno != 0 ? child_errno : EIO) : 0;
}

/// Closes every descriptor from `first` up, except `except` (async-signal-safe).
void close_from(int first, int except) {
  if (except >= first) {
    if (except > first) ::close_range(static_cast<unsigned>(first), static_cast<unsigned>(except - 1), 0);
    ::close_range(static_cast<unsigned>(except + 1), ~0U, 0);
  } else {
    ::close_range(static_cast<unsigned>(first), ~0U, 0);
  }
}

int open_output(const std::filesystem::path& p) {
  if (p.empty()) return ::open("/dev/null", O_WRONLY);
  return ::open(p.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
}

}  // namespace

std::string find_on_path(const std::string& name) {
  if (name.find('/') != std::string::npos) return name;
  const char* p = std::getenv("PATH");
  const std::string dirs = p ? p : "/usr/local/bin:/usr/bin:/bin";
  std::size_t start = 0;
  while (start <= dirs.size()) {
    std::size_t end = dirs.find(':', start);
    if (end == std::string::npos) end = dirs.size();
    const std::string candidate = dirs.substr(start, end - start) + "/" + name;
    if (::access(candidate.c_str(), X_OK) == 0) return candidate;
    start = end + 1;
  }
  return "";
}

bool ChildExit::exited() const { return WIFEXITED(wait_status); }
int ChildExit::exit_code() const { return WIFEXITED(wait_status) ? WEXITSTATUS(wait_status) : -1; }
int ChildExit::signal() const { return WIFSIGNALED(wait_status) ? WTERMSIG(wait_status) : 0; }

std::string ChildExit::describe() const {
  if (exited()) return "exit status " + std::to_string(exit_code());
  const int s = signal();
  const char* name = ::strsignal(s);
  return "signal " + std::to_string(s) + " (" + (name ? name : "?") + ")";
}

ChildProcess::ChildProcess(const ChildSpec& spec) {
  if (spec.argv.empty()) throw std::invalid_argument("ChildProcess: empty argv");
  PreparedExec exec(spec.argv, spec.env);
  // Opened before fork so open errors are reported here, not as a silent child failure.
  int out_fd = open_output(spec.stdout_path);
  if (out_fd < 0) throw std::system_error(errno, std::generic_category(), spec.stdout_path.string());
  int err_fd = open_output(spec.stderr_path);
  if (err_fd < 0) {
    ::close(out_fd);
    throw std::system_error(errno, std::generic_category(), spec.stderr_path.string());
  }
  int report[2];
  if (::pipe2(report, O_CLOEXEC) != 0) {
    ::close(out_fd);
    ::close(err_fd);
    throw std::system_error(errno, std::generic_category(), "pipe");
  }
  const pid_t parent = ::getpid();
  const pid_t pid = ::fork();
  if (pid == 0) {
    // The child: async-signal-safe calls only until execve.
    ::close(report[0]);
    if (::setpgid(0, 0) != 0) child_fail(report[1]);
    if (spec.die_with_parent) {
      if (::prctl(PR_SET_PDEATHSIG, SIGTERM) != 0) child_fail(report[1]);
      if (::getppid() != parent) ::_exit(128 + SIGTERM);  // the parent died before the prctl
    }
    if (spec.data_limit_bytes > 0) {
      rlimit lim{spec.data_limit_bytes, spec.data_limit_bytes};
      if (::setrlimit(RLIMIT_DATA, &lim) != 0) child_fail(report[1]);
    }
    if (!spec.working_dir.empty() && ::chdir(spec.working_dir.c_str()) != 0) child_fail(report[1]);
    if (!reset_child(out_fd, err_fd)) child_fail(report[1]);
    // Keep descriptor 3 (the lock) and the report pipe; close everything else the service
    // holds (its listening socket, the database lock), or a child outliving the service would
    // keep them.
    int report_fd = report[1];
    if (spec.keep_fd >= 0) {
      if (report_fd == 3) {
        report_fd = ::fcntl(3, F_DUPFD_CLOEXEC, 4);
        if (report_fd < 0) ::_exit(127);
      }
      if (spec.keep_fd != 3 && ::dup2(spec.keep_fd, 3) < 0) child_fail(report_fd);
      int flags = ::fcntl(3, F_GETFD);
      ::fcntl(3, F_SETFD, flags & ~FD_CLOEXEC);
    }
    close_from(spec.keep_fd >= 0 ? 4 : 3, report_fd);
    ::execve(exec.path.c_str(), exec.argv.data(), exec.envp.data());
    child_fail(report_fd);
  }
  const int fork_errno = errno;
  ::close(report[1]);
  ::close(out_fd);
  ::close(err_fd);
  if (pid < 0) {
    ::close(report[0]);
    throw std::system_error(fork_errno, std::generic_category(), "fork");
  }
  pid_ = pid;
  // Also from the parent: a signal sent right after the constructor must reach the group.
  ::setpgid(pid_, pid_);
  if (const int child_errno = exec_errno(report[0])) {
    int status = 0;
    ::waitpid(pid_, &status, 0);
    reaped_ = true;
    throw std::system_error(child_errno, std::generic_category(), "cannot start " + exec.path);
  }
}

ChildProcess::~ChildProcess() {
  if (pid_ > 0 && !reaped_) {
    ::kill(-pid_, SIGKILL);
    int status = 0;
    ::waitpid(pid_, &status, 0);
  }
}

void ChildProcess::signal(int sig) {
  if (pid_ > 0 && !reaped_) ::kill(-pid_, sig);
}

std::optional<ChildExit> ChildProcess::try_wait() {
  if (reaped_) return std::nullopt;
  int status = 0;
  rusage usage{};
  pid_t r = ::wait4(pid_, &status, WNOHANG, &usage);
  if (r != pid_) return std::nullopt;
  reaped_ = true;
  ChildExit e;
  e.wait_status = status;
  e.max_rss_bytes = static_cast<double>(usage.ru_maxrss) * 1024.0;  // Linux: kilobytes
  return e;
}

std::optional<ChildExit> ChildProcess::wait_for(double seconds) {
  const auto end = Clock::now() + std::chrono::duration<double>(seconds);
  for (;;) {
    if (auto e = try_wait()) return e;
    if (reaped_ || Clock::now() >= end) return std::nullopt;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
}

CommandResult run_command(const std::vector<std::string>& argv, double timeout_s,
                          const std::vector<std::pair<std::string, std::string>>& env) {
  CommandResult r;
  int out_pipe[2], err_pipe[2];
  if (::pipe2(out_pipe, O_CLOEXEC) != 0) {
    r.err = std::string("pipe: ") + std::strerror(errno);
    return r;
  }
  if (::pipe2(err_pipe, O_CLOEXEC) != 0) {
    r.err = std::string("pipe: ") + std::strerror(errno);
    ::close(out_pipe[0]);
    ::close(out_pipe[1]);
    return r;
  }
  PreparedExec exec(argv, env);
  int report[2];
  if (::pipe2(report, O_CLOEXEC) != 0) {
    r.err = std::string("pipe: ") + std::strerror(errno);
    for (int fd : {out_pipe[0], out_pipe[1], err_pipe[0], err_pipe[1]}) ::close(fd);
    return r;
  }
  const pid_t pid = ::fork();
  if (pid == 0) {
    if (!reset_child(out_pipe[1], err_pipe[1])) child_fail(report[1]);
    close_from(3, report[1]);
    ::execve(exec.path.c_str(), exec.argv.data(), exec.envp.data());
    child_fail(report[1]);
  }
  ::close(out_pipe[1]);
  ::close(err_pipe[1]);
  ::close(report[1]);
  if (pid < 0) {
    r.err = std::string("fork: ") + std::strerror(errno);
    for (int fd : {out_pipe[0], err_pipe[0], report[0]}) ::close(fd);
    return r;
  }
  const int child_errno = exec_errno(report[0]);
  const bool started = child_errno == 0;

  constexpr std::size_t kCap = 1 << 20;
  const auto end = Clock::now() + std::chrono::duration<double>(timeout_s);
  pollfd fds[2] = {{out_pipe[0], POLLIN, 0}, {err_pipe[0], POLLIN, 0}};
  std::string* sinks[2] = {&r.out, &r.err};
  int open_count = 2;
  bool timed_out = false;
  while (open_count > 0) {
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(end - Clock::now());
    if (left.count() <= 0) {
      timed_out = true;
      break;
    }
    int ready = ::poll(fds, 2, static_cast<int>(left.count()));
    if (ready < 0 && errno == EINTR) continue;
    if (ready <= 0) continue;
    for (int i = 0; i < 2; ++i) {
      if (fds[i].fd < 0 || !(fds[i].revents & (POLLIN | POLLHUP | POLLERR))) continue;
      char buf[4096];
      ssize_t got = ::read(fds[i].fd, buf, sizeof buf);
      if (got > 0) {
        if (sinks[i]->size() < kCap) sinks[i]->append(buf, static_cast<std::size_t>(got));
      } else if (got == 0 || errno != EINTR) {
        ::close(fds[i].fd);
        fds[i].fd = -1;
        --open_count;
      }
    }
  }
  for (auto& f : fds)
    if (f.fd >= 0) ::close(f.fd);
  if (timed_out) ::kill(pid, SIGKILL);
  int status = 0;
  ::waitpid(pid, &status, 0);
  if (!started) {
    r.err = "cannot start " + exec.path + ": " + std::strerror(child_errno);
    r.exit_code = -1;
  } else if (timed_out) {
    r.err += "\n(killed after " + std::to_string(timeout_s) + " s)";
    r.exit_code = -1;
  } else {
    r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  }
  return r;
}

}  // namespace brisance::server
