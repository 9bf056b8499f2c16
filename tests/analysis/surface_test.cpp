// Free surface, angle of repose and flow depth on synthetic fields whose lines are known exactly.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>
#include <numbers>
#include <vector>

#include "analysis/flow_depth.hpp"
#include "analysis/free_surface.hpp"
#include "analysis/repose_angle.hpp"
#include "common/error.hpp"

using namespace grainbridge::coarse_grain;
using namespace grainbridge::analysis;

namespace {

constexpr double d = 2.02e-3;  // mean diameter (m)
constexpr double phi_bed = 0.6;
constexpr double omega = 1.5708;  // rad/s, 15 rpm
double rad(double deg) { return deg * std::numbers::pi / 180.0; }
double deg(double r) { return r * 180.0 / std::numbers::pi; }

Grid drum_section(double spacing = 0.5 * d) {
  Grid g;
  g.spacing = Vec3(spacing, spacing, 0.03);
  g.n = {static_cast<int>(0.18 / spacing), static_cast<int>(0.18 / spacing), 1};
  g.origin = Vec3(-0.09, -0.09, 0.0);
  return g;
}

using Curve = std::function<double(double)>;

// phi = phi_bed deep in the bed, 0 above, a linear ramp of 4 cells across the surface y = s(x):
// the half-level crossing is exactly s(x) under linear interpolation.
std::vector<double> bed(const Grid& g, const Curve& s) {
  std::vector<double> phi(g.size());
  const double ramp = 4 * g.spacing.y();
  for (int j = 0; j < g.n[1]; ++j)
    for (int i = 0; i < g.n[0]; ++i) {
      const auto p = g.point(i, j);
      phi[g.index(i, j)] = phi_bed * std::clamp(0.5 - (p.y() - s(p.x())) / ramp, 0.0, 1.0);
    }
  return phi;
}

// |eps_dot_s| grows linearly upwards from the interface y = b(x), crossing 10 omega exactly on it.
std::vector<double> sheared_layer(const Grid& g, const Curve& b) {
  std::vector<double> eps(g.size());
  const double critical = 10 * omega;
  for (int j = 0; j < g.n[1]; ++j)
    for (int i = 0; i < g.n[0]; ++i) {
      const auto p = g.point(i, j);
      eps[g.index(i, j)] = -std::max(0.0, critical * (1.0 + (p.y() - b(p.x())) / (2 * d)));
    }
  return eps;
}

}  // namespace

TEST(FreeSurface, FollowsAPlaneTiltedAtAKnownAngle) {
  const Grid g = drum_section();
  const Curve plane = [](double x) { return std::tan(rad(30.0)) * x; };
  const auto surface = extract_free_surface(g, bed(g, plane));
  EXPECT_NEAR(surface.bed_solid_fraction, phi_bed, 1e-12);
  ASSERT_GT(surface.points.size(), 100u);
  for (const auto& p : surface.points) EXPECT_NEAR(p.y(), plane(p.x()), 1e-9);
}

TEST(FreeSurface, IgnoresAParticleFlyingAboveTheBed) {
  const Grid g = drum_section();
  const Curve plane = [](double x) { return std::tan(rad(30.0)) * x; };
  auto phi = bed(g, plane);
  phi[g.index(g.n[0] / 2, g.n[1] - 5)] = phi_bed;  // a dense blob high in one column
  const auto surface = extract_free_surface(g, phi);
  ASSERT_EQ(static_cast<int>(surface.points.size()), g.n[0]);
  for (const auto& p : surface.points) EXPECT_NEAR(p.y(), plane(p.x()), 1e-9);
}

// A steep cohesive surface can rise 5 cells between two columns; it is one surface. A step of 8
// cells (steeper than 80 deg) is a gap, and the longer piece is kept.
TEST(FreeSurface, KeepsAFiveCellStepAndSplitsAtAnEightCellOne) {
  const Grid g = drum_section();
  const double cell = g.spacing.y();
  const auto stepped = [&](double step_cells) {
    return [=](double x) { return std::tan(rad(30.0)) * x + (x > 0.01 ? step_cells * cell : 0.0); };
  };
  const auto whole = extract_free_surface(g, bed(g, stepped(5.0)));
  ASSERT_EQ(static_cast<int>(whole.points.size()), g.n[0]);
  for (const auto& p : whole.points) EXPECT_NEAR(p.y(), stepped(5.0)(p.x()), 1e-9);
  const auto split = extract_free_surface(g, bed(g, stepped(8.0)));
  ASSERT_GT(split.points.size(), 50u);
  EXPECT_LT(static_cast<int>(split.points.size()), g.n[0]);
  EXPECT_LT(split.points.back().x(), 0.01);  // the longer piece: the columns below the step
}

