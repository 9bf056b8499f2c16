// The per-frame angle statistics, the straight part of the surface, the surface shape, the bed's
// solid-body ratio and the flow-mode decision, on series and fields whose answers are known.
#include "analysis/flow_mode.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "common/error.hpp"

using namespace grainbridge::coarse_grain;
using namespace grainbridge::analysis;

namespace {

constexpr double d = 2.0e-3;
double deg(double r) { return r * 180.0 / std::numbers::pi; }
double rad(double a) { return a * std::numbers::pi / 180.0; }

struct Series {
  std::vector<double> time, angle;
};

// A slumping bed: the slope rises with the drum at omega (deg/s) from 30 to 30 + amplitude and
// drops back within `drop` frames; frames every dt.
Series sawtooth(double omega_deg, double amplitude, double dt, int drop, int frames) {
  Series s;
  double angle = 30.0;
  int dropping = 0;
  for (int k = 0; k < frames; ++k) {
    s.time.push_back(k * dt), s.angle.push_back(angle);
    if (dropping > 0) {
      angle -= amplitude / drop, --dropping;
    } else if ((angle += omega_deg * dt) >= 30.0 + amplitude) {
      dropping = drop;
    }
  }
  return s;
}

Series sine(double amplitude, double period, double dt, int frames) {
  Series s;
  for (int k = 0; k < frames; ++k)
    s.time.push_back(k * dt),
        s.angle.push_back(30.0 + 0.5 * amplitude * std::sin(2 * std::numbers::pi * k * dt / period));
  return s;
}

Polyline sampled(double x0, double x1, double step, const std::function<double(double)>& y) {
  Polyline line;
  const int n = static_cast<int>(std::lround((x1 - x0) / step));
  for (int k = 0; k <= n; ++k) line.emplace_back(x0 + k * step, y(x0 + k * step));
  return line;
}

}  // namespace

TEST(AngleSeries, MeanAndSampleDeviationAreExact) {
  const std::vector<double> t{0, 1, 2, 3}, a{1, 2, 3, 4};
  const auto s = summarise_angle_series(t, a);
  EXPECT_DOUBLE_EQ(s.mean_deg, 2.5);
  EXPECT_NEAR(s.standard_deviation_deg, std::sqrt(5.0 / 3.0), 1e-14);
  EXPECT_NEAR(s.p05_deg, 1.15, 1e-12);  // type-7 quantile: 1 + 0.05 * 3
  EXPECT_NEAR(s.p95_deg, 3.85, 1e-12);
  EXPECT_THROW(summarise_angle_series(std::vector<double>{0.0}, std::vector<double>{1.0}),
               grainbridge::InputError);
  EXPECT_THROW(summarise_angle_series(t, std::vector<double>{1, 2}), grainbridge::InputError);
}

// 15 rpm = 90 deg/s; a 6 deg avalanche every 6/90 s of rise plus 2 frames of fall.
TEST(AngleSeries, ASawtoothGivesItsPeriodAndRisesWithTheDrum) {
  const double dt = 0.002;
  const auto s = sawtooth(90.0, 6.0, dt, 2, 2000);
  const auto stats = summarise_angle_series(s.time, s.angle);
  ASSERT_TRUE(stats.period);
  const double cycle = std::ceil(6.0 / (90.0 * dt)) * dt + 2 * dt;  // rise in whole frames, then the drop
  EXPECT_NEAR(*stats.period, cycle, 0.02 * cycle);
  EXPECT_GT(stats.rising_share, 0.8);
  EXPECT_NEAR(stats.rise_rate, 90.0, 5.0);
  EXPECT_GT(stats.fall_rate, 3.0 * stats.rise_rate);
  EXPECT_NEAR(stats.spread_deg(), 0.9 * 6.0, 0.6);
}

TEST(FlowMode, ASawtoothSlumpsAndAWaveOfTheSameSwingDoesNot) {
  const double dt = 0.005;
  FlowModeInputs in;
  in.rotational_froude = 0.01;
  in.shape = SurfaceShape{33.0, 34.0};
  const auto saw = sawtooth(90.0, 8.0, dt, 2, 1000);
  in.slope_series = summarise_angle_series(saw.time, saw.angle);
  const auto slumping = classify_flow_mode(in);
  EXPECT_EQ(slumping.mode, "slumping") << slumping.reason;
  EXPECT_NE(slumping.reason.find("period"), std::string::npos);

  const auto wave = sine(8.0, 0.1, dt, 1000);
  in.slope_series = summarise_angle_series(wave.time, wave.angle);
  EXPECT_GT(in.slope_series->spread_deg(), 4.0);
  EXPECT_NEAR(in.slope_series->rising_share, 0.5, 0.05);
  const auto rolling = classify_flow_mode(in);
  EXPECT_EQ(rolling.mode, "rolling") << rolling.reason;
  EXPECT_NE(rolling.reason.find("no avalanche cycle"), std::string::npos);
}

