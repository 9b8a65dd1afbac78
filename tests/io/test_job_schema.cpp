// Job validation: defaults, and errors that name the field, the value and the rule.
#include <fstream>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "engine/common/error.h"
#include "engine/io/job_schema.h"

namespace brisance {
namespace {

using nlohmann::json;

json schema_file(const char* name) {
  std::ifstream in(std::string(BRISANCE_SOURCE_DIR) + "/schemas/" + name);
  return json::parse(in);
}

/// Runs validate_job expecting an InputError; returns it.
InputError rejected(const json& job) {
  try {
    validate_job(job);
  } catch (const InputError& e) {
    return e;
  }
  ADD_FAILURE() << "accepted: " << job.dump();
  return InputError("", "");
}

std::string message(const InputError& e) { return e.what(); }

TEST(JobSchema, EmbeddedSchemaIsTheFileInTheTree) {
  EXPECT_EQ(job_schema(), schema_file("job.schema.json"));
  EXPECT_EQ(result_schema(), schema_file("result.schema.json"));
}

// Every default in the schema file appears in the validated empty job, recursively.
void expect_defaults(const json& schema, const json& filled, const std::string& where) {
  if (!schema.contains("properties")) return;
  for (auto it = schema["properties"].begin(); it != schema["properties"].end(); ++it) {
    const std::string path = where + "/" + it.key();
    if (!it->contains("default")) {
      EXPECT_FALSE(filled.contains(it.key())) << path << " has no default and must stay absent";
      continue;
    }
    ASSERT_TRUE(filled.contains(it.key())) << path;
    if ((*it)["default"].is_object()) {
      expect_defaults(*it, filled[it.key()], path);
    } else if ((*it)["default"].is_number()) {
      EXPECT_DOUBLE_EQ(filled[it.key()].get<double>(), (*it)["default"].get<double>()) << path;
    } else {
      EXPECT_EQ(filled[it.key()], (*it)["default"]) << path;
    }
  }
}

TEST(JobSchema, EmptyJobGetsEveryDefault) {
  const json filled = validate_job(json::object());
  expect_defaults(schema_file("job.schema.json"), filled, "");
  // A few values of the contract (notes/job_fields.md), independent of the schema file.
  EXPECT_EQ(filled["scene"]["kind"], "box");
  EXPECT_EQ(filled["scene"]["size_mm"], json({3.0, 3.0, 3.0}));
  EXPECT_DOUBLE_EQ(filled["scene"]["particle_diameter_mm"].get<double>(), 0.1);
  EXPECT_DOUBLE_EQ(filled["material"]["E_GPa"].get<double>(), 19.7);
  EXPECT_EQ(filled["load"]["kind"], "none");
  EXPECT_DOUBLE_EQ(filled["run"]["dt_safety"].get<double>(), 0.5);
  EXPECT_EQ(filled["limits"]["max_particles"], 50000000);
  EXPECT_FALSE(filled["analysis"].contains("fine_mm"));
}

TEST(JobSchema, GivenValuesAreKeptAndOthersDefaulted) {
  const json filled = validate_job({{"scene", {{"packing", "random"}}}, {"seed", 7}});
  EXPECT_EQ(filled["scene"]["packing"], "random");
  EXPECT_EQ(filled["seed"], 7);
  EXPECT_EQ(filled["scene"]["kind"], "box");
}

// Every field documents itself; every object is closed; ranges match the contract.
void expect_documented(const json& schema, const std::string& where) {
  if (schema.value("type", json()) == "object") {
    EXPECT_EQ(schema.value("additionalProperties", json(true)), json(false)) << where;
  }
  if (!schema.contains("properties")) return;
  for (auto it = schema["properties"].begin(); it != schema["properties"].end(); ++it) {
    const std::string path = where + "/" + it.key();
    EXPECT_TRUE(it->contains("description")) << path;
    // Optional by design: the analysis windows, and the band radii whose default depends on the
    // cylinder (engine/api/bands.h).
    const bool optional_window =
        it.key() == "fine_mm" || it.key() == "inter_mm" || it.key() == "bands_mm";
    EXPECT_TRUE(it->contains("default") || optional_window) << path;
    expect_documented(*it, path);
  }
}

TEST(JobSchema, EveryFieldHasDescriptionAndDefault) {
  expect_documented(job_schema(), "");
}

TEST(JobSchema, ValidationIsIdempotent) {
  const json once = validate_job({{"name", "x"}, {"run", {{"t_end_us", 3}}}});
  EXPECT_EQ(validate_job(once), once);
}

TEST(JobSchema, NumberFieldsAreStoredAsDoubles) {
  const json filled = validate_job({{"run", {{"t_end_us", 10}}}, {"scene", {{"size_mm", {1, 2, 3}}}}});
  EXPECT_TRUE(filled["run"]["t_end_us"].is_number_float());
  EXPECT_TRUE(filled["scene"]["size_mm"][2].is_number_float());
  EXPECT_TRUE(filled["seed"].is_number_integer());
}

TEST(JobSchema, UnknownTopLevelFieldNamesTheKeyAndSuggests) {
  const InputError e = rejected({{"nmae", "cube"}});
  EXPECT_EQ(e.pointer(), "/nmae");
  EXPECT_NE(message(e).find("unknown field \"nmae\""), std::string::npos) << message(e);
  EXPECT_NE(message(e).find("did you mean \"name\""), std::string::npos) << message(e);
}

TEST(JobSchema, UnknownNestedFieldNamesTheKey) {
  const InputError e = rejected({{"scene", {{"kind", "box"}, {"crack_depth", 0.5}}}});
  EXPECT_EQ(e.pointer(), "/scene/crack_depth");
  EXPECT_NE(message(e).find("crack_depth"), std::string::npos) << message(e);
  EXPECT_NE(message(e).find("in scene"), std::string::npos) << message(e);
  EXPECT_NE(message(e).find("particle_diameter_mm"), std::string::npos) << "lists allowed fields: " << message(e);
}

TEST(JobSchema, OutOfRangeNamesFieldValueAndRange) {
  const InputError e = rejected({{"scene", {{"particle_diameter_mm", -0.5}}}});
  EXPECT_EQ(e.pointer(), "/scene/particle_diameter_mm");
  const std::string m = message(e);
  EXPECT_NE(m.find("scene.particle_diameter_mm"), std::string::npos) << m;
  EXPECT_NE(m.find("-0.5"), std::string::npos) << m;
  EXPECT_NE(m.find("> 0"), std::string::npos) << m;
  EXPECT_NE(m.find("<= 1000"), std::string::npos) << m;
  EXPECT_NE(m.find("(mm)"), std::string::npos) << m;
}

TEST(JobSchema, UpperBoundIsChecked) {
  const InputError e = rejected({{"material", {{"nu", 0.5}}}});
  EXPECT_EQ(e.pointer(), "/material/nu");
  EXPECT_NE(message(e).find("<= 0.499"), std::string::npos) << message(e);
}

TEST(JobSchema, ExclusiveMinimumRejectsTheBound) {
  EXPECT_EQ(rejected({{"material", {{"restitution", 0}}}}).pointer(), "/material/restitution");
  EXPECT_NO_THROW(validate_job({{"material", {{"restitution", 1}}}}));
}

TEST(JobSchema, ArrayItemOutOfRangeHasItsIndex) {
  const InputError e = rejected({{"scene", {{"size_mm", {3, -1, 3}}}}});
  EXPECT_EQ(e.pointer(), "/scene/size_mm/1");
  EXPECT_NE(message(e).find("scene.size_mm[1]"), std::string::npos) << message(e);
}

TEST(JobSchema, BandRadiiAreOptionalNumbers) {
  EXPECT_FALSE(validate_job(json::object())["analysis"].contains("bands_mm"));
  EXPECT_EQ(validate_job({{"analysis", {{"bands_mm", {30, 50}}}}})["analysis"]["bands_mm"],
            json::parse("[30.0, 50.0]"));
  EXPECT_EQ(rejected({{"analysis", {{"bands_mm", {30, -5}}}}}).pointer(), "/analysis/bands_mm/1");
  EXPECT_EQ(rejected({{"analysis", {{"bands_mm", 30}}}}).pointer(), "/analysis/bands_mm");
}

TEST(JobSchema, WrongTypeNamesExpectedType) {
  const InputError e = rejected({{"scene", {{"particle_diameter_mm", "0.1"}}}});
  EXPECT_EQ(e.pointer(), "/scene/particle_diameter_mm");
  EXPECT_NE(message(e).find("must be a number"), std::string::npos) << message(e);
  EXPECT_NE(message(e).find("\"0.1\""), std::string::npos) << message(e);
}

TEST(JobSchema, ScalarWhereArrayExpected) {
  const InputError e = rejected({{"analysis", {{"fine_mm", 3.0}}}});
  EXPECT_EQ(e.pointer(), "/analysis/fine_mm");
  EXPECT_NE(message(e).find("an array of 2 numbers"), std::string::npos) << message(e);
}

// DESIGN §7 writes a cube's edge as one number ("size_mm": 3.0); parse_scene makes it [x, y, z].
TEST(JobSchema, SizeIsOneEdgeOrThree) {
  EXPECT_EQ(validate_job({{"scene", {{"size_mm", 3.0}}}})["scene"]["size_mm"], 3.0);
  EXPECT_EQ(rejected({{"scene", {{"size_mm", -3.0}}}}).pointer(), "/scene/size_mm");
  const InputError e = rejected({{"scene", {{"size_mm", "3"}}}});
  EXPECT_EQ(e.pointer(), "/scene/size_mm");
  EXPECT_NE(message(e).find("a number or an array"), std::string::npos) << message(e);
}

TEST(JobSchema, CrackFieldsHaveDefaultsAndRanges) {
  const json filled = validate_job({{"scene", {{"kind", "crack_cube"}}}});
  EXPECT_EQ(filled["scene"]["crack"]["depth_fraction"], 0.5);
  EXPECT_EQ(filled["scene"]["crack"]["width_mm"], 1.0);
  EXPECT_EQ(filled["load"]["P_app_MPa"], 5.0);
  EXPECT_EQ(filled["load"]["duration_us"], 8.0);
  EXPECT_EQ(filled["load"]["p0"], 0.0);
  EXPECT_EQ(filled["load"]["returning_compressive"], false);
  EXPECT_EQ(filled["load"]["returning_tensile"], false);
  EXPECT_EQ(rejected({{"scene", {{"crack", {{"depth_fraction", 1.2}}}}}}).pointer(),
            "/scene/crack/depth_fraction");
  EXPECT_EQ(rejected({{"load", {{"p0", 1.5}}}}).pointer(), "/load/p0");
}

TEST(JobSchema, IntegerFieldRejectsFraction) {
  const InputError e = rejected({{"seed", 1.5}});
  EXPECT_EQ(e.pointer(), "/seed");
  EXPECT_NE(message(e).find("integer"), std::string::npos) << message(e);
}

TEST(JobSchema, BadEnumListsAllowedValues) {
  const InputError e = rejected({{"scene", {{"packing", "hcp"}}}});
  EXPECT_EQ(e.pointer(), "/scene/packing");
  EXPECT_NE(message(e).find("\"hcp\""), std::string::npos) << message(e);
  EXPECT_NE(message(e).find("\"fcc\""), std::string::npos) << message(e);
  EXPECT_NE(message(e).find("\"random\""), std::string::npos) << message(e);
}

TEST(JobSchema, WrongArrayLength) {
  const InputError e = rejected({{"scene", {{"size_mm", {3, 3}}}}});
  EXPECT_EQ(e.pointer(), "/scene/size_mm");
  EXPECT_NE(message(e).find("2 items"), std::string::npos) << message(e);
}

TEST(JobSchema, SectionOfWrongType) {
  const InputError e = rejected({{"run", 5}});
  EXPECT_EQ(e.pointer(), "/run");
  EXPECT_NE(message(e).find("must be an object"), std::string::npos) << message(e);
}

TEST(JobSchema, JobMustBeAnObject) {
  EXPECT_EQ(rejected(json::array()).pointer(), "/");
}

TEST(JobSchema, DtSafetyAboveOneNeedsUnsafe) {
  const InputError e = rejected({{"run", {{"dt_safety", 2}}}});
  EXPECT_EQ(e.pointer(), "/run/dt_safety");
  EXPECT_NE(message(e).find("unsafe"), std::string::npos) << message(e);
  EXPECT_NO_THROW(validate_job({{"unsafe", true}, {"run", {{"dt_safety", 2}}}}));
  EXPECT_EQ(rejected({{"unsafe", true}, {"run", {{"dt_safety", 11}}}}).pointer(), "/run/dt_safety");
}

TEST(JobSchema, WindowMustBeIncreasing) {
  EXPECT_NO_THROW(validate_job({{"analysis", {{"fine_mm", {0.1, 0.5}}}}}));
  EXPECT_EQ(rejected({{"analysis", {{"inter_mm", {0.5, 0.1}}}}}).pointer(), "/analysis/inter_mm");
}

TEST(JobSchema, BoreholeNarrowerThanCylinder) {
  json job = {{"scene", {{"kind", "cylinder"}, {"diameter_mm", 10}, {"hole_diameter_mm", 10}}}};
  EXPECT_EQ(rejected(job).pointer(), "/scene/hole_diameter_mm");
  job["scene"]["hole_diameter_mm"] = 2;
  EXPECT_NO_THROW(validate_job(job));
}

TEST(JobHash, IndependentOfKeyOrder) {
  const json a = json::parse(R"({"name":"a","scene":{"packing":"random","kind":"box"},"seed":3})");
  const json b = json::parse(R"({"seed":3,"scene":{"kind":"box","packing":"random"},"name":"a"})");
  EXPECT_EQ(job_hash(validate_job(a)), job_hash(validate_job(b)));
}

TEST(JobHash, SameForIntegerAndDecimalSpelling) {
  const json a = json::parse(R"({"run":{"t_end_us":10}})");
  const json b = json::parse(R"({"run":{"t_end_us":10.0}})");
  EXPECT_EQ(job_hash(validate_job(a)), job_hash(validate_job(b)));
}

TEST(JobHash, ChangesWithAnyField) {
  const std::string base = job_hash(validate_job(json::object()));
  EXPECT_NE(job_hash(validate_job({{"seed", 2}})), base);
  EXPECT_NE(job_hash(validate_job({{"material", {{"nu", 0.21}}}})), base);
}

TEST(JobHash, SixteenHexDigits) {
  const std::string h = job_hash(validate_job(json::object()));
  ASSERT_EQ(h.size(), 16u);
  EXPECT_EQ(h.find_first_not_of("0123456789abcdef"), std::string::npos) << h;
}

TEST(JobSchema, SubschemaLookup) {
  const json* s = job_subschema("/scene/size_mm/0");
  ASSERT_NE(s, nullptr);
  EXPECT_EQ((*s)["type"], "number");
  EXPECT_EQ(job_subschema("/scene/nonexistent"), nullptr);
}

}  // namespace
}  // namespace brisance
