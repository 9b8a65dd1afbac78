#pragma once
// A one-node Slurm cluster for the tests: munged, slurmctld and slurmd started on this machine
// from a configuration generated in a temporary folder (own ports, own munge socket and key, so
// several can run side by side), stopped and removed at scope exit. Needs root and the
// slurm-wlm and munge packages (deploy/install-deps.sh --with-slurm); without them available()
// says why and the tests skip.
#include <netinet/in.h>
#include <signal.h>
#include <sys/socket.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "server/executors/child_process.h"

namespace brisance::server::testing {

class SlurmCluster {
 public:
  /// Empty when a cluster can be started here; else the reason it cannot.
  static std::string unavailable() {
    if (::geteuid() != 0) return "the one-node Slurm cluster needs root (slurmd runs jobs as their user)";
    for (const char* tool : {"munged", "slurmctld", "slurmd", "sbatch", "squeue", "scontrol", "scancel"}) {
      CommandResult r = run_command({"sh", "-c", std::string("command -v ") + tool}, 10);
      if (!r.ok())
        return std::string(tool) + " is not installed (deploy/install-deps.sh --with-slurm: slurm-wlm, munge)";
    }
    return "";
  }

  SlurmCluster() {
    std::random_device rd;
    dir_ = std::filesystem::temp_directory_path() / ("brisance_slurm_" + std::to_string(rd()));
    std::filesystem::create_directories(dir_ / "munge");
    for (const char* sub : {"state", "slurmd", "log"}) std::filesystem::create_directories(dir_ / sub);
    std::filesystem::permissions(dir_ / "munge", std::filesystem::perms::owner_all |
                                                     std::filesystem::perms::group_exec |
                                                     std::filesystem::perms::others_exec);
    {
      std::ofstream key(dir_ / "munge" / "munge.key", std::ios::binary);
      for (int i = 0; i < 1024; ++i) key.put(static_cast<char>(rd() & 0xff));
    }
    std::filesystem::permissions(dir_ / "munge" / "munge.key", std::filesystem::perms::owner_read);
    write_config();
    ::setenv("SLURM_CONF", conf().c_str(), 1);

    const std::string m = (dir_ / "munge").string();
    log_ += step({"munged", "--socket=" + m + "/munge.sock", "--key-file=" + m + "/munge.key",
                  "--pid-file=" + m + "/munged.pid", "--seed-file=" + m + "/seed",
                  "--log-file=" + (dir_ / "log" / "munged.log").string()});
    log_ += step({"slurmctld", "-i", "-f", conf()});
    log_ += step({"slurmd", "-f", conf(), "-N", node_});
    const auto end = std::chrono::steady_clock::now() + std::chrono::seconds(60);
    while (std::chrono::steady_clock::now() < end) {
      CommandResult r = run_command({"sinfo", "-h", "-o", "%T"}, 10);
      if (r.ok() && (r.out.rfind("idle", 0) == 0 || r.out.rfind("mixed", 0) == 0)) {
        ready_ = true;
        break;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(200));
    }
  }

  ~SlurmCluster() {
    // Jobs first, then the daemons (slurmd, slurmctld, munged), each by its pid file.
    run_command({"scancel", "--full", "--user=root"}, 10);
    for (const char* pid_file : {"slurmd.pid", "slurmctld.pid", "munge/munged.pid"}) stop_daemon(dir_ / pid_file);
    ::unsetenv("SLURM_CONF");
    std::error_code ec;
    std::filesystem::remove_all(dir_, ec);
  }
  SlurmCluster(const SlurmCluster&) = delete;
  SlurmCluster& operator=(const SlurmCluster&) = delete;

  bool ready() const { return ready_; }
  std::string conf() const { return (dir_ / "slurm.conf").string(); }
  const std::filesystem::path& dir() const { return dir_; }
  /// What starting the daemons printed, and their logs: for a failing test's message.
  std::string diagnostics() const {
    std::string out = log_;
    for (const char* f : {"log/slurmctld.log", "log/slurmd.log", "log/munged.log"}) {
      std::ifstream in(dir_ / f);
      std::stringstream s;
      s << in.rdbuf();
      std::string text = s.str();
      out += "\n== " + std::string(f) + " (tail)\n" + text.substr(text.size() > 3000 ? text.size() - 3000 : 0);
    }
    return out;
  }

