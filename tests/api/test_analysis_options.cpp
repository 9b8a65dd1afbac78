// A job's `analysis` object takes the fit options of `brisance fit` (engine/analysis/
// fit_options.h): here `regions`, the one a simulated fragment list can use besides the windows.
#include <gtest/gtest.h>

#include "engine/api/run_job.h"
#include "engine/common/error.h"
#include "engine/io/job_schema.h"
#include "tests/api/small_jobs.h"

namespace brisance {
namespace {

using json = nlohmann::json;

json tiny_blast() {
  json job = small_jobs::small_blast();
  job["scene"]["length_mm"] = 20;
  job["run"]["t_end_us"] = 4;
  job["analysis"]["fit"] = "none";
  return job;
}

TEST(JobAnalysisOptions, RegionsReachTheRegionAnalysis) {
  json one = tiny_blast();
  one["analysis"]["regions"] = 1;
  const json r1 = run_job(one, {});
  EXPECT_EQ(validate_result(r1), std::vector<std::string>{});
  EXPECT_EQ(r1["regions"]["intermediate"]["status"], "skipped") << r1["regions"].dump().substr(0, 600);
  const json r2 = run_job(tiny_blast(), {});
  EXPECT_NE(r2["regions"]["intermediate"]["status"], "skipped");
  // The option changes the analysis only, never the simulation.
  EXPECT_EQ(r1["state_hash"], r2["state_hash"]);
}

TEST(JobAnalysisOptions, RegionsAreCheckedAtValidation) {
  json job = tiny_blast();
  job["analysis"]["regions"] = 4;
  try {
    validate_job(job);
    FAIL() << "regions 4 was accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.pointer(), "/analysis/regions") << e.what();
  }
  job["analysis"]["regions"] = 1;
  job["analysis"]["inter_mm"] = {1, 20};
  try {
    validate_job(job);
    FAIL() << "an intermediate window with one region was accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.pointer(), "/analysis/inter_mm") << e.what();
  }
  EXPECT_EQ(validate_job(tiny_blast())["analysis"]["regions"], 2);
}

}  // namespace
}  // namespace brisance
