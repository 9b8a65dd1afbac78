// The result schema accepts the documents §7 describes and rejects broken ones; the result
// writer's helpers.
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "engine/io/job_schema.h"
#include "engine/io/result_file.h"

namespace brisance {
namespace {

using nlohmann::json;
namespace fs = std::filesystem;

json succeeded_result() {
  const json job = validate_job(json::object());
  return {{"status", "succeeded"},
          {"error", nullptr},
          {"job", job},
          {"scene", {{"particles", 1000}, {"beams", 5500}, {"packing_fraction", 0.74}, {"beams_per_particle", 5.5}}},
          {"dt_s", 1e-9},
          {"dt_crit_s", 2e-9},
          {"fragments",
           {{"count", 12}, {"largest_mass_fraction", 0.6}, {"n_s", {{1, 5}, {2, 3}}}, {"mpf", {{0.1, 0.2}, {0.5, 1.0}}}}},
          {"fit",
           {{"selected", "eq3_1"}, {"alpha", 1.8}, {"alpha_err", 0.1}, {"s_b", 40.0}, {"s_b_err", 3.0}, {"r2", 0.97},
            {"aicc", -12.0}, {"converged", true}, {"warnings", json::array()}}},
          {"regions",
           {{"fine", {{"slope", -1.2}, {"slope_err", 0.1}, {"lnC", 2.0}, {"n_points", 6}, {"r2", 0.9}, {"window_mm", {0.1, 0.4}}}},
            {"intermediate", nullptr},
            {"comparison", nullptr}}},
          {"energy",
           {{"kinetic_translational_J", 1.0}, {"kinetic_rotational_J", 0.1}, {"beam_elastic_J", 0.2}, {"contact_J", 0.0},
            {"damping_dissipated_J", 0.0}, {"broken_beams_J", 0.3}, {"external_work_J", 1.6}, {"balance_error", 1e-4}}},
          {"timing", {{"wall_s", 2.5}, {"steps", 1000}, {"particle_steps_per_s", 4e5}}},
          {"provenance", make_provenance(job, 2)}};
}

std::string joined(const std::vector<std::string>& lines) {
  std::string s;
  for (const auto& l : lines) s += l + "\n";
  return s;
}

TEST(ResultSchema, CompleteSucceededResultIsValid) {
  EXPECT_EQ(joined(validate_result(succeeded_result())), "");
}

TEST(ResultSchema, LaterIssuesMayAddTopLevelFields) {
  json r = succeeded_result();
  r["replicas"] = json::array();
  EXPECT_TRUE(validate_result(r).empty());
}

TEST(ResultSchema, SucceededNeedsEnergy) {
  json r = succeeded_result();
  r.erase("energy");
  EXPECT_FALSE(validate_result(r).empty());
}

TEST(ResultSchema, EnergyNeedsEveryTerm) {
  json r = succeeded_result();
  r["energy"].erase("broken_beams_J");
  EXPECT_FALSE(validate_result(r).empty());
}

TEST(ResultSchema, FailedFitCarriesStatusAndReason) {
  json r = succeeded_result();
  r["fit"] = {{"status", "failed"}, {"reason", "fewer than 5 size classes"}};
  EXPECT_EQ(joined(validate_result(r)), "");
  r["fit"] = {{"status", "failed"}};
  EXPECT_FALSE(validate_result(r).empty());
  r["fit"] = nullptr;
  EXPECT_EQ(joined(validate_result(r)), "");
}

TEST(ResultSchema, FitParametersHaveTypes) {
  json r = succeeded_result();
  r["fit"]["alpha"] = "1.8";
  EXPECT_FALSE(validate_result(r).empty());
  r = succeeded_result();
  r["fit"]["selected"] = "eq9";
  EXPECT_FALSE(validate_result(r).empty());
}

TEST(ResultSchema, FailedRunNeedsOnlyStatusAndReason) {
  EXPECT_EQ(joined(validate_result({{"status", "failed"}, {"error", "NaN in positions at step 12"}})), "");
  EXPECT_FALSE(validate_result({{"status", "failed"}, {"error", nullptr}}).empty());
  EXPECT_EQ(joined(validate_result({{"status", "cancelled"}, {"error", "cancelled at 3.2 us"}})), "");
  EXPECT_FALSE(validate_result({{"status", "cancelled"}, {"error", nullptr}}).empty());
  EXPECT_FALSE(validate_result({{"status", "finished"}, {"error", nullptr}}).empty());
}

TEST(ResultSchema, SucceededHasNoError) {
  json r = succeeded_result();
  r["error"] = "something";
  EXPECT_FALSE(validate_result(r).empty());
}

TEST(ResultSchema, ProblemsNameTheirPointer) {
  json r = succeeded_result();
  r["timing"]["steps"] = -1;
  const std::string all = joined(validate_result(r));
  EXPECT_NE(all.find("/timing/steps"), std::string::npos) << all;
}

TEST(ResultFile, ProvenanceCarriesHashSeedAndThreads) {
  const json job = validate_job({{"seed", 9}});
  const json p = make_provenance(job, 3);
  EXPECT_EQ(p["seed"], 9);
  EXPECT_EQ(p["threads"], 3);
  EXPECT_EQ(p["job_hash"], job_hash(job));
  EXPECT_FALSE(p["version"].get<std::string>().empty());
}

TEST(ResultFile, SanitizedNamesAreOnePathComponent) {
  EXPECT_EQ(sanitize_name("crack cube p0=-0.1"), "crack_cube_p0_-0.1");
  EXPECT_EQ(sanitize_name("../../etc/passwd"), "etc_passwd");
  EXPECT_EQ(sanitize_name(".."), "unnamed");
  EXPECT_EQ(sanitize_name(""), "unnamed");
  EXPECT_EQ(sanitize_name("ok-name_1.5"), "ok-name_1.5");
}

TEST(ResultFile, WritesResultJsonInTheDirectory) {
  std::string templ = (fs::temp_directory_path() / "brisance-res-XXXXXX").string();
  const fs::path dir = ::mkdtemp(templ.data());
  const fs::path written = write_result(dir / "run", succeeded_result());
  EXPECT_EQ(written, dir / "run" / "result.json");
  std::ifstream in(written);
  EXPECT_EQ(json::parse(in)["status"], "succeeded");
  fs::remove_all(dir);
}

}  // namespace
}  // namespace brisance
