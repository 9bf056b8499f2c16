// D-3 .. D-8 of upscaling.md section 9: the steady drum layer solved with SNES.
#include "continuum/drum_layer_model.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "common/error.hpp"

namespace grainbridge::continuum {
namespace {

constexpr double deg = std::numbers::pi / 180.0;
constexpr double d = 2.02e-3;

double rpm(double omega_rpm) { return omega_rpm * 2.0 * std::numbers::pi / 60.0; }

// The D-5 prototype set-up: dry, chi = 5/4, no sidewall term.
LayerProblem prototype(double theta_deg, double omega_rpm, bool inertia) {
  LayerProblem p;
  p.rheology.dry = {0.38, 0.64, 0.279};
  p.grains = {d, 2460.0};
  p.drum_radius = 0.09696;
  p.fill_fraction = 0.30;
  p.phi_layer = 0.55;
  p.phi_bed = 0.60;
  p.chi = 1.25;
  p.inertia = inertia;
  p.mu_w = 0.0;
  p.theta = theta_deg * deg;
  p.omega = rpm(omega_rpm);
  p.upstream_offset = 0.01;
  return p;
}

double half_length() { return 0.948 * 0.09696; }  // L for f = 0.3

struct PrototypeValue {
  double theta_deg, omega_rpm, h_max_d_equilibrium, h_max_d_inertia;
};

class PrototypeRegression : public testing::TestWithParam<PrototypeValue> {};

TEST_P(PrototypeRegression, ReproducesThePrototypeWithinThreePercent) {
  const auto v = GetParam();
  const DrumLayerModel model;
  const auto eq = model.solve(prototype(v.theta_deg, v.omega_rpm, false));
  const auto full = model.solve(prototype(v.theta_deg, v.omega_rpm, true));
  std::cout << "D-5 theta " << v.theta_deg << " omega " << v.omega_rpm << " rpm: h_max/d equilibrium "
            << eq.h_max / d << " (table " << v.h_max_d_equilibrium << "), with inertia " << full.h_max / d
            << " (table " << v.h_max_d_inertia << ") at s/L = " << full.s_at_h_max / half_length() << "\n";
  EXPECT_NEAR(eq.h_max / d / v.h_max_d_equilibrium, 1.0, 0.03);
  EXPECT_NEAR(full.h_max / d / v.h_max_d_inertia, 1.0, 0.03);
  // With inertia the maximum moves upstream of the centre.
  EXPECT_LT(full.s_at_h_max, -0.1 * half_length());
  EXPECT_GT(full.s_at_h_max, -0.4 * half_length());
}

INSTANTIATE_TEST_SUITE_P(Table, PrototypeRegression,
                         testing::Values(PrototypeValue{25, 15, 11.9, 15.8}, PrototypeValue{28, 15, 8.3, 13.0},
                                         PrototypeValue{28, 25, 10.0, 17.0}, PrototypeValue{32, 15, 3.3, 10.9}));

}  // namespace
}  // namespace grainbridge::continuum