TEST(ReposeAngle, RecoversATiltedPlaneWithinATenthOfADegree) {
  const Grid g = drum_section();
  for (double angle : {20.0, 30.0, 42.0}) {
    const Curve plane = [&](double x) { return 0.01 - std::tan(rad(angle)) * x; };  // falling: either sense
    const auto theta = measure_repose_angle(extract_free_surface(g, bed(g, plane)).points, d);
    EXPECT_NEAR(theta.repose_angle_deg, angle, 0.1);
    EXPECT_NEAR(theta.surface_slope_deg, angle, 0.1);
  }
}

// s(x) = A tanh(x / L): steepest at x = 0 with slope A / L, flatter at the toe and the top. The
// +-2.5 d window lowers the smoothed maximum by (w/L)^2 / 5 relative, 0.04 degree here.
TEST(ReposeAngle, FindsTheMaximumSlopeOfAnSShapedSurface) {
  const Grid g = drum_section();
  const double A = 0.045, L = 0.06;
  const Curve s_curve = [&](double x) { return A * std::tanh(x / L); };
  const auto theta = measure_repose_angle(extract_free_surface(g, bed(g, s_curve)).points, d);
  EXPECT_NEAR(theta.repose_angle_deg, deg(std::atan(A / L)), 0.1);
  EXPECT_NEAR(theta.x_at_maximum, 0.0, d);
  EXPECT_LT(theta.surface_slope_deg, theta.repose_angle_deg - 1.0);  // the mean is below the maximum
}

TEST(FlowDepth, EqualsTheNormalDistanceBetweenParallelLines) {
  const Grid g = drum_section();
  const double slope = std::tan(rad(35.0)), H = 8 * d;
  const Curve surface_line = [&](double x) { return slope * x; };
  const Curve interface_line = [&](double x) { return slope * x - H / std::cos(rad(35.0)); };
  const auto surface = extract_free_surface(g, bed(g, surface_line));
  const auto regions =
      find_flow_regions(g, surface.points, sheared_layer(g, interface_line), {.omega = omega});
  ASSERT_GT(regions.interface.size(), 50u);
  for (const auto& p : regions.interface) EXPECT_NEAR(p.y(), interface_line(p.x()), 1e-9);
  const auto depth = measure_flow_depth(regions.interface, surface.points, d);
  ASSERT_GT(depth.profile.size(), 50u);
  for (const auto& p : depth.profile) EXPECT_NEAR(p.y(), H, 0.1 * d);
  EXPECT_NEAR(depth.h_max, H, 0.1 * d);
}

// Interface y = a x + b, surface y = c x + e: along the interface normal the surface is reached at
// h(x) = sqrt(1 + a^2) ((c - a) x + e - b) / (1 + a c).
TEST(FlowDepth, IsMeasuredPerpendicularToTheLocalInterface) {
  const Grid g = drum_section();
  const double a = std::tan(rad(25.0)), b = -0.03, c = std::tan(rad(35.0)), e = 0.0;
  const Curve surface_line = [&](double x) { return c * x + e; };
  const Curve interface_line = [&](double x) { return a * x + b; };
  const auto surface = extract_free_surface(g, bed(g, surface_line));
  const auto regions =
      find_flow_regions(g, surface.points, sheared_layer(g, interface_line), {.omega = omega});
  const auto depth = measure_flow_depth(regions.interface, surface.points, d);
  ASSERT_GT(depth.profile.size(), 20u);
  double h_max = 0.0;
  for (const auto& p : depth.profile) {
    const double expected = std::sqrt(1 + a * a) * ((c - a) * p.x() + e - b) / (1 + a * c);
    EXPECT_NEAR(p.y(), expected, 0.1 * d);
    h_max = std::max(h_max, expected);
  }
  EXPECT_NEAR(depth.h_max, h_max, 0.1 * d);
}

