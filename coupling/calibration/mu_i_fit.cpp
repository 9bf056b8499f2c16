#include "coupling/calibration/mu_i_fit.hpp"

#include <algorithm>
#include <cmath>

#include "common/error.hpp"
#include "coupling/calibration/levenberg_marquardt.hpp"

namespace grainbridge::calibration {

double shear_stress_sigma(const CellSample& cell) {
  return std::isfinite(cell.shear_stress_error) && cell.shear_stress_error > 0.0 ? cell.shear_stress_error
                                                                                 : 1.0;
}

namespace {

MuI law_from(const Eigen::VectorXd& theta) {
  const double mu_s = std::exp(theta[0]);
  return {mu_s, mu_s + std::exp(theta[1]), std::exp(theta[2])};
}

// d r_k / d(mu_s, mu_2, I_0) for r_k = (tau_k - mu(I_k) P_k) / s_k.
Eigen::MatrixXd physical_jacobian(const Cells& cells, const MuI& law) {
  Eigen::MatrixXd j(cells.size(), 3);
  for (std::size_t k = 0; k < cells.size(); ++k) {
    const auto& c = cells[k];
    const double i = c.inertial_number;
    const double scale = -c.pressure / shear_stress_sigma(c);
    j(k, 0) = scale * law.I_0 / (law.I_0 + i);
    j(k, 1) = scale * i / (law.I_0 + i);
    j(k, 2) = scale * -(law.mu_2 - law.mu_s) * i / ((law.I_0 + i) * (law.I_0 + i));
  }
  return j;
}

Eigen::VectorXd residuals(const Cells& cells, const MuI& law) {
  Eigen::VectorXd r(cells.size());
  for (std::size_t k = 0; k < cells.size(); ++k) {
    const auto& c = cells[k];
    r[k] = (c.shear_stress - law(c.inertial_number) * c.pressure) / shear_stress_sigma(c);
  }
  return r;
}

double quantile(std::vector<double> v, double q) {
  std::sort(v.begin(), v.end());
  return v[static_cast<std::size_t>(q * static_cast<double>(v.size() - 1))];
}

Eigen::VectorXd starting_point(const Cells& cells) {
  std::vector<double> mu, inertial;
  for (const auto& c : cells) {
    mu.push_back(c.mu());
    inertial.push_back(c.inertial_number);
  }
  const double mu_s = std::max(quantile(mu, 0.05), 0.01);
  const double mu_2 = std::max(quantile(mu, 0.95), mu_s) + 0.05;
  return Eigen::Vector3d(std::log(mu_s), std::log(mu_2 - mu_s), std::log(quantile(inertial, 0.5)));
}

}  // namespace

double mu_residual_rms(const Cells& cells, const MuI& law, double cohesion) {
  double sum = 0.0;
  for (const auto& c : cells) {
    const double d = (c.shear_stress - cohesion) / c.pressure - law(c.inertial_number);
    sum += d * d;
  }
  return cells.empty() ? 0.0 : std::sqrt(sum / static_cast<double>(cells.size()));
}

DryFit fit_mu_i(const Cells& cells, int max_iterations) {
  if (cells.size() < 4)
    throw RunError("mu(I) fit needs at least 4 selected cells, got " + std::to_string(cells.size()));
  LeastSquaresProblem problem;
  problem.residuals = [&](const Eigen::VectorXd& theta) { return residuals(cells, law_from(theta)); };
  problem.jacobian = [&](const Eigen::VectorXd& theta) {
    const MuI law = law_from(theta);
    Eigen::Matrix3d chain = Eigen::Matrix3d::Zero();  // d(mu_s, mu_2, I_0) / d theta
    chain(0, 0) = law.mu_s;
    chain(1, 0) = law.mu_s;
    chain(1, 1) = law.mu_2 - law.mu_s;
    chain(2, 2) = law.I_0;
    return Eigen::MatrixXd(physical_jacobian(cells, law) * chain);
  };
  LevenbergMarquardtOptions lm_options;
  lm_options.max_iterations = max_iterations;
  const auto lm = levenberg_marquardt(problem, starting_point(cells), lm_options);
  DryFit fit;
  fit.law = law_from(lm.parameters);
  fit.covariance = parameter_covariance(physical_jacobian(cells, fit.law), lm.chi_square);
  const double t = student_t_95(static_cast<int>(cells.size()) - 3);
  const double values[3] = {fit.law.mu_s, fit.law.mu_2, fit.law.I_0};
  Estimate* estimates[3] = {&fit.mu_s, &fit.mu_2, &fit.I_0};
  for (int i = 0; i < 3; ++i) *estimates[i] = {values[i], t * std::sqrt(fit.covariance(i, i))};
  fit.residual_rms_mu = mu_residual_rms(cells, fit.law, 0.0);
  fit.cells = static_cast<int>(cells.size());
  fit.iterations = lm.iterations;
  fit.converged = lm.converged;
  return fit;
}

}  // namespace grainbridge::calibration
