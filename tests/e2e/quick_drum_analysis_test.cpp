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
  // 15 rpm in a 20 d drum (omega^2 R / g = 0.01): a rolling bed that turns with the drum, its
  // per-frame slopes averaging to the slope of the averaged surface.
  const auto& mode = a.at("flow_mode");
  EXPECT_EQ(mode.at("mode"), "rolling") << mode.dump(1);
  EXPECT_GT(mode.at("solid_body_ratio").get<double>(), 0.6);
  const auto& frames = a.at("frame_angles");
  EXPECT_GE(frames.at("time").size(), 15u);
  EXPECT_EQ(frames.at("frames_skipped"), 0);
  const auto& slope = frames.at("statistics").at("surface_slope_deg");
  EXPECT_NEAR(slope.at("mean").get<double>(), a.at("surface_slope_deg").get<double>(), 1.5);
  EXPECT_GT(slope.at("standard_deviation").get<double>(), 0.0);
  EXPECT_EQ(a.count("clusters"), 0u);  // --no-clusters
  std::filesystem::remove_all(dir);
}
