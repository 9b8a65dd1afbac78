#pragma once
// `brisance serve` as a child process (for the crash and hostile-client tests): started on an
// OS-assigned loopback port, its port read from the "listening on" line, killed at scope exit.
// BRISANCE_SERVE_BINARY, when set, names another binary to test (e.g. an older build, to
// measure what a fix changed).
#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

extern char** environ;

namespace brisance::server::testing {

class ServerProcess {
 public:
  /// `extra` arguments come after the defaults and override them; `env` entries ("K=V") are
  /// added to the environment.
  ServerProcess(const std::string& db_path, const std::string& log_path,
                std::vector<std::string> extra = {}, std::vector<std::string> env = {})
      : log_path_(log_path) {
    const char* override_binary = std::getenv("BRISANCE_SERVE_BINARY");
    const std::string binary = override_binary && *override_binary ? override_binary : BRISANCE_BINARY;
    std::vector<std::string> args = {binary, "serve", "--db", db_path, "--port", "0",
                                     "--workers", "1", "--grace", "0", "--threads", "1"};
    args.insert(args.end(), extra.begin(), extra.end());
    std::vector<char*> argv;
    for (auto& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    std::vector<std::string> env_strings;
    for (char** e = environ; *e; ++e) env_strings.emplace_back(*e);
    env_strings.insert(env_strings.end(), env.begin(), env.end());
    std::vector<char*> envp;
    for (auto& e : env_strings) envp.push_back(e.data());
    envp.push_back(nullptr);
    posix_spawn_file_actions_t fa;
    posix_spawn_file_actions_init(&fa);
    posix_spawn_file_actions_addopen(&fa, 1, log_path.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
    posix_spawn_file_actions_adddup2(&fa, 1, 2);
    int rc = posix_spawn(&pid_, binary.c_str(), &fa, nullptr, argv.data(), envp.data());
    posix_spawn_file_actions_destroy(&fa);
    if (rc != 0) {
      pid_ = -1;
      return;
    }
    // Wait (bounded) for the line that names the port.
    std::regex listening(R"(listening on http://[^ /]+:(\d+))");
    auto end = std::chrono::steady_clock::now() + std::chrono::seconds(60);
    while (std::chrono::steady_clock::now() < end && port_ == 0 && alive()) {
      std::ifstream in(log_path);
      std::stringstream text;
      text << in.rdbuf();
      std::smatch m;
      std::string s = text.str();
      if (std::regex_search(s, m, listening)) port_ = std::stoi(m[1].str());
      else std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
  }
  ~ServerProcess() {
    if (pid_ > 0 && !reaped_) {
      ::kill(pid_, SIGKILL);
      waitpid(pid_, nullptr, 0);
    }
  }
  ServerProcess(const ServerProcess&) = delete;
  ServerProcess& operator=(const ServerProcess&) = delete;

  int port() const { return port_; }
  /// Everything the process has written to stdout and stderr so far.
  std::string log() const {
    std::ifstream in(log_path_);
    std::stringstream text;
    text << in.rdbuf();
    return text.str();
  }
  /// The exit code once the process has exited (-1 while it runs or when a signal ended it).
  int exit_code() {
    if (alive()) return -1;
    return WIFEXITED(exit_status_) ? WEXITSTATUS(exit_status_) : -1;
  }
  pid_t pid() const { return pid_; }
  bool alive() {
    if (pid_ <= 0 || reaped_) return false;
    int status = 0;
    pid_t r = waitpid(pid_, &status, WNOHANG);
    if (r == pid_) {
      reaped_ = true;
      exit_status_ = status;
      return false;
    }
    return true;
  }
  /// Sends `sig` and waits (bounded) for the exit; returns the wait status, or -1 on timeout.
  int signal_and_wait(int sig, std::chrono::seconds timeout) {
    if (!alive()) return exit_status_;
    ::kill(pid_, sig);
    auto end = std::chrono::steady_clock::now() + timeout;
    while (std::chrono::steady_clock::now() < end) {
      if (!alive()) return exit_status_;
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    return -1;
  }

 private:
  std::string log_path_;
  pid_t pid_ = -1;
  int port_ = 0;
  bool reaped_ = false;
  int exit_status_ = 0;
};

}  // namespace brisance::server::testing
