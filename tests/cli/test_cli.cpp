// The real `brisance` binary: help texts, exit codes, and bad input refused with the JSON
// pointer of the field and nothing written.
#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <algorithm>
#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "engine/io/job_schema.h"

namespace {

namespace fs = std::filesystem;

struct Outcome {
  int exit_code = -1;
  std::string out;
  std::string err;
};

std::string read_text(const fs::path& p) {
  std::ifstream in(p);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

/// A fresh working directory per test, removed at the end; the binary runs inside it so a
/// default output folder (runs/<name>) would appear here.
class Cli : public ::testing::Test {
 protected:
  void SetUp() override {
    std::string templ = (fs::temp_directory_path() / "brisance-cli-XXXXXX").string();
    dir_ = ::mkdtemp(templ.data());
  }
  void TearDown() override {
    std::error_code ec;
    fs::remove_all(dir_, ec);
  }

  /// Runs `brisance ARGS` (ARGS already shell-quoted) in the test directory.
  Outcome brisance(const std::string& args) {
    const fs::path out = dir_ / ".stdout", err = dir_ / ".stderr";
    const std::string cmd = "cd '" + dir_.string() + "' && OMP_NUM_THREADS=1 '" BRISANCE_BINARY "' " + args +
                            " >'" + out.string() + "' 2>'" + err.string() + "' </dev/null";
    const int status = std::system(cmd.c_str());
    Outcome o;
    o.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    o.out = read_text(out);
    o.err = read_text(err);
    fs::remove(out);
    fs::remove(err);
    return o;
  }

  fs::path write_job(const std::string& text, const std::string& name = "job.json") {
    const fs::path p = dir_ / name;
    std::ofstream(p) << text;
    return p;
  }

  /// True when nothing but the job files is in the test directory.
  bool nothing_written() {
    for (const auto& e : fs::recursive_directory_iterator(dir_)) {
      const std::string n = e.path().filename().string();
      if (n != "job.json") return false;
    }
    return true;
  }

  /// Runs the job `text` and expects it refused (exit 2) naming `pointer`, with no output.
  void expect_refused(const std::string& text, const std::string& pointer, const std::string& extra = "") {
    write_job(text);
    const Outcome o = brisance("run job.json --out out" + extra);
    EXPECT_EQ(o.exit_code, 2) << o.err;
    EXPECT_NE(o.err.find("error: " + pointer + ":"), std::string::npos) << o.err;
    EXPECT_FALSE(fs::exists(dir_ / "out" / "result.json"));
    EXPECT_TRUE(nothing_written()) << "something was written for a refused job";
  }

  fs::path dir_;
};

TEST_F(Cli, TopLevelHelpAndVersion) {
  Outcome o = brisance("--help");
  EXPECT_EQ(o.exit_code, 0);
  for (const char* command : {"run", "fit", "verify", "serve"}) EXPECT_NE(o.out.find(command), std::string::npos) << o.out;
  o = brisance("--version");
  EXPECT_EQ(o.exit_code, 0);
  EXPECT_EQ(o.out.rfind("brisance ", 0), 0u) << o.out;
}

TEST_F(Cli, EverySubcommandHasHelp) {
  for (const std::string command : {"run", "resume", "fit", "verify", "serve"}) {
    const Outcome o = brisance(command + " --help");
    EXPECT_EQ(o.exit_code, 0) << command << ": " << o.err;
    EXPECT_NE(o.out.find("usage"), std::string::npos) << command << ": " << o.out;
    EXPECT_NE(o.out.find(command), std::string::npos) << command << ": " << o.out;
  }
}

TEST_F(Cli, NoCommandIsUsageError) {
  const Outcome o = brisance("");
  EXPECT_EQ(o.exit_code, 2);
  EXPECT_NE(o.err.find("usage"), std::string::npos) << o.err;
}

TEST_F(Cli, UnknownCommandIsUsageError) {
  const Outcome o = brisance("explode");
  EXPECT_EQ(o.exit_code, 2);
  EXPECT_NE(o.err.find("explode"), std::string::npos) << o.err;
  EXPECT_NE(o.err.find("usage"), std::string::npos) << o.err;
}

TEST_F(Cli, RunWithoutJobFile) {
  const Outcome o = brisance("run");
  EXPECT_EQ(o.exit_code, 2);
  EXPECT_NE(o.err.find("JOB.json"), std::string::npos) << o.err;
}

TEST_F(Cli, MissingJobFile) {
  const Outcome o = brisance("run nope.json --out out");
  EXPECT_EQ(o.exit_code, 2);
  EXPECT_NE(o.err.find("error: nope.json:"), std::string::npos) << o.err;
  EXPECT_TRUE(nothing_written());
}

TEST_F(Cli, MalformedJson) {
  write_job("{\n  \"name\": \"x\",\n  \"seed\": 1,,\n}\n");
  const Outcome o = brisance("run job.json --out out");
  EXPECT_EQ(o.exit_code, 2) << o.err;
  EXPECT_NE(o.err.find("line 3"), std::string::npos) << o.err;
  EXPECT_TRUE(nothing_written());
}

TEST_F(Cli, WrongType) {
  expect_refused(R"({"scene": {"particle_diameter_mm": "small"}})", "/scene/particle_diameter_mm");
}

TEST_F(Cli, NegativeSize) {
  expect_refused(R"({"scene": {"size_mm": [-3, 3, 3]}})", "/scene/size_mm/0");
}

TEST_F(Cli, UnknownField) {
  expect_refused(R"({"scene": {"kind": "box", "colour": "red"}})", "/scene/colour");
}

TEST_F(Cli, BadEnum) {
  expect_refused(R"({"load": {"kind": "nuke"}})", "/load/kind");
}

TEST_F(Cli, OverrideIsValidatedToo) {
  expect_refused(R"({"name": "x"})", "/run/t_end_us", " --set run.t_end_us=-1");
}

TEST_F(Cli, MalformedOverride) {
  expect_refused(R"({"name": "x"})", "--set", " --set run.t_end_us");
}

TEST_F(Cli, BadThreads) {
  expect_refused(R"({"name": "x"})", "--threads", " --threads 0");
}

TEST_F(Cli, UnknownOption) {
  expect_refused(R"({"name": "x"})", "--fast", " --fast");
}

TEST_F(Cli, VerifyUnknownCase) {
  const Outcome o = brisance("verify --only no_such_case");
  EXPECT_EQ(o.exit_code, 2);
  EXPECT_NE(o.err.find("error: --only:"), std::string::npos) << o.err;
}

// A tiny real run of the quickstart example: exit 0, a result.json whose key numbers are
// consistent with the summary the command printed.
TEST_F(Cli, QuickstartTinyRunWritesResult) {
  const std::string example = std::string(BRISANCE_SOURCE_DIR) + "/examples/quickstart.json";
  const Outcome o = brisance("run '" + example + "' --out out --quiet --threads 1 --set run.t_end_us=0.5" +
                             " --set 'scene.size_mm=[0.8,0.8,0.8]'");
  ASSERT_EQ(o.exit_code, 0) << o.err << o.out;
  const fs::path result = dir_ / "out" / "result.json";
  ASSERT_TRUE(fs::exists(result));
  const nlohmann::json r = nlohmann::json::parse(read_text(result));
  EXPECT_EQ(r["status"], "succeeded");
  for (const auto& problem : brisance::validate_result(r)) ADD_FAILURE() << "result schema: " << problem;
  EXPECT_EQ(r["job"]["scene"]["size_mm"][0], 0.8);
  EXPECT_GT(r["scene"]["particles"].get<long>(), 0);
  EXPECT_NE(o.out.find("particles  " + std::to_string(r["scene"]["particles"].get<long>())), std::string::npos) << o.out;
  std::set<std::string> files;
  for (const auto& e : fs::directory_iterator(dir_ / "out")) files.insert(e.path().filename().string());
  EXPECT_EQ(files, (std::set<std::string>{"result.json", "log.txt", "history.csv", "progress.json", "fragments.csv"}))
      << "a temporary or a checkpoint left behind";
  // The log says what ran, where, with which build, and how it ended.
  const std::string log = read_text(dir_ / "out" / "log.txt");
  for (const char* line : {"command line: brisance run ", "started: ", "host: ", "build: GNU ", "flags: ",
                           "threads: 1 ", "git ", "job_hash ", "ended: ", "status succeeded", "particle-steps/s",
                           "fragments  "})
    EXPECT_NE(log.find(line), std::string::npos) << line << " missing in\n" << log;
  // The history: a header, then rows from t = 0 to the end, as in the result.
  const std::string csv = read_text(dir_ / "out" / "history.csv");
  EXPECT_EQ(csv.rfind("replica,step,t_us,", 0), 0u) << csv.substr(0, 200);
  EXPECT_NE(csv.find("\n0,0,0,"), std::string::npos);
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 1 + static_cast<long>(r["history"]["step"].size()));
  const nlohmann::json progress = nlohmann::json::parse(read_text(dir_ / "out" / "progress.json"));
  EXPECT_EQ(progress["status"], "completed");
  EXPECT_DOUBLE_EQ(progress["fraction"].get<double>(), 1.0);
}

// Without --out, the result goes to runs/<sanitized job name>.
TEST_F(Cli, DefaultOutputFolderIsNamedAfterTheJob) {
  const std::string example = std::string(BRISANCE_SOURCE_DIR) + "/examples/quickstart.json";
  const Outcome o = brisance("run '" + example + "' --quiet --set 'name=my run/1' --set run.t_end_us=0.2" +
                             " --set 'scene.size_mm=[0.6,0.6,0.6]'");
  ASSERT_EQ(o.exit_code, 0) << o.err << o.out;
  EXPECT_TRUE(fs::exists(dir_ / "runs" / "my_run_1" / "result.json"));
}

/// A `brisance` child with stderr into a file; killed (SIGKILL) and reaped on destruction
/// unless waited for.
class Child {
 public:
  Child(const std::vector<std::string>& args, const fs::path& err) : err_(err) {
    std::vector<std::string> a = {BRISANCE_BINARY};
    a.insert(a.end(), args.begin(), args.end());
    std::vector<char*> argv;
    for (auto& x : a) argv.push_back(x.data());
    argv.push_back(nullptr);
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_addopen(&actions, 1, "/dev/null", O_WRONLY, 0);
    posix_spawn_file_actions_addopen(&actions, 2, err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (posix_spawn(&pid_, BRISANCE_BINARY, &actions, nullptr, argv.data(), environ) != 0) pid_ = 0;
    posix_spawn_file_actions_destroy(&actions);
  }
  ~Child() {
    if (pid_ > 0) {
      kill(pid_, SIGKILL);
      waitpid(pid_, nullptr, 0);
    }
  }
  bool started() const { return pid_ > 0; }
  /// Waits (bounded: a broken binary fails the test instead of hanging it) until `ready` holds;
  /// false if the child exited first or time ran out.
  template <class Ready>
  bool wait_for(Ready ready) {
    for (int i = 0; i < 6000; ++i) {
      if (ready()) return true;
      int status = 0;
      if (waitpid(pid_, &status, WNOHANG) == pid_) {
        pid_ = 0;
        return false;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    return false;
  }
  /// Sends `signal` and waits; the exit status (or -signal when killed by one).
  int signal_and_wait(int signal) {
    kill(pid_, signal);
    int status = 0;
    waitpid(pid_, &status, 0);
    pid_ = 0;
    return WIFEXITED(status) ? WEXITSTATUS(status) : -WTERMSIG(status);
  }
  std::string err() const { return read_text(err_); }

 private:
  pid_t pid_ = 0;
  fs::path err_;
};

/// result.json's bits: state hash, energies, the history without its wall-clock column.
nlohmann::json bits_of(const fs::path& result) {
  nlohmann::json r = nlohmann::json::parse(read_text(result));
  r["history"].erase("wall_s");
  return {{"status", r["status"]}, {"state_hash", r["state_hash"]}, {"energy", r["energy"]},
          {"fragments", r["fragments"]}, {"history", r["history"]}};
}

/// history.csv without its last (wall-clock) column.
std::string history_without_wall(const fs::path& csv) {
  std::istringstream in(read_text(csv));
  std::string out;
  for (std::string line; std::getline(in, line);) out += line.substr(0, line.rfind(',')) + "\n";
  return out;
}

// SIGINT (Ctrl-C) and SIGTERM (a batch system's time limit) during a run: a checkpoint, then a
// clean stop with exit 4 and a result.json saying the run was interrupted. The folder then
// refuses a new run over the unfinished one.
TEST_F(Cli, InterruptWritesACheckpointAndStopsCleanly) {
  const std::string example = std::string(BRISANCE_SOURCE_DIR) + "/examples/quickstart.json";
  for (int signal : {SIGINT, SIGTERM}) {
    const fs::path out = dir_ / ("out" + std::to_string(signal));
    Child child({"run", example, "--out", out.string(), "--threads", "1", "--set", "run.progress_interval_s=0.05",
                 "--set", "run.t_end_us=1000"},
                dir_ / "stderr.txt");
    ASSERT_TRUE(child.started());
    // The handlers are installed before the first progress line.
    ASSERT_TRUE(child.wait_for([&] { return child.err().find("particle-steps/s") != std::string::npos; }))
        << child.err();
    ASSERT_EQ(child.signal_and_wait(signal), 4) << child.err();
    ASSERT_TRUE(fs::exists(out / "result.json")) << child.err();
    const nlohmann::json r = nlohmann::json::parse(read_text(out / "result.json"));
    EXPECT_EQ(r["status"], "interrupted");
    EXPECT_TRUE(r["error"].is_string());
    for (const auto& problem : brisance::validate_result(r)) ADD_FAILURE() << "result schema: " << problem;
    EXPECT_TRUE(fs::exists(out / "checkpoint.bin"));
    EXPECT_NE(child.err().find("brisance resume"), std::string::npos) << child.err();
    const nlohmann::json progress = nlohmann::json::parse(read_text(out / "progress.json"));
    EXPECT_EQ(progress["status"], "interrupted");
    EXPECT_TRUE(progress["checkpoint"].is_object());
    EXPECT_NE(read_text(out / "log.txt").find("checkpoint at step"), std::string::npos);
  }
  // A new run into the folder of an unfinished one is refused, naming the way out.
  const fs::path out = dir_ / ("out" + std::to_string(SIGTERM));
  const Outcome again = brisance("run '" + example + "' --out '" + out.string() + "' --quiet");
  EXPECT_EQ(again.exit_code, 2) << again.err;
  EXPECT_NE(again.err.find("brisance resume"), std::string::npos) << again.err;
  EXPECT_NE(again.err.find("--fresh"), std::string::npos) << again.err;
  EXPECT_TRUE(fs::exists(out / "checkpoint.bin"));
  // --resume with another job is refused too.
  const Outcome other = brisance("run '" + example + "' --out '" + out.string() + "' --quiet --resume --set seed=99");
  EXPECT_EQ(other.exit_code, 2) << other.err;
  EXPECT_NE(other.err.find("another job"), std::string::npos) << other.err;
}

// A damaged checkpoint, or none, is refused before anything is written.
TEST_F(Cli, ResumeRefusesWhatItCannotResume) {
  const fs::path run = dir_ / "run";
  fs::create_directories(run);
  Outcome o = brisance("resume run");
  EXPECT_EQ(o.exit_code, 2) << o.err;
  EXPECT_NE(o.err.find("no checkpoint"), std::string::npos) << o.err;
  std::ofstream(run / "checkpoint.bin") << "BRISANCE-CKPT\n" << std::string(200, 'x');
  o = brisance("resume run");
  EXPECT_EQ(o.exit_code, 2) << o.err;
  EXPECT_NE(o.err.find("checkpoint"), std::string::npos) << o.err;
  std::set<std::string> files;
  for (const auto& e : fs::directory_iterator(run)) files.insert(e.path().filename().string());
  EXPECT_EQ(files, std::set<std::string>{"checkpoint.bin"});
  o = brisance("resume");
  EXPECT_EQ(o.exit_code, 2) << o.err;
}

// SIGKILL (no handler runs) once a checkpoint exists: `brisance resume` on two threads ends
// with the result of a run that was never stopped, on one.
TEST_F(Cli, ResumeAfterSigkillGivesTheUninterruptedResult) {
  const std::string example = std::string(BRISANCE_SOURCE_DIR) + "/examples/quickstart.json";
  const std::vector<std::string> job = {"--set", "scene.size_mm=[1,1,1]", "--set", "run.t_end_us=4",
                                        "--set", "run.checkpoint_every_us=0.5", "--set", "run.history_every_us=0.25",
                                        "--set", "analysis.fit=\"none\""};
  std::string set;
  for (const auto& a : job) set += " '" + a + "'";
  const Outcome want = brisance("run '" + example + "' --out want --quiet --threads 1" + set);
  ASSERT_EQ(want.exit_code, 0) << want.err;
  EXPECT_FALSE(fs::exists(dir_ / "want" / "checkpoint.bin")) << "a finished run keeps no checkpoint";

  std::vector<std::string> args = {"run", example, "--out", (dir_ / "got").string(), "--threads", "1", "--quiet"};
  args.insert(args.end(), job.begin(), job.end());
  Child child(args, dir_ / "stderr.txt");
  ASSERT_TRUE(child.started());
  ASSERT_TRUE(child.wait_for([&] { return fs::exists(dir_ / "got" / "checkpoint.bin"); })) << child.err();
  ASSERT_EQ(child.signal_and_wait(SIGKILL), -SIGKILL);
  ASSERT_FALSE(fs::exists(dir_ / "got" / "result.json")) << "the run finished before it was killed";

  const Outcome resumed = brisance("resume got --quiet --threads 2");
  ASSERT_EQ(resumed.exit_code, 0) << resumed.err;
  EXPECT_EQ(bits_of(dir_ / "got" / "result.json"), bits_of(dir_ / "want" / "result.json"));
  EXPECT_EQ(history_without_wall(dir_ / "got" / "history.csv"), history_without_wall(dir_ / "want" / "history.csv"));
  EXPECT_FALSE(fs::exists(dir_ / "got" / "checkpoint.bin"));
  const std::string log = read_text(dir_ / "got" / "log.txt");
  EXPECT_NE(log.find("command line: brisance resume got"), std::string::npos) << log;
  EXPECT_NE(log.find("resuming replica 1/1 at step"), std::string::npos) << log;
  // --resume on the finished folder runs nothing.
  const Outcome done = brisance("run '" + example + "' --out got --quiet --resume" + set);
  EXPECT_EQ(done.exit_code, 0) << done.err;
  EXPECT_NE(done.out.find("already finished"), std::string::npos) << done.out;
}

}  // namespace
