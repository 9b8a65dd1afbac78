// `cmake --install` into a fresh prefix gives a brisance that runs an installed example from
// anywhere, with the schemas, examples, unit and documentation where the package puts them.
#include <filesystem>
#include <fstream>
#include <random>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "server/executors/child_process.h"

namespace brisance::server {
namespace {

namespace fs = std::filesystem;

TEST(Install, TheInstalledTreeRunsAnExampleFromAnyDirectory) {
  std::random_device rd;
  const fs::path prefix = fs::temp_directory_path() / ("brisance_install_" + std::to_string(rd()));
  CommandResult inst = run_command({"cmake", "--install", BRISANCE_BUILD_DIR, "--prefix", prefix.string()}, 300);
  ASSERT_TRUE(inst.ok()) << inst.out << inst.err;
  for (const char* f : {"bin/brisance", "share/brisance/schemas/job.schema.json",
                        "share/brisance/schemas/result.schema.json", "share/brisance/schemas/openapi.yaml",
                        "share/brisance/examples/quickstart.json", "lib/systemd/system/brisance.service",
                        "lib/sysusers.d/brisance.conf", "share/doc/brisance/README.md",
                        "share/doc/brisance/deploy/README.md", "share/doc/brisance/deploy/slurm/sweep-array.sbatch"})
    EXPECT_TRUE(fs::exists(prefix / f)) << f;

  // From a folder with no source tree around: the schemas come with the binary.
  const fs::path work = prefix / "work";
  fs::create_directories(work);
  const std::string bin = (prefix / "bin" / "brisance").string();
  CommandResult run = run_command({"sh", "-c", "cd " + work.string() + " && " + bin + " run " +
                                   (prefix / "share/brisance/examples/quickstart.json").string() +
                                   " --set run.t_end_us=0.5 --out out --quiet --threads 1"}, 300);
  EXPECT_EQ(run.exit_code, 0) << run.err;
  std::ifstream in(work / "out" / "result.json");
  const nlohmann::json result = nlohmann::json::parse(in, nullptr, false);
  EXPECT_EQ(result.value("status", ""), "succeeded");
  CommandResult bad = run_command({bin, "run", (prefix / "share/brisance/schemas/job.schema.json").string()}, 60);
  EXPECT_EQ(bad.exit_code, 2) << "a schema is not a job: the installed binary validates";
  std::error_code ec;
  fs::remove_all(prefix, ec);
}

}  // namespace
}  // namespace brisance::server
