// Each physics verification case of `brisance verify` as its own ctest test.
#include <gtest/gtest.h>

#include "engine/api/verification.h"

namespace {

void expect_case(const std::string& name) {
  const auto results = brisance::run_verification(true, name);
  ASSERT_EQ(results.size(), 1u) << "no verification case named " << name;
  const auto& r = results.front();
  ::testing::Test::RecordProperty("measured", std::to_string(r.measured));
  std::printf("%s: measured %.9g reference %.9g error %.3g tolerance %.3g (%s)\n", r.name.c_str(),
              r.measured, r.reference, r.error, r.tolerance, r.note.c_str());
  EXPECT_TRUE(r.passed) << r.name << ": " << r.quantity << " measured " << r.measured
                        << ", reference " << r.reference << ", error " << r.error
                        << " > tolerance " << r.tolerance << " — " << r.note;
}

}  // namespace

TEST(Verify, StiffnessMatrix) { expect_case("stiffness_matrix"); }
TEST(Verify, Cantilever) { expect_case("cantilever"); }
TEST(Verify, WaveSpeed) { expect_case("wave_speed"); }
TEST(Verify, RigidRotation) { expect_case("rigid_rotation"); }
TEST(Verify, EnergyConservation) { expect_case("energy_conservation"); }
TEST(Verify, BondDamping) { expect_case("bond_damping"); }
TEST(Verify, StabilityLimit) { expect_case("stability_limit"); }
TEST(Verify, DeterminismThreads) { expect_case("determinism_threads"); }
TEST(Verify, Restitution) { expect_case("restitution"); }
TEST(Verify, FractureThreshold) { expect_case("fracture_threshold"); }
TEST(Verify, Fragments) { expect_case("fragments"); }

TEST(Verify, EveryRegisteredCaseHasATest) {
  // Keeps this file and the registry in step: a new case must get a ctest entry above.
  EXPECT_EQ(brisance::verification_cases().size(), 11u);
}
