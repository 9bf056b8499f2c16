// Fits across runs: theta against C_E, the collapsing lambda, Pearson's r, on data with known answers.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "common/scales.hpp"
#include "coupling/report/fits.hpp"

using namespace grainbridge;
using namespace grainbridge::coupling;
using namespace grainbridge::coupling::report;

TEST(ThetaVersusCE, RecoversAKnownLine) {
  const std::vector<double> c_e{1.87, 2.5, 3.09, 3.72, 4.31, 5.56};
  std::vector<double> theta;
  for (double c : c_e) theta.push_back(21.0 + 3.5 * c);
  const auto line = fit_line_r2(c_e, theta);
  ASSERT_TRUE(line);
  EXPECT_NEAR(line->slope, 3.5, 1e-12);
  EXPECT_NEAR(line->intercept, 21.0, 1e-12);
  EXPECT_NEAR(line->r_squared, 1.0, 1e-12);
}

TEST(ThetaVersusCE, RSquaredOfNoisyDataIsOneMinusResidualOverTotal) {
  const std::vector<double> x{0, 1, 2, 3}, y{0, 2, 1, 3};  // slope 0.8, intercept 0.3
  const auto line = fit_line_r2(x, y);
  ASSERT_TRUE(line);
  EXPECT_NEAR(line->slope, 0.8, 1e-12);
  EXPECT_NEAR(line->intercept, 0.3, 1e-12);
  EXPECT_NEAR(line->r_squared, 1.0 - 1.8 / 5.0, 1e-12);  // residual 1.8, total 5
}

// The paper's grid of gamma and rpm, theta built on its lambda = 12: the fit returns 12.
TEST(LambdaFit, RecoversThePapersLambdaFromAnExactCollapse) {
  std::vector<double> theta, bond, froude;
  for (double gamma : {0.0, 0.0183, 0.0365, 0.073, 0.146})
    for (double rpm : {15.0, 20.0, 25.0}) {
      DrumState s;
      s.omega_rpm = rpm;
      s.surface_tension = gamma;
      const auto n = dimensionless_numbers(s);
      bond.push_back(n.Bo);
      froude.push_back(n.Fr);
      theta.push_back(20.0 + 3.0 * n.C_E);
    }
  const auto fit = fit_lambda(theta, bond, froude);
  ASSERT_TRUE(fit);
  EXPECT_NEAR(fit->lambda, paper_lambda, 1e-9);
  EXPECT_NEAR(fit->line.slope, 3.0, 1e-9);
  EXPECT_NEAR(fit->line.r_squared, 1.0, 1e-12);
}

TEST(LambdaFit, IsUndefinedWhenAllRunsShareOneBondNumber) {
  const std::vector<double> theta{30, 32, 34, 35}, bond{1, 1, 1, 1}, froude{0.1, 0.2, 0.3, 0.35};
  EXPECT_FALSE(fit_lambda(theta, bond, froude));
}

TEST(Pearson, MatchesHandComputedValues) {
  const std::vector<double> x{1, 2, 3, 4, 5};
  EXPECT_NEAR(*pearson(x, std::vector<double>{2, 4, 6, 8, 10}), 1.0, 1e-12);
  EXPECT_NEAR(*pearson(x, std::vector<double>{5, 4, 3, 2, 1}), -1.0, 1e-12);
  // deviations (-2 -1 0 1 2) and (-1 -2 1 0 2): sxy = 8, sxx = syy = 10
  EXPECT_NEAR(*pearson(x, std::vector<double>{2, 1, 4, 3, 5}), 0.8, 1e-12);
  EXPECT_FALSE(pearson(x, std::vector<double>(5, 1.0)));
  EXPECT_FALSE(pearson(std::vector<double>{1, 2}, std::vector<double>{3, 1}));  // -1 from two runs
}
