// `--set key.path=value` overrides.
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "engine/common/error.h"
#include "engine/io/job_schema.h"
#include "engine/io/overrides.h"

namespace brisance {
namespace {

using nlohmann::json;

InputError rejected(json job, const std::string& assignment) {
  try {
    apply_override(job, assignment);
  } catch (const InputError& e) {
    return e;
  }
  ADD_FAILURE() << "accepted: " << assignment;
  return InputError("", "");
}

TEST(Overrides, NumberIntoExistingSection) {
  json job = {{"scene", {{"kind", "box"}}}};
  apply_override(job, "scene.particle_diameter_mm=0.05");
  EXPECT_DOUBLE_EQ(job["scene"]["particle_diameter_mm"].get<double>(), 0.05);
  EXPECT_EQ(job["scene"]["kind"], "box");
}

TEST(Overrides, CreatesIntermediateObjects) {
  json job = json::object();
  apply_override(job, "material.E_GPa=30");
  EXPECT_EQ(job["material"]["E_GPa"], 30);
}

TEST(Overrides, ValueIsJsonWhenItParsesElseString) {
  json job = json::object();
  apply_override(job, "unsafe=true");
  apply_override(job, "scene.packing=random");
  apply_override(job, "name=\"42\"");
  apply_override(job, "analysis.fine_mm=[0.1,0.4]");
  apply_override(job, "seed=7");
  EXPECT_EQ(job["unsafe"], true);
  EXPECT_EQ(job["scene"]["packing"], "random");
  EXPECT_EQ(job["name"], "42");
  EXPECT_EQ(job["analysis"]["fine_mm"], json({0.1, 0.4}));
  EXPECT_TRUE(job["seed"].is_number_integer());
}

TEST(Overrides, ValueMayContainEquals) {
  json job = json::object();
  apply_override(job, "name=p0=-0.1");
  EXPECT_EQ(job["name"], "p0=-0.1");
}

TEST(Overrides, EmptyValueIsEmptyString) {
  json job = json::object();
  apply_override(job, "name=");
  EXPECT_EQ(job["name"], "");
}

TEST(Overrides, ReplacesExistingValue) {
  json job = {{"run", {{"t_end_us", 10}}}};
  apply_override(job, "run.t_end_us=2.5");
  EXPECT_DOUBLE_EQ(job["run"]["t_end_us"].get<double>(), 2.5);
}

TEST(Overrides, IndexesExistingArray) {
  json job = {{"scene", {{"size_mm", {1, 2, 3}}}}};
  apply_override(job, "scene.size_mm.1=5");
  EXPECT_EQ(job["scene"]["size_mm"], json({1, 5, 3}));
}

TEST(Overrides, AbsentArrayStartsFromSchemaDefault) {
  json job = json::object();
  apply_override(job, "scene.size_mm.0=2");
  const json def = (*job_subschema("/scene/size_mm"))["default"];
  ASSERT_EQ(job["scene"]["size_mm"].size(), def.size());
  EXPECT_EQ(job["scene"]["size_mm"][0], 2);
  EXPECT_EQ(job["scene"]["size_mm"][1], def[1]);
  EXPECT_NO_THROW(validate_job(job));
}

TEST(Overrides, IndexOutOfRange) {
  const InputError e = rejected({{"scene", {{"size_mm", {1, 2, 3}}}}}, "scene.size_mm.3=1");
  EXPECT_EQ(e.pointer(), "--set");
  EXPECT_NE(std::string(e.what()).find("0..2"), std::string::npos) << e.what();
}

TEST(Overrides, MissingEquals) {
  const InputError e = rejected(json::object(), "scene.packing");
  EXPECT_EQ(e.pointer(), "--set");
  EXPECT_NE(std::string(e.what()).find("key.path=value"), std::string::npos) << e.what();
}

TEST(Overrides, EmptyKeyOrSegment) {
  EXPECT_EQ(rejected(json::object(), "=3").pointer(), "--set");
  EXPECT_EQ(rejected(json::object(), "scene..kind=box").pointer(), "--set");
  EXPECT_EQ(rejected(json::object(), ".seed=1").pointer(), "--set");
}

TEST(Overrides, CannotDescendIntoScalar) {
  const InputError e = rejected({{"scene", {{"kind", "box"}}}}, "scene.kind.x=1");
  EXPECT_EQ(e.pointer(), "--set");
  EXPECT_NE(std::string(e.what()).find("scene.kind is a string"), std::string::npos) << e.what();
}

TEST(Overrides, UnknownFieldIsCaughtByValidation) {
  json job = json::object();
  apply_override(job, "scene.particle_diamter_mm=0.05");
  try {
    validate_job(job);
    FAIL() << "accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.pointer(), "/scene/particle_diamter_mm");
  }
}

}  // namespace
}  // namespace brisance
