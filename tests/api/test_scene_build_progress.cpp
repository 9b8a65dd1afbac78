// Building a scene reports its stages through RunControl::on_progress and stops at a cancel:
// a cancel raised while any stage runs ends the job with RunCancelled before it steps once.
#include <gtest/gtest.h>

#include <atomic>
#include <string>
#include <vector>

#include "engine/api/run_job.h"

namespace brisance {
namespace {

using json = nlohmann::json;

/// A random packing of a few thousand particles: every stage of the build polls at least once.
json packing_job() {
  return {{"name", "scene_build_progress"},
          {"scene",
           {{"kind", "box"}, {"size_mm", {1.0, 1.0, 1.0}}, {"particle_diameter_mm", 0.06},
            {"packing", "random"}}},
          {"load", {{"kind", "expansion"}, {"strain_rate_per_s", 1000}}},
          {"run", {{"t_end_us", 0.5}}},
          {"analysis", {{"fit", "none"}}}};
}

TEST(SceneBuildProgress, ReportsEveryStageBeforeTheRun) {
  std::vector<std::string> stages;
  RunControl control;
  control.progress_interval_s = 0;
  control.on_progress = [&](const Progress& p) {
    if (stages.empty() || stages.back() != p.stage) stages.push_back(p.stage);
  };
  run_job(packing_job(), control);
  const std::vector<std::string> expected = {"packing", "beams", "sort", "finish", "timestep", "run"};
  EXPECT_EQ(stages, expected);
}

TEST(SceneBuildProgress, CancelDuringAnyStageStopsBeforeTheRun) {
  for (const char* stage : {"packing", "beams", "sort", "finish", "timestep"}) {
    SCOPED_TRACE(stage);
    std::atomic<bool> cancel{false};
    bool stepped = false;
    RunControl control;
    control.progress_interval_s = 0;
    control.cancel = &cancel;
    control.on_progress = [&](const Progress& p) {
      if (p.stage == stage) cancel = true;
      stepped = stepped || p.stage == "run";
    };
    try {
      run_job(packing_job(), control);
      ADD_FAILURE() << "the job ran to the end";
    } catch (const RunCancelled& c) {
      EXPECT_EQ(c.result()["status"], "cancelled");
      // Stopped by the build, not by the run loop's first check (which would report the scene).
      EXPECT_FALSE(c.result().contains("scene"));
    }
    EXPECT_FALSE(stepped);
  }
}

}  // namespace
}  // namespace brisance
