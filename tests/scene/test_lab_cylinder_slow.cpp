// The thesis's lab cylinder at its own resolution (Papers I–III): Ø140 × 280 mm, Ø10 mm
// borehole, 3 mm (mono) and 2 + 3 mm (bidisperse) particles. Seconds each, hence "Slow".
#include <gtest/gtest.h>

#include <cstdio>

#include "engine/scene/scene_builder.h"
#include "tests/scene/scene_fixtures.h"

namespace brisance {
namespace {

TEST(LabCylinderSlow, MonoAndBidisperseDepositions) {
  nlohmann::json mono = test::cylinder_scene(140.0, 280.0, 10.0, 3.0, "random");
  nlohmann::json bi = mono;
  bi["particle_diameter_mm"] = 2.0;
  bi["particle_diameter_2_mm"] = 3.0;
  for (const auto& scene : {mono, bi}) {
    SceneSummary s;
    const Model m = build_scene(scene, Material{}, 1, &s);
    RecordProperty("summary", s.to_json().dump());
    std::printf("%s\n", s.to_json().dump().c_str());
    EXPECT_GE(s.packing_fraction, 0.55);
    EXPECT_GE(s.beams_per_particle, 8.0);
    EXPECT_LE(s.beams_per_particle, 20.0);
    const SceneEstimate e = estimate_scene(scene);
    EXPECT_NEAR(static_cast<double>(e.particles), static_cast<double>(s.particles),
                0.2 * s.particles);
    EXPECT_NEAR(static_cast<double>(e.beams), static_cast<double>(s.beams), 0.2 * s.beams);
    EXPECT_EQ(m.particles.size(), s.particles);
  }
}

}  // namespace
}  // namespace brisance
