// The paper's main effect on the quick drum: a liquid steepens the surface flow. The dry drum and
// the wet one (gamma = 0.0365 N/m) each run 1.5 s of rotation (about two minutes each on 2 cores):
// the wet dynamic angle must exceed the dry one by several degrees, both with a flowing layer.
#include "../quick_drum.hpp"

TEST(QuickDrumCohesion, LiquidBridgesSteepenTheSurfaceFlow) {
  const auto dir = std::filesystem::temp_directory_path() / ("gb_e2e_cohesion_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  const auto dry = quick_drum::analyse(dir / "dry", 0.0, 1.5);
  const auto wet = quick_drum::analyse(dir / "wet", 0.0365, 1.5);
  ASSERT_FALSE(dry.empty());
  ASSERT_FALSE(wet.empty());
  const double theta_dry = dry.at("repose_angle_deg").get<double>(),
               theta_wet = wet.at("repose_angle_deg").get<double>();
  EXPECT_GT(theta_wet, theta_dry + 5.0);
  EXPECT_LE(theta_wet, 60.0);
  EXPECT_GT(dry.at("h_max_d").get<double>(), 2.0);
  EXPECT_GT(wet.at("h_max_d").get<double>(), 2.0);
  std::filesystem::remove_all(dir);
}
