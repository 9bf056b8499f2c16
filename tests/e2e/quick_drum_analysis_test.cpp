// The quick dry drum, shortened to 0.3 s settle + 1 s of rotation at 15 rpm (about a minute on 2
// cores), run, coarse-grained over its steady part and analysed: the surface flow must give a
// dynamic angle of repose and a flowing layer in the range the full case gives (~35 degrees, ~5 d).
#include <cmath>

#include "quick_drum.hpp"

TEST(QuickDrumEndToEnd, DryDrumHasAPlausibleAngleAndFlowingLayer) {
  const auto dir = std::filesystem::temp_directory_path() / ("gb_e2e_quick_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  const auto a = quick_drum::analyse(dir, 0.0, 1.0);
  ASSERT_FALSE(a.empty());
  const double theta = a.at("repose_angle_deg").get<double>();
  const double h_max_d = a.at("h_max_d").get<double>();
  EXPECT_GE(theta, 15.0);
  EXPECT_LE(theta, 50.0);
  EXPECT_TRUE(std::isfinite(h_max_d));
  EXPECT_GE(h_max_d, 2.0);   // a layer of a few diameters, not a skin
  EXPECT_LE(h_max_d, 10.0);  // and not the whole bed (20 d radius, ~28 % fill)
  EXPECT_GE(a.at("interface").size(), 20u);
  std::filesystem::remove_all(dir);
}
