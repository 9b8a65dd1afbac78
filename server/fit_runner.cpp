#include "server/fit_runner.h"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <new>

#include "engine/common/error.h"
#include "server/api_error.h"
#include "server/json_body.h"

namespace brisance::server {

namespace {

using nlohmann::json;

constexpr std::size_t kMaxAnswerBytes = 64u << 20;

std::size_t address_space_bytes() {
  std::FILE* f = std::fopen("/proc/self/statm", "r");
  if (!f) return 0;
  unsigned long pages = 0;
  if (std::fscanf(f, "%lu", &pages) != 1) pages = 0;
  std::fclose(f);
  return pages * static_cast<std::size_t>(sysconf(_SC_PAGESIZE));
}

void write_all(int fd, const std::string& s) {
  std::size_t off = 0;
  while (off < s.size()) {
    ssize_t n = ::write(fd, s.data() + off, s.size() - off);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return;
    off += static_cast<std::size_t>(n);
  }
}

[[noreturn]] void child_main(int fd, const std::function<json()>& fit, const FitLimits& limits) {
  // Only async-signal-safe calls would be strictly allowed after fork() in a threaded process;
  // the fit is plain single-threaded computation (malloc, which glibc keeps fork-safe) and the
  // child leaves with _exit, running no destructors and flushing no shared stdio.
  rlimit as{};
  as.rlim_cur = as.rlim_max = address_space_bytes() + limits.memory_bytes;
  setrlimit(RLIMIT_AS, &as);
  rlimit cpu{};
  cpu.rlim_cur = cpu.rlim_max = static_cast<rlim_t>(std::ceil(limits.timeout_s)) + 1;
  setrlimit(RLIMIT_CPU, &cpu);
  std::string out;
  try {
    out = dump_json(json{{"ok", fit()}});
  } catch (const ApiError& e) {
    out = dump_json(json{{"api_error",
                          {{"status", e.status()}, {"code", e.code()}, {"pointer", e.pointer()},
                           {"message", e.what()}}}});
  } catch (const InputError& e) {
    out = dump_json(json{{"input_error", {{"pointer", e.pointer()}, {"message", e.what()}}}});
  } catch (const std::bad_alloc&) {
    out = R"({"memory":true})";
  } catch (const std::exception& e) {
    out = dump_json(json{{"error", e.what()}});
  }
  write_all(fd, out);
  ::_exit(0);
}

}  // namespace

json FitRunner::run(const std::function<json()>& fit) {
  int fds[2] = {-1, -1};
  pid_t pid = -1;
  {
    std::lock_guard lock(mutex_);
    if (stopping_) throw ApiError(503, "stopping", "the service is shutting down");
    if (static_cast<int>(children_.size()) >= limits_.max_concurrent) {
      ApiError busy(503, "busy",
                    std::to_string(limits_.max_concurrent) +
                        " fits are running already (--max-fits); retry shortly");
      busy.set_retry_after_s(1);
      throw busy;
    }
    if (::pipe2(fds, O_CLOEXEC) != 0) throw ApiError(500, "internal", "cannot create a pipe");
    pid = ::fork();
    if (pid == 0) {
      ::close(fds[0]);
      child_main(fds[1], fit, limits_);
    }
    if (pid < 0) {
      ::close(fds[0]);
      ::close(fds[1]);
      throw ApiError(503, "busy", "cannot start a fit process now; retry shortly");
    }
    children_.insert(pid);
  }
  ::close(fds[1]);

  std::string answer;
  bool timed_out = false;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(limits_.timeout_s);
  char buf[65536];
  for (;;) {
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
        deadline - std::chrono::steady_clock::now());
    if (left.count() <= 0) {
      timed_out = true;
      break;
    }
    pollfd p{fds[0], POLLIN, 0};
    int r = ::poll(&p, 1, static_cast<int>(std::min<long long>(left.count(), 1000)));
    if (r < 0 && errno == EINTR) continue;
    if (r <= 0) continue;
    ssize_t n = ::read(fds[0], buf, sizeof buf);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) break;
    answer.append(buf, static_cast<std::size_t>(n));
    if (answer.size() > kMaxAnswerBytes) break;
  }
  ::close(fds[0]);
  bool stopped;
  {
    std::lock_guard lock(mutex_);
    children_.erase(pid);  // reaped below: stop() must not signal a recycled pid
    stopped = stopping_;
  }
  ::kill(pid, SIGKILL);  // no-op when it has exited
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }

  auto fmt = [](double s) {
    char b[32];
    std::snprintf(b, sizeof b, "%g", s);
    return std::string(b);
  };
  if (timed_out)
    throw ApiError(422, "fit_too_long",
                   "the fit took longer than this service's limit of " + fmt(limits_.timeout_s) +
                       " s (--fit-timeout); send fewer rows or fix the region windows "
                       "(fine, inter) so that fewer are searched");
  json doc = json::parse(answer, nullptr, false);
  if (doc.is_discarded() || !doc.is_object()) {
    if (stopped) throw ApiError(503, "stopping", "the service is shutting down");
    if (WIFSIGNALED(status) && (WTERMSIG(status) == SIGXCPU || WTERMSIG(status) == SIGKILL))
      throw ApiError(422, "fit_too_long",
                     "the fit used more CPU time than this service allows (--fit-timeout)");
    throw ApiError(500, "fit_crashed",
                   "the fit process ended without an answer (" +
                       (WIFSIGNALED(status) ? "signal " + std::to_string(WTERMSIG(status))
                                            : "exit " + std::to_string(WEXITSTATUS(status))) +
                       ")");
  }
  if (doc.contains("ok")) return std::move(doc["ok"]);
  if (doc.contains("input_error"))
    throw InputError(doc["input_error"].value("pointer", ""), doc["input_error"].value("message", ""));
  if (doc.contains("api_error")) {
    const json& e = doc["api_error"];
    throw ApiError(e.value("status", 500), e.value("code", "internal"), e.value("message", ""),
                   e.value("pointer", ""));
  }
  if (doc.contains("memory"))
    throw ApiError(422, "fit_too_large",
                   "the fit needed more memory than this service allows (" +
                       std::to_string(limits_.memory_bytes >> 20) + " MiB); send fewer rows");
  throw ApiError(500, "internal", doc.value("error", "the fit failed"));
}

void FitRunner::stop() {
  std::lock_guard lock(mutex_);
  stopping_ = true;
  for (pid_t pid : children_) ::kill(pid, SIGKILL);
}

}  // namespace brisance::server
