#pragma once
// A small weighted Levenberg-Marquardt least-squares solver (Marquardt's diagonal scaling) and
// the parameter covariance (J^T W J)^-1 scaled by the residual variance. Residuals are passed
// already weighted, r_k = (y_k - model_k) / s_k, so W is the identity here.
#include <Eigen/Dense>
#include <functional>

namespace grainbridge::calibration {

struct LeastSquaresProblem {
  std::function<Eigen::VectorXd(const Eigen::VectorXd& p)> residuals;
  // d r / d p; left empty, forward differences are used.
  std::function<Eigen::MatrixXd(const Eigen::VectorXd& p)> jacobian;
};

struct LevenbergMarquardtOptions {
  int max_iterations = 500;
  double relative_tolerance = 1e-12;  // on the decrease of chi^2 and on the step
  double initial_damping = 1e-3;
};

struct LevenbergMarquardtResult {
  Eigen::VectorXd parameters;
  double chi_square = 0.0;  // sum of squared weighted residuals
  int iterations = 0;
  bool converged = false;
};

LevenbergMarquardtResult levenberg_marquardt(const LeastSquaresProblem& problem, Eigen::VectorXd start,
                                             const LevenbergMarquardtOptions& options = {});

Eigen::MatrixXd forward_difference_jacobian(const std::function<Eigen::VectorXd(const Eigen::VectorXd&)>& f,
                                            const Eigen::VectorXd& p);

// Covariance of the parameters from the Jacobian of the weighted residuals at the optimum:
// (J^T J)^-1 chi^2 / (n - p).
Eigen::MatrixXd parameter_covariance(const Eigen::MatrixXd& jacobian, double chi_square);

// Two-sided 95 % quantile of Student's t with `dof` degrees of freedom (tabulated up to 10,
// Cornish-Fisher series beyond, within 2e-4).
double student_t_95(int dof);

}  // namespace grainbridge::calibration
