// The generated sbatch script: resources become #SBATCH lines, paths are quoted for bash, and
// the script passes bash's syntax check.
#include <fstream>

#include <gtest/gtest.h>

#include "executor_test_support.h"
#include "server/executors/child_process.h"
#include "server/executors/slurm_script.h"

namespace brisance::server {
namespace {

SlurmScriptInput input() {
  SlurmScriptInput in;
  in.job_id = 7;
  in.job_name = "sweep point 3";
  in.slurm_name = "brisance-abc123-7";
  in.dir = "/shared/spool dir/job-7";
  in.out_dir = in.dir + "/run";
  in.binary = "/opt/brisance/bin/brisance";
  in.threads = 4;
  in.memory_fraction = 0.5;
  return in;
}

bool has_line(const std::string& script, const std::string& line) {
  return script.find("\n" + line + "\n") != std::string::npos;
}

TEST(SlurmScript, OneRankRunsBrisanceItselfWithTheJobsResources) {
  SlurmScriptInput in = input();
  in.partition = "short";
  in.time_limit_min = 29.5;
  in.sbatch_args = {"--account=rock"};
  const std::string s = slurm_job_script(in);
  EXPECT_TRUE(has_line(s, "#SBATCH --job-name=brisance-abc123-7")) << s;
  EXPECT_TRUE(has_line(s, "#SBATCH --ntasks=1")) << s;
  EXPECT_TRUE(has_line(s, "#SBATCH --cpus-per-task=4")) << s;
  EXPECT_TRUE(has_line(s, "#SBATCH --partition=short")) << s;
  EXPECT_TRUE(has_line(s, "#SBATCH --time=30")) << s;
  EXPECT_TRUE(has_line(s, "#SBATCH --signal=B:TERM@120")) << s;
  EXPECT_TRUE(has_line(s, "#SBATCH --no-requeue")) << s;
  EXPECT_TRUE(has_line(s, "#SBATCH --account=rock")) << s;
  EXPECT_TRUE(has_line(s, "export OMP_NUM_THREADS=4")) << s;
  EXPECT_TRUE(has_line(s, "exec '/opt/brisance/bin/brisance' run '/shared/spool dir/job-7/spec.json' --out "
                          "'/shared/spool dir/job-7/run' --quiet --no-snapshots --threads 4")) << s;
  EXPECT_NE(s.find("$2 * 0.5"), std::string::npos) << "memory_fraction of MemTotal";
}

TEST(SlurmScript, RanksRunUnderSrun) {
  SlurmScriptInput in = input();
  in.ranks = 8;
  in.threads = 2;
  const std::string s = slurm_job_script(in);
  EXPECT_TRUE(has_line(s, "#SBATCH --ntasks=8")) << s;
  EXPECT_NE(s.find("exec srun --ntasks=8 --cpus-per-task=2 '--mpi=pmix' '/opt/brisance/bin/brisance' run"),
            std::string::npos) << s;
  EXPECT_EQ(s.find("--partition"), std::string::npos);
  EXPECT_EQ(s.find("--time"), std::string::npos);
}

TEST(SlurmScript, QuotingSurvivesQuotesAndBashAcceptsTheScript) {
  EXPECT_EQ(shell_quote("it's"), "'it'\\''s'");
  testing::ScratchDir d;
  SlurmScriptInput in = input();
  in.dir = (d.path / "it's here").string();
  std::ofstream(d.path / "run.sh") << slurm_job_script(in);
  CommandResult r = run_command({"bash", "-n", (d.path / "run.sh").string()}, 30);
  EXPECT_TRUE(r.ok()) << r.err;
}

}  // namespace
}  // namespace brisance::server
