#include <gtest/gtest.h>

#include "engine/common/error.h"
#include "engine/scene/scene_builder.h"
#include "tests/scene/scene_fixtures.h"

namespace brisance {
namespace {

TEST(EstimateScene, WithinTwentyPercentOfTheBuiltCounts) {
  nlohmann::json bi = test::box_scene(2.0, 0.1, "random");
  bi["particle_diameter_2_mm"] = 0.15;
  nlohmann::json tight = test::box_scene(2.0, 0.1, "random");
  tight["bond_tolerance"] = 0.1;
  const std::vector<nlohmann::json> scenes = {test::box_scene(2.0, 0.1, "fcc"),
                                              test::box_scene(2.0, 0.1, "random"),
                                              test::box_scene(0.5, 0.1, "fcc"),
                                              bi,
                                              tight,
                                              test::cylinder_scene(20.0, 10.0, 4.0, 0.5, "random"),
                                              test::cylinder_scene(10.0, 10.0, 0.0, 0.4, "fcc")};
  for (const auto& scene : scenes) {
    SCOPED_TRACE(scene.dump());
    SceneSummary s;
    build_scene(scene, Material{}, 1, &s);
    const SceneEstimate e = estimate_scene(scene);
    EXPECT_NEAR(static_cast<double>(e.particles), static_cast<double>(s.particles),
                0.2 * s.particles);
    EXPECT_NEAR(static_cast<double>(e.beams), static_cast<double>(s.beams), 0.2 * s.beams);
  }
}

/// Runs `f`, expecting an InputError at `pointer` whose message states the allowed range.
template <class F>
void expect_input_error(F&& f, const std::string& pointer) {
  try {
    f();
    ADD_FAILURE() << "no InputError for " << pointer;
  } catch (const InputError& e) {
    EXPECT_EQ(e.pointer(), pointer) << e.what();
    EXPECT_NE(std::string(e.what()).find("allowed"), std::string::npos) << e.what();
  }
}

TEST(SceneErrors, BadInputNamesTheField) {
  const auto build = [](const nlohmann::json& s) { return [s] { build_scene(s, Material{}, 1); }; };
  const auto estimate = [](const nlohmann::json& s) { return [s] { estimate_scene(s); }; };

  auto big = test::box_scene(3.0, 5.0, "random");
  expect_input_error(build(big), "/scene/particle_diameter_mm");
  auto neg = test::box_scene(3.0, 0.1, "fcc");
  neg["size_mm"][1] = -1.0;
  expect_input_error(build(neg), "/scene/size_mm/1");
  expect_input_error(estimate(neg), "/scene/size_mm/1");
  expect_input_error(build(test::cylinder_scene(20.0, 10.0, 20.0, 0.5, "fcc")),
                     "/scene/hole_diameter_mm");
  expect_input_error(build(test::cylinder_scene(20.0, 10.0, -1.0, 0.5, "fcc")),
                     "/scene/hole_diameter_mm");
  expect_input_error(build(test::cylinder_scene(20.0, 10.0, 19.5, 0.5, "fcc")),
                     "/scene/particle_diameter_mm");
  expect_input_error(build(test::cylinder_scene(-20.0, 10.0, 0.0, 0.5, "fcc")),
                     "/scene/diameter_mm");
  auto d0 = test::box_scene(3.0, 0.0, "fcc");
  expect_input_error(build(d0), "/scene/particle_diameter_mm");
  auto tol = test::box_scene(3.0, 0.1, "fcc");
  tol["bond_tolerance"] = 1.5;
  expect_input_error(build(tol), "/scene/bond_tolerance");
  auto width = test::box_scene(3.0, 0.1, "fcc");
  width["beam_width_factor"] = 0.0;
  expect_input_error(build(width), "/scene/beam_width_factor");
  auto fcc_bi = test::box_scene(3.0, 0.1, "fcc");
  fcc_bi["particle_diameter_2_mm"] = 0.2;
  expect_input_error(build(fcc_bi), "/scene/particle_diameter_2_mm");
  auto packing = test::box_scene(3.0, 0.1, "hexagonal");
  expect_input_error(build(packing), "/scene/packing");
  auto kind = test::box_scene(3.0, 0.1, "fcc");
  kind["kind"] = "sphere";
  expect_input_error(build(kind), "/scene/kind");
  auto huge = test::box_scene(1e4, 0.001, "fcc");
  expect_input_error(build(huge), "/scene/particle_diameter_mm");
}

TEST(SceneErrors, MissingOrMistypedFieldIsNamed) {
  auto missing = test::box_scene(3.0, 0.1, "fcc");
  missing.erase("bond_tolerance");
  try {
    build_scene(missing, Material{}, 1);
    ADD_FAILURE();
  } catch (const InputError& e) {
    EXPECT_EQ(e.pointer(), "/scene/bond_tolerance");
  }
  auto typed = test::box_scene(3.0, 0.1, "fcc");
  typed["size_mm"] = "3";
  try {
    build_scene(typed, Material{}, 1);
    ADD_FAILURE();
  } catch (const InputError& e) {
    EXPECT_EQ(e.pointer(), "/scene/size_mm");
  }
}

}  // namespace
}  // namespace brisance
