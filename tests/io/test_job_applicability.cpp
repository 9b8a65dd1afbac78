// The job schema's "x-applies-when" table: it names real fields and values, agrees with the
// fields' own descriptions, and the result's echo drops exactly what does not apply.
#include <gtest/gtest.h>

#include <algorithm>

#include "engine/io/job_applicability.h"
#include "engine/io/job_schema.h"

namespace brisance {
namespace {

using json = nlohmann::json;

TEST(JobApplicability, TableNamesFieldsAndValuesTheSchemaHas) {
  const json& table = job_schema().at("x-applies-when");
  std::size_t entries = 0;
  for (const auto& [field, conditions] : table.items()) {
    if (field == "description") continue;
    ++entries;
    EXPECT_NE(job_subschema(field), nullptr) << field;
    for (const auto& [pointer, values] : conditions.items()) {
      const json* s = job_subschema(pointer);
      ASSERT_NE(s, nullptr) << field << ": condition on " << pointer;
      const json& list = values.is_object() ? values.at("not") : values;
      ASSERT_TRUE(list.is_array()) << field;
      if (!s->contains("enum")) continue;
      for (const auto& v : list) {
        EXPECT_NE(std::find((*s)["enum"].begin(), (*s)["enum"].end(), v), (*s)["enum"].end())
            << field << ": " << pointer << " has no value " << v;
      }
    }
  }
  EXPECT_GT(entries, 20u);
}

// A load field documented as "<kind>: ..." applies to that load kind only.
TEST(JobApplicability, LoadFieldsFollowTheirDescriptions) {
  const json& load = job_schema().at("properties").at("load").at("properties");
  for (const auto& kind : load.at("kind").at("enum")) {
    const std::string k = kind.get<std::string>();
    for (const auto& [name, field] : load.items()) {
      const std::string d = field.value("description", "");
      if (d.rfind(k + ":", 0) != 0) continue;
      json job = validate_job({{"load", {{"kind", k}}}, {"scene", {{"kind", k == "crack_pressure" ? "crack_cube" : "cylinder"},
                                                                    {"hole_diameter_mm", 10.0}}}});
      EXPECT_TRUE(field_applies(job, "/load/" + name)) << name << " for " << k;
      job["load"]["kind"] = "none";
      EXPECT_FALSE(field_applies(job, "/load/" + name)) << name << " without " << k;
    }
  }
}

TEST(JobApplicability, EchoDropsWhatDoesNotApplyAndValidatesBackToTheJob) {
  const json job = validate_job({{"scene", {{"kind", "cylinder"}, {"diameter_mm", 10.0}, {"length_mm", 10.0},
                                            {"hole_diameter_mm", 2.0}, {"particle_diameter_mm", 0.5}}},
                                 {"load", {{"kind", "borehole"}}}});
  const json echo = applicable_job(job);
  EXPECT_FALSE(echo["scene"].contains("size_mm"));
  EXPECT_FALSE(echo["scene"].contains("crack"));
  EXPECT_FALSE(echo["scene"].contains("particle_diameter_2_mm"));  // fcc is monodisperse
  EXPECT_TRUE(echo["scene"].contains("diameter_mm"));
  EXPECT_TRUE(echo["load"].contains("vod_m_s"));
  EXPECT_FALSE(echo["load"].contains("P_app_MPa"));
  EXPECT_FALSE(echo["load"].contains("strain_rate_per_s"));
  EXPECT_EQ(validate_job(echo), job);

  json disk = job;
  disk["scene"]["kind"] = "disk";
  EXPECT_FALSE(applicable_job(disk)["load"].contains("vod_m_s"));  // a disk's wall is loaded at once
  EXPECT_EQ(applies_when_text("/load/vod_m_s"), "load.kind is borehole and scene.kind is cylinder");
  EXPECT_EQ(applies_when_text("/scene/packing_format"), "scene.packing_file is not \"\"");
  EXPECT_EQ(applies_when_text("/material/E_GPa"), "");
}

}  // namespace
}  // namespace brisance