  /// `scontrol show job -o ID`'s JobState and ExitCode, e.g. "COMPLETED 0:0".
  static std::string job_state(const std::string& id) {
    CommandResult r = run_command({"scontrol", "show", "job", "-o", id}, 30);
    std::istringstream words(r.out);
    std::string w, state, code;
    while (words >> w) {
      if (w.rfind("JobState=", 0) == 0) state = w.substr(9);
      if (w.rfind("ExitCode=", 0) == 0) code = w.substr(9);
    }
    return state + " " + code;
  }
  /// squeue's state of job `id` ("" once it has left the queue).
  static std::string queue_state(const std::string& id) {
    CommandResult r = run_command({"squeue", "-h", "-j", id, "-o", "%T"}, 30);
    std::string s = r.out;
    while (!s.empty() && (s.back() == '\n' || s.back() == ' ')) s.pop_back();
    return s;
  }

 private:
  static int free_port() {
    int fd = ::socket(AF_INET, SOCK_STREAM, 0);
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    socklen_t len = sizeof a;
    ::bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof a);
    ::getsockname(fd, reinterpret_cast<sockaddr*>(&a), &len);
    int port = ntohs(a.sin_port);
    ::close(fd);
    return port;
  }

  void write_config() {
    char host[256] = {};
    ::gethostname(host, sizeof host - 1);
    node_ = host;
    node_ = node_.substr(0, node_.find('.'));
    const long cpus = std::max(1L, ::sysconf(_SC_NPROCESSORS_ONLN));
    const long long mem_mb = std::max(1LL, static_cast<long long>(::sysconf(_SC_PHYS_PAGES)) *
                                               ::sysconf(_SC_PAGE_SIZE) / (1 << 20) * 9 / 10);
    const std::string d = dir_.string();
    std::ofstream c(conf());
    c << "ClusterName=brisancetest\n"
      << "SlurmctldHost=" << node_ << "(127.0.0.1)\n"
      << "SlurmctldPort=" << free_port() << "\nSlurmdPort=" << free_port() << "\n"
      << "SlurmUser=root\nSlurmdUser=root\n"
      << "AuthType=auth/munge\nCredType=cred/munge\nAuthInfo=socket=" << d << "/munge/munge.sock\n"
      << "StateSaveLocation=" << d << "/state\nSlurmdSpoolDir=" << d << "/slurmd\n"
      << "SlurmctldPidFile=" << d << "/slurmctld.pid\nSlurmdPidFile=" << d << "/slurmd.pid\n"
      << "SlurmctldLogFile=" << d << "/log/slurmctld.log\nSlurmdLogFile=" << d << "/log/slurmd.log\n"
      << "ProctrackType=proctrack/linuxproc\nTaskPlugin=task/none\n"
      << "JobAcctGatherType=jobacct_gather/none\nAccountingStorageType=accounting_storage/none\n"
      << "JobCompType=jobcomp/filetxt\nJobCompLoc=" << d << "/log/jobcomp.txt\n"
      << "MpiDefault=none\nSelectType=select/cons_tres\nSelectTypeParameters=CR_Core\n"
      << "SchedulerType=sched/backfill\nReturnToService=2\nMinJobAge=600\nKillWait=5\n"
      << "SlurmctldTimeout=30\nSlurmdTimeout=30\nInactiveLimit=0\n"
      << "NodeName=" << node_ << " NodeAddr=127.0.0.1 CPUs=" << cpus << " RealMemory=" << mem_mb
      << " State=UNKNOWN\n"
      << "PartitionName=test Nodes=" << node_ << " Default=YES MaxTime=INFINITE State=UP\n";
  }

  static std::string step(const std::vector<std::string>& argv) {
    CommandResult r = run_command(argv, 60);
    return "$ " + argv[0] + " -> " + std::to_string(r.exit_code) + " " + r.out + r.err + "\n";
  }

  /// Running, i.e. neither gone nor a zombie waiting for init to reap it.
  static bool alive(pid_t pid) {
    std::ifstream stat("/proc/" + std::to_string(pid) + "/stat");
    std::string text;
    if (!std::getline(stat, text)) return false;
    const auto paren = text.rfind(')');
    return paren != std::string::npos && paren + 2 < text.size() && text[paren + 2] != 'Z';
  }

  static void stop_daemon(const std::filesystem::path& pid_file) {
    std::ifstream in(pid_file);
    pid_t pid = 0;
    if (!(in >> pid) || pid <= 1) return;
    ::kill(pid, SIGTERM);
    for (int i = 0; i < 100 && alive(pid); ++i) std::this_thread::sleep_for(std::chrono::milliseconds(100));
    if (alive(pid)) ::kill(pid, SIGKILL);
  }

  std::filesystem::path dir_;
  std::string node_;
  std::string log_;
  bool ready_ = false;
};

}  // namespace brisance::server::testing
