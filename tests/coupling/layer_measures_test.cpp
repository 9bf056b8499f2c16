// The layer quantities calibration measures (coupling/calibration/layer_measures.hpp) on cells
// built with known values: the shape factor of a linear profile and a wall friction coefficient.
#include "coupling/calibration/layer_measures.hpp"

#include <gtest/gtest.h>

#include <cmath>

using namespace grainbridge::calibration;

namespace {

// A rigidly turning bed below y = 0 and, above it, a flowing layer of `rows` cells per column
// moving in -x with u = U (k + 1/2) / rows, U = 0.05 m/s, in row k counted from the base (a linear profile),
// and end-plate forces b = -(2 mu_w P / W) e against the slip e over the plates.
Cells drum_cells(int rows, double mu_w, double depth, double omega = 1.2) {
  Cells cells;
  for (int i = 0; i < 20; ++i)
    for (int j = -10; j < rows; ++j) {
      CellSample c;
      c.x = -0.02 + 0.002 * i;
      c.y = 0.002 * j - 0.03;
      c.solid_fraction = 0.55;
      c.pressure = 50.0 + 10.0 * (rows - j);
      c.distance_to_wall = 0.05;
      if (j < 0) {  // bed: rigid rotation
        c.velocity_x = -omega * c.y;
        c.velocity_y = omega * c.x;
      } else {
        c.flowing = true;
        c.velocity_x = -0.05 * (j + 0.5) / rows;  // as slow as the plates, so their motion matters
        c.velocity_y = 0.0;
        const double slip_x = c.velocity_x + omega * c.y, slip_y = c.velocity_y - omega * c.x;
        const double norm = std::hypot(slip_x, slip_y), scale = 2.0 * mu_w * c.pressure / depth;
        c.boundary_force_x = -scale * slip_x / norm;
        c.boundary_force_y = -scale * slip_y / norm;
      }
      cells.push_back(c);
    }
  return cells;
}

}  // namespace

// <u^2> / <u>^2 over n midpoint samples of a linear profile is 4/3 - 1/(3 n^2) exactly.
TEST(LayerMeasures, ShapeFactorOfALinearProfile) {
  for (int rows : {4, 10}) {
    const auto m = measure_layer(drum_cells(rows, 0.15, 0.01), {0.01, 1.2, 0.0, 2e-3});
    ASSERT_TRUE(m.chi) << rows;
    EXPECT_NEAR(m.chi->value, 4.0 / 3.0 - 1.0 / (3.0 * rows * rows), 1e-12) << rows;
    EXPECT_NEAR(m.chi->half_width_95, 0.0, 1e-12);  // every column alike
    EXPECT_GE(m.chi_columns, 2);
  }
}

// The wall friction recovered from b = 2 mu_w P / W against the slip over the turning plates, for
// either sense of rotation (taken from the bed's rigid motion; the option gives only the rate).
TEST(LayerMeasures, SidewallFrictionAgainstTheTurningPlates) {
  const double depth = 0.01;
  for (double omega : {1.2, -1.2}) {
    const auto m = measure_layer(drum_cells(6, 0.17, depth, omega), {depth, std::abs(omega), 0.0, 2e-3});
    ASSERT_TRUE(m.mu_w) << omega;
    EXPECT_NEAR(m.mu_w->value, 0.17, 1e-12) << omega;
    EXPECT_GT(m.mu_w_cells, 0);
  }
}

TEST(LayerMeasures, WithoutAFlowingLayerNothingIsMeasuredAndTheNotesSayWhy) {
  auto cells = drum_cells(4, 0.15, 0.01);
  for (auto& c : cells) c.flowing = false;
  const auto m = measure_layer(cells, {0.01, 1.2, 0.0, 2e-3});
  EXPECT_FALSE(m.chi);
  EXPECT_FALSE(m.mu_w);
  ASSERT_FALSE(m.notes.empty());
}

TEST(SampleMean, MeanAndStudentInterval) {
  const auto e = sample_mean({1.0, 2.0, 3.0});
  ASSERT_TRUE(e);
  EXPECT_DOUBLE_EQ(e->value, 2.0);
  EXPECT_NEAR(e->half_width_95, 4.302652729911275 * 1.0 / std::sqrt(3.0), 1e-3);  // t(2) s / sqrt(n), s = 1
  EXPECT_FALSE(sample_mean({}));
}