// An interface that drops (a column run where the layer was read one diameter thick, beside
// columns 15 d deeper) is two pieces: a normal fitted across the jump leans towards the horizontal
// and its ray runs far along a steep surface. Each station measures its own piece's depth.
TEST(FlowDepth, AnInterfaceThatJumpsIsMeasuredPieceByPiece) {
  const double slope = std::tan(rad(55.0)), shallow = 1 * d, deep = 16 * d;
  Polyline surface, interface;
  for (int k = -80; k <= 80; ++k) surface.emplace_back(0.5 * d * k, slope * 0.5 * d * k);
  for (int k = -40; k <= 40; ++k) {  // the surface reaches past each station's normal
    const double x = 0.5 * d * k;
    const double depth = k < 0 ? shallow : deep;
    interface.emplace_back(x, slope * x - depth / std::cos(rad(55.0)));
  }
  const auto depth = measure_flow_depth(interface, surface, d);
  ASSERT_EQ(depth.profile.size(), interface.size());
  for (const auto& p : depth.profile) EXPECT_NEAR(p.y(), p.x() < 0.0 ? shallow : deep, 1e-9 * d) << p.x();
  EXPECT_NEAR(depth.h_max, deep, 1e-9 * d);
  // With the pieces joined the stations near the jump lean and read the layer many times deeper.
  const auto joined = measure_flow_depth(interface, surface, d, {.max_step_slope = 1e9});
  EXPECT_GT(joined.h_max, 2.0 * deep);
}

TEST(FlowRegions, SplitsThePlugFromTheShearBand) {
  const Grid g = drum_section();
  const Curve surface_line = [](double) { return 0.0; };
  auto eps = sheared_layer(g, [](double) { return -10 * d; });
  // A plug: the shear rate falls again within 3 d of the surface.
  for (int j = 0; j < g.n[1]; ++j)
    for (int i = 0; i < g.n[0]; ++i)
      if (g.point(i, j).y() > -3 * d) eps[g.index(i, j)] = -12 * omega;
  const auto regions =
      find_flow_regions(g, extract_free_surface(g, bed(g, surface_line)).points, eps, {.omega = omega});
  ASSERT_FALSE(regions.shear_band_top.empty());
  for (const auto& p : regions.shear_band_top) EXPECT_NEAR(p.y(), -3 * d, g.spacing.y());
  for (const auto& p : regions.interface) EXPECT_NEAR(p.y(), -10 * d, 1e-9);
}

TEST(FlowRegions, RejectsAFieldOfTheWrongSizeAndAMissingRotationRate) {
  const Grid g = drum_section();
  const auto surface = extract_free_surface(g, bed(g, [](double) { return 0.0; })).points;
  EXPECT_THROW(find_flow_regions(g, surface, std::vector<double>(10), {.omega = omega}),
               grainbridge::InputError);
  EXPECT_THROW(find_flow_regions(g, surface, std::vector<double>(g.size()), {.omega = 0.0}),
               grainbridge::InputError);
  EXPECT_THROW(extract_free_surface(g, std::vector<double>(g.size(), 0.0)), grainbridge::InputError);
}

TEST(FlowRegions, IgnoreShearThatStartsDeeperThanTheSkinBelowTheSurface) {
  const Grid g = drum_section();
  auto eps = std::vector<double>(g.size(), 0.0);
  for (int j = 0; j < g.n[1]; ++j)  // a band of high shear 20 d to 25 d deep: noise at a wall
    for (int i = 0; i < g.n[0]; ++i)
      if (g.point(i, j).y() < -20 * d && g.point(i, j).y() > -25 * d) eps[g.index(i, j)] = 30 * omega;
  const auto surface = extract_free_surface(g, bed(g, [](double) { return 0.0; })).points;
  EXPECT_FALSE(find_flow_regions(g, surface, eps, {.omega = omega}).interface.empty());
  EXPECT_TRUE(
      find_flow_regions(g, surface, eps, {.omega = omega, .max_skin_depth = 2 * d}).interface.empty());
}

