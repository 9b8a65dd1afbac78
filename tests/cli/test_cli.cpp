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
#include <fstream>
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
  for (const std::string command : {"run", "fit", "verify", "serve"}) {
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
  for (const auto& e : fs::directory_iterator(dir_ / "out"))
    EXPECT_EQ(e.path().filename(), "result.json") << "temporary left behind";
}

// Without --out, the result goes to runs/<sanitized job name>.
TEST_F(Cli, DefaultOutputFolderIsNamedAfterTheJob) {
  const std::string example = std::string(BRISANCE_SOURCE_DIR) + "/examples/quickstart.json";
  const Outcome o = brisance("run '" + example + "' --quiet --set 'name=my run/1' --set run.t_end_us=0.2" +
                             " --set 'scene.size_mm=[0.6,0.6,0.6]'");
  ASSERT_EQ(o.exit_code, 0) << o.err << o.out;
  EXPECT_TRUE(fs::exists(dir_ / "runs" / "my_run_1" / "result.json"));
}

// Ctrl-C during a run stops it cleanly: exit 3 and a result.json saying it was cancelled.
TEST_F(Cli, InterruptStopsTheRunCleanly) {
  const std::string example = std::string(BRISANCE_SOURCE_DIR) + "/examples/quickstart.json";
  const fs::path err = dir_ / "stderr.txt";
  std::vector<std::string> args = {BRISANCE_BINARY, "run", example, "--out", (dir_ / "out").string(), "--threads", "1",
                                   "--set", "run.progress_interval_s=0.05", "--set", "run.t_end_us=1000"};
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 1, "/dev/null", O_WRONLY, 0);
  posix_spawn_file_actions_addopen(&actions, 2, err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  pid_t pid = 0;
  ASSERT_EQ(posix_spawn(&pid, BRISANCE_BINARY, &actions, nullptr, argv.data(), environ), 0);
  posix_spawn_file_actions_destroy(&actions);
  // Whatever fails below, no long run is left behind.
  struct Reaper {
    pid_t pid;
    ~Reaper() {
      if (pid > 0) {
        kill(pid, SIGKILL);
        waitpid(pid, nullptr, 0);
      }
    }
  } reaper{pid};
  // The handler is installed before the first progress line; wait for one (bounded, so a
  // broken binary fails the test instead of hanging it).
  bool started = false;
  for (int i = 0; i < 1200 && !started; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    started = read_text(err).find("particle-steps/s") != std::string::npos;
    int status = 0;
    if (!started && waitpid(pid, &status, WNOHANG) == pid) {
      reaper.pid = 0;
      FAIL() << "exited before any progress: " << read_text(err);
    }
  }
  ASSERT_TRUE(started) << read_text(err);
  kill(pid, SIGINT);
  int status = 0;
  ASSERT_EQ(waitpid(pid, &status, 0), pid);
  reaper.pid = 0;
  ASSERT_TRUE(WIFEXITED(status)) << "killed by a signal instead of stopping cleanly";
  EXPECT_EQ(WEXITSTATUS(status), 3) << read_text(err);
  const fs::path result = dir_ / "out" / "result.json";
  ASSERT_TRUE(fs::exists(result)) << read_text(err);
  const nlohmann::json r = nlohmann::json::parse(read_text(result));
  EXPECT_EQ(r["status"], "cancelled");
  EXPECT_TRUE(r["error"].is_string());
  for (const auto& problem : brisance::validate_result(r)) ADD_FAILURE() << "result schema: " << problem;
}

}  // namespace