TEST(FlowMode, TheFroudeNumberTheBedSpeedAndTheShapeDecideInOrder) {
  FlowModeInputs in;
  in.shape = SurfaceShape{25.0, 40.0};  // head 15 deg steeper than the toe: an S
  in.solid_body_ratio = 0.9;
  in.rotational_froude = 1.2;
  EXPECT_EQ(classify_flow_mode(in).mode, "centrifuging");
  in.rotational_froude = 0.5;
  EXPECT_EQ(classify_flow_mode(in).mode, "cataracting");
  in.rotational_froude = 0.05;
  EXPECT_EQ(classify_flow_mode(in).mode, "cascading");
  in.solid_body_ratio = 0.3;
  EXPECT_EQ(classify_flow_mode(in).mode, "slipping");
  in.solid_body_ratio = 0.9;
  in.shape = SurfaceShape{34.0, 36.0};
  const auto rolling = classify_flow_mode(in);
  EXPECT_EQ(rolling.mode, "rolling");
  EXPECT_NE(rolling.reason.find("no per-frame angles"), std::string::npos);
}

// y' = k x: the local slope rises linearly, so each band's mean slope is atan(k x) averaged over
// the band's stations; the straight part of a line with bent ends is the line.
TEST(SurfaceShape, BandsSitClearOfTheEndsAndTheHeadIsTheHighEnd) {
  const double k = 8.0;  // 1/m
  const auto surface = sampled(-0.04, 0.04, 0.5 * d, [&](double x) { return 0.5 * k * x * x + 0.3 * x; });
  const auto angles = measure_repose_angle(surface, d);
  const auto shape = surface_shape(surface, angles);
  double toe = 0, head = 0;
  int nt = 0, nh = 0;
  for (const auto& s : angles.local) {
    const double share = (s.x - surface.front().x()) / (surface.back().x() - surface.front().x());
    if (share >= 0.10 && share <= 0.35) toe += deg(std::atan(k * s.x + 0.3)), ++nt;
    if (share >= 0.65 && share <= 0.90) head += deg(std::atan(k * s.x + 0.3)), ++nh;
  }
  EXPECT_NEAR(shape.toe_slope_deg, toe / nt, 0.05);
  EXPECT_NEAR(shape.head_slope_deg, head / nh, 0.05);
  EXPECT_GT(shape.curvature_deg(), 10.0);
}

TEST(ReposeAngle, TheStraightPartIsTheLineBetweenBentEnds) {
  const double slope = std::tan(rad(35.0)), x_bend = 0.025;
  const auto bent = [&](double x) {
    const double over = std::max(0.0, std::abs(x) - x_bend);
    return slope * x - std::copysign(40.0 * over * over, x);  // flattens past +-x_bend
  };
  const auto surface = sampled(-0.045, 0.045, 0.5 * d, bent);
  const auto a = measure_repose_angle(surface, d);
  EXPECT_NEAR(a.straight_slope_deg, 35.0, 0.3);
  EXPECT_LT(a.straight_from, -0.6 * x_bend);
  EXPECT_GT(a.straight_to, 0.6 * x_bend);
  EXPECT_GT(a.straight_from, -0.045);
  EXPECT_LT(a.straight_to, 0.045);
}

TEST(SolidBodyRatio, IsOneForABedTurningWithTheDrumAndAHalfAtHalfItsSpeed) {
  Grid g;
  g.spacing = Vec3(d, d, 0.03);
  g.n = {50, 50, 1};
  g.origin = Vec3(-0.05, -0.05, 0.0);
  const double omega = 1.5708;
  std::vector<double> phi(g.size(), 0.6), velocity(3 * g.size(), 0.0);
  const auto surface = sampled(-0.05, 0.05, d, [](double) { return 0.0; });
  for (const double share : {1.0, 0.5}) {
    for (int j = 0; j < g.n[1]; ++j)
      for (int i = 0; i < g.n[0]; ++i) {
        const auto p = g.point(i, j);
        const auto c = g.index(i, j);
        velocity[3 * c] = -share * omega * p.y(), velocity[3 * c + 1] = share * omega * p.x();
      }
    const auto ratio = solid_body_ratio(g, phi, velocity, surface, 0.6, 4 * d, omega);
    ASSERT_TRUE(ratio);
    EXPECT_NEAR(*ratio, share, 1e-12);
  }
  EXPECT_FALSE(solid_body_ratio(g, phi, {}, surface, 0.6, 4 * d, omega));
}
