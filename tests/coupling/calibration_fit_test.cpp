#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "coupling/calibration/cohesion_fit.hpp"
#include "coupling/calibration/levenberg_marquardt.hpp"
#include "coupling/calibration/mu_i_fit.hpp"

using namespace grainbridge::calibration;

namespace {

const MuI paper_law{0.38, 0.64, 0.279};

// Cells drawn from tau = mu(I) P + c, I log-uniform on [0.01, 2], P uniform on [50, 500] Pa,
// with Gaussian noise of `relative_noise` times the noise-free tau as the block error.
Cells synthetic_cells(int n, double relative_noise, unsigned seed, double cohesion = 0.0) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> log_i(std::log(0.01), std::log(2.0));
  std::uniform_real_distribution<double> pressure(50.0, 500.0);
  std::normal_distribution<double> unit(0.0, 1.0);
  Cells cells;
  for (int k = 0; k < n; ++k) {
    CellSample c;
    c.inertial_number = std::exp(log_i(rng));
    c.pressure = pressure(rng);
    const double tau = paper_law(c.inertial_number) * c.pressure + cohesion;
    c.shear_stress_error = relative_noise > 0.0 ? relative_noise * tau : 1.0;
    c.shear_stress = tau + relative_noise * tau * unit(rng);
    cells.push_back(c);
  }
  return cells;
}

}  // namespace

TEST(LevenbergMarquardt, FindsTheRosenbrockMinimumFromTheClassicStart) {
  LeastSquaresProblem rosenbrock;
  rosenbrock.residuals = [](const Eigen::VectorXd& p) {
    return Eigen::Vector2d(10.0 * (p[1] - p[0] * p[0]), 1.0 - p[0]).eval();
  };
  const auto result = levenberg_marquardt(rosenbrock, Eigen::Vector2d(-1.2, 1.0));
  EXPECT_TRUE(result.converged);
  EXPECT_NEAR(result.parameters[0], 1.0, 1e-8);
  EXPECT_NEAR(result.parameters[1], 1.0, 1e-8);
  EXPECT_LT(result.chi_square, 1e-16);
}

TEST(LevenbergMarquardt, CovarianceOfAStraightLineFitMatchesTheClosedForm) {
  // y = a + b x on x = 0..9 with alternating residuals +-1: var(b) = s^2 / Sxx exactly.
  Eigen::VectorXd x(10), y(10);
  for (int i = 0; i < 10; ++i) {
    x[i] = i;
    y[i] = 2.0 + 0.5 * i + (i % 2 == 0 ? 1.0 : -1.0);
  }
  LeastSquaresProblem line;
  line.residuals = [&](const Eigen::VectorXd& p) {
    return (y.array() - p[0] - p[1] * x.array()).matrix().eval();
  };
  const auto result = levenberg_marquardt(line, Eigen::Vector2d(0.0, 0.0));
  const Eigen::MatrixXd j = forward_difference_jacobian(line.residuals, result.parameters);
  const Eigen::MatrixXd cov = parameter_covariance(j, result.chi_square);
  const double sxx = 82.5;  // sum (x - 4.5)^2
  EXPECT_NEAR(cov(1, 1), result.chi_square / 8.0 / sxx, 1e-6 * cov(1, 1));
}

TEST(StudentT, MatchesTabulatedQuantiles) {
  EXPECT_NEAR(student_t_95(5), 2.5706, 1e-4);
  EXPECT_NEAR(student_t_95(11), 2.200985, 2e-4);
  EXPECT_NEAR(student_t_95(15), 2.131450, 2e-4);
  EXPECT_NEAR(student_t_95(30), 2.0423, 1e-4);
  EXPECT_NEAR(student_t_95(100000), 1.95996, 1e-4);
}

TEST(MuIFit, RecoversThePaperLawWithinItsIntervals) {
  const auto fit = fit_mu_i(synthetic_cells(400, 0.03, 12345));
  EXPECT_TRUE(fit.converged);
  EXPECT_NEAR(fit.mu_s.value, 0.38, fit.mu_s.half_width_95);
  EXPECT_NEAR(fit.mu_2.value, 0.64, fit.mu_2.half_width_95);
  EXPECT_NEAR(fit.I_0.value, 0.279, fit.I_0.half_width_95);
  EXPECT_GT(fit.mu_s.half_width_95, 0.0);
  EXPECT_LT(fit.I_0.half_width_95, 0.1);
  // the misfit in mu is the injected 3 % relative noise
  EXPECT_NEAR(fit.residual_rms_mu, 0.03 * 0.5, 0.01);
}

