#include "coupling/calibration/levenberg_marquardt.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace grainbridge::calibration {

Eigen::MatrixXd forward_difference_jacobian(const std::function<Eigen::VectorXd(const Eigen::VectorXd&)>& f,
                                            const Eigen::VectorXd& p) {
  const Eigen::VectorXd r0 = f(p);
  Eigen::MatrixXd j(r0.size(), p.size());
  for (Eigen::Index i = 0; i < p.size(); ++i) {
    Eigen::VectorXd q = p;
    const double h = std::sqrt(std::numeric_limits<double>::epsilon()) * std::max(1.0, std::abs(p[i]));
    q[i] += h;
    j.col(i) = (f(q) - r0) / h;
  }
  return j;
}

namespace {

Eigen::MatrixXd jacobian_at(const LeastSquaresProblem& problem, const Eigen::VectorXd& p) {
  return problem.jacobian ? problem.jacobian(p) : forward_difference_jacobian(problem.residuals, p);
}

bool finite_chi_square(double chi2) { return std::isfinite(chi2); }

}  // namespace

LevenbergMarquardtResult levenberg_marquardt(const LeastSquaresProblem& problem, Eigen::VectorXd p,
                                             const LevenbergMarquardtOptions& options) {
  LevenbergMarquardtResult result;
  Eigen::VectorXd r = problem.residuals(p);
  double chi2 = r.squaredNorm();
  double damping = options.initial_damping;
  for (int it = 1; it <= options.max_iterations; ++it) {
    result.iterations = it;
    const Eigen::MatrixXd j = jacobian_at(problem, p);
    const Eigen::MatrixXd jtj = j.transpose() * j;
    const Eigen::VectorXd gradient = j.transpose() * r;
    bool accepted = false;
    while (!accepted && damping < 1e16) {
      Eigen::MatrixXd a = jtj;
      a.diagonal() += damping * jtj.diagonal().cwiseMax(1e-300);
      const Eigen::VectorXd step = a.ldlt().solve(-gradient);
      const Eigen::VectorXd trial = p + step;
      const Eigen::VectorXd r_trial = problem.residuals(trial);
      const double chi2_trial = r_trial.squaredNorm();
      if (finite_chi_square(chi2_trial) && chi2_trial <= chi2) {
        const double decrease = chi2 - chi2_trial;
        const bool small_step =
            step.norm() <= options.relative_tolerance * (p.norm() + options.relative_tolerance);
        p = trial;
        r = r_trial;
        chi2 = chi2_trial;
        damping = std::max(damping / 10.0, 1e-15);
        accepted = true;
        if (decrease <= options.relative_tolerance * chi2 || small_step || chi2 == 0.0) {
          result.converged = true;
        }
      } else {
        damping *= 10.0;
      }
    }
    if (!accepted) result.converged = gradient.norm() <= 1e-8 * (1.0 + chi2);
    if (result.converged || !accepted) break;
  }
  result.parameters = p;
  result.chi_square = chi2;
  return result;
}

Eigen::MatrixXd parameter_covariance(const Eigen::MatrixXd& jacobian, double chi_square) {
  const auto n = jacobian.rows();
  const auto m = jacobian.cols();
  const double variance =
      n > m ? chi_square / static_cast<double>(n - m) : std::numeric_limits<double>::quiet_NaN();
  const Eigen::MatrixXd jtj = jacobian.transpose() * jacobian;
  return jtj.completeOrthogonalDecomposition().pseudoInverse() * variance;
}

double student_t_95(int dof) {
  static constexpr double table[] = {12.706205, 4.302653, 3.182446, 2.776445, 2.570582,
                                     2.446912,  2.364624, 2.306004, 2.262157, 2.228139};
  if (dof <= 0) return std::numeric_limits<double>::infinity();
  if (dof <= 10) return table[dof - 1];
  const double z = 1.959963984540054;
  const double v = dof;
  const double z3 = z * z * z, z5 = z3 * z * z, z7 = z5 * z * z;
  return z + (z3 + z) / (4 * v) + (5 * z5 + 16 * z3 + 3 * z) / (96 * v * v) +
         (3 * z7 + 19 * z5 + 17 * z3 - 15 * z) / (384 * v * v * v);
}

}  // namespace grainbridge::calibration