// A cohesive plug 4 d thick (shear below eps_crit) rides on a shear band down to 10 d, on a 35 deg
// slope. The shear starts below the 2 d skin, so only the velocity tells the plug from a bed over
// noise at a wall: sliding downhill it is part of the layer, turning uphill with the drum it is not.
TEST(FlowRegions, ALayerUnderAPlugThatSlidesDownhillCountsAndOneUnderTheTurningBedDoesNot) {
  const Grid g = drum_section();
  const double slope = std::tan(rad(35.0));
  const Curve surface_line = [&](double x) { return slope * x; };
  const Curve interface_line = [&](double x) { return slope * x - 10 * d / std::cos(rad(35.0)); };
  auto eps = sheared_layer(g, interface_line);
  for (int j = 0; j < g.n[1]; ++j)
    for (int i = 0; i < g.n[0]; ++i)
      if (g.point(i, j).y() > surface_line(g.point(i, j).x()) - 4 * d / std::cos(rad(35.0)))
        eps[g.index(i, j)] = 5 * omega;
  const auto surface = extract_free_surface(g, bed(g, surface_line)).points;
  const Point2 downhill = -Point2(1.0, slope).normalized();
  const auto moving = [&](double speed) {
    std::vector<double> v(3 * g.size());
    for (std::size_t k = 0; k < g.size(); ++k)
      v[3 * k] = speed * downhill.x(), v[3 * k + 1] = speed * downhill.y();
    return v;
  };
  const InterfaceOptions options{.omega = omega, .max_skin_depth = 2 * d};

  const auto sliding = find_flow_regions(g, surface, eps, options, moving(0.1));
  ASSERT_GT(sliding.interface.size(), 50u);
  EXPECT_EQ(sliding.plug_columns, static_cast<int>(sliding.interface.size()));
  EXPECT_EQ(sliding.surface_columns, g.n[0]) << "every column of this grid lies under the surface line";
  for (const auto& p : sliding.interface) EXPECT_NEAR(p.y(), interface_line(p.x()), 1e-9);
  for (const auto& p : sliding.shear_band_top) EXPECT_LT(p.y(), surface_line(p.x()) - 3.5 * d);

  EXPECT_TRUE(find_flow_regions(g, surface, eps, options, moving(-0.1)).interface.empty());
  EXPECT_TRUE(find_flow_regions(g, surface, eps, options).interface.empty());  // no velocity: no plug test
  EXPECT_THROW(find_flow_regions(g, surface, eps, options, std::vector<double>(g.size())),
               grainbridge::InputError);
}

// The bed's solid fraction is the given percentile of the non-empty cells, ranked from 0 (the
// least) to 1 (the most): the 0.9 percentile of eleven values 0.1 .. 1.1 is the tenth, 1.0; empty
// and non-finite cells do not count. A rank over half the cells had passed, the tests giving the
// bed value explicitly.
TEST(FreeSurface, BedSolidFractionIsThePercentileOfTheFilledCells) {
  std::vector<double> phi{0.0, std::numeric_limits<double>::quiet_NaN(), 0.0};
  for (int k = 11; k >= 1; --k) phi.push_back(0.1 * k);
  EXPECT_NEAR(bed_solid_fraction(phi, 0.9), 1.0, 1e-15);
  EXPECT_NEAR(bed_solid_fraction(phi, 0.5), 0.6, 1e-15);
  EXPECT_NEAR(bed_solid_fraction(phi, 0.0), 0.1, 1e-15);
  EXPECT_NEAR(bed_solid_fraction(phi, 1.0), 1.1, 1e-15);
}

// Along the interface normal the flow depth runs to the first crossing of the surface: where the
// normal meets the surface polyline twice (a surface that folds over, or a piece of it above the
// layer), the nearer one counts. The farther one had passed, the tests' surfaces being straight.
TEST(FlowDepth, RunsToTheNearestCrossingOfTheSurface) {
  const Polyline folded{{-1.0, 1.0}, {1.0, 1.0}, {1.0, 3.0}, {-1.0, 3.0}};
  const auto h = ray_crossing(folded, Point2(0.0, 0.0), Point2(0.0, 1.0));
  ASSERT_TRUE(h);
  EXPECT_NEAR(*h, 1.0, 1e-15);
  EXPECT_FALSE(ray_crossing(folded, Point2(0.0, 0.0), Point2(0.0, -1.0)));  // nothing below
}