TEST(MuIFit, IsExactWithoutNoiseFromAPoorStart) {
  auto cells = synthetic_cells(50, 0.0, 7);
  const auto fit = fit_mu_i(cells);
  EXPECT_NEAR(fit.mu_s.value, 0.38, 1e-7);
  EXPECT_NEAR(fit.mu_2.value, 0.64, 1e-7);
  EXPECT_NEAR(fit.I_0.value, 0.279, 1e-7);
  EXPECT_LT(fit.residual_rms_mu, 1e-9);
}

TEST(MuIFit, IntervalsShrinkAsOneOverSquareRootOfCellCount) {
  const auto small = fit_mu_i(synthetic_cells(400, 0.03, 99));
  const auto large = fit_mu_i(synthetic_cells(1600, 0.03, 99));
  EXPECT_NEAR(small.mu_s.half_width_95 / large.mu_s.half_width_95, 2.0, 0.3);
  EXPECT_NEAR(small.mu_2.half_width_95 / large.mu_2.half_width_95, 2.0, 0.3);
  EXPECT_NEAR(small.I_0.half_width_95 / large.I_0.half_width_95, 2.0, 0.3);
}

TEST(MuIFit, KeepsTheConstraintsOnDataThatPushAgainstThem) {
  // Flat friction: mu_2 -> mu_s, the reparameterisation keeps 0 < mu_s < mu_2 and I_0 > 0.
  Cells cells = synthetic_cells(100, 0.0, 3);
  for (auto& c : cells) c.shear_stress = 0.4 * c.pressure;
  const auto fit = fit_mu_i(cells);
  EXPECT_GT(fit.law.mu_s, 0.0);
  EXPECT_GE(fit.law.mu_2, fit.law.mu_s);  // mu_2 - mu_s = exp(.) may round to zero, never below
  EXPECT_GT(fit.law.I_0, 0.0);
  EXPECT_NEAR(fit.law(0.01), 0.4, 1e-4);
  EXPECT_NEAR(fit.law(2.0), 0.4, 1e-4);
}

TEST(CohesionFit, RecoversAKnownCohesionExactlyWithoutNoise) {
  const double sigma_star = grainbridge::capillary_stress_scale(0.073, 2.0e-3);
  const double c = 0.3 * sigma_star;
  const auto fit = fit_cohesion(synthetic_cells(80, 0.0, 5, c), paper_law, sigma_star);
  EXPECT_NEAR(fit.c.value, c, 1e-10 * c);
  EXPECT_NEAR(fit.kappa_c.value, 0.3, 1e-12);
  EXPECT_LT(fit.c.half_width_95, 1e-9);
  EXPECT_EQ(fit.cells, 80);
}

TEST(CohesionFit, IntervalCoversTheTrueCohesionWithNoise) {
  const double c = 20.0;
  const auto fit = fit_cohesion(synthetic_cells(300, 0.02, 11, c), paper_law, 50.0);
  EXPECT_NEAR(fit.c.value, c, fit.c.half_width_95);
  EXPECT_NEAR(fit.kappa_c.half_width_95, fit.c.half_width_95 / 50.0, 1e-12);
}

TEST(CapillaryCohesion, EqualsTheFittedCohesionForStressesThatSatisfyEffectiveStress) {
  // Contact stress obeys the dry law tau_cont = mu(I) P_cont along a shear direction at angle
  // alpha; the capillary stress is tensile and co-axial, built so that
  // tau_cap - mu(I) P_cap = c (Badetti 2018). Total tau - mu(I) P then equals c as well.
  const double c = 15.0;
  Cells cells = synthetic_cells(60, 0.0, 21);
  for (std::size_t k = 0; k < cells.size(); ++k) {
    auto& cell = cells[k];
    const double alpha = 0.1 * static_cast<double>(k);
    const double mu = paper_law(cell.inertial_number);
    const double p_cont = cell.pressure;
    const double p_cap = -5.0 - 0.1 * static_cast<double>(k);
    const double tau_cap = c + mu * p_cap;
    const double tau_cont = mu * p_cont;
    auto in_plane = [alpha](double p, double tau) {
      return PlaneStress{p + tau * std::cos(2 * alpha), p - tau * std::cos(2 * alpha),
                         tau * std::sin(2 * alpha)};
    };
    cell.capillary = in_plane(p_cap, tau_cap);
    const PlaneStress contact = in_plane(p_cont, tau_cont);
    cell.stress = {contact.xx + cell.capillary.xx, contact.yy + cell.capillary.yy,
                   contact.xy + cell.capillary.xy};
    cell.has_capillary = true;
    cell.pressure = cell.stress.pressure();
    cell.shear_stress = std::hypot(0.5 * (cell.stress.xx - cell.stress.yy), cell.stress.xy);
  }
  const auto from_capillary = capillary_cohesion(cells, paper_law);
  EXPECT_NEAR(from_capillary.value, c, 1e-9);
  EXPECT_NEAR(fit_cohesion(cells, paper_law, 1.0).c.value, c, 1e-9);
}
