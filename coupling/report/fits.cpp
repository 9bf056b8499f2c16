#include "coupling/report/fits.hpp"

#include <Eigen/Dense>
#include <cmath>
#include <vector>

#include "analysis/polyline.hpp"
#include "common/error.hpp"

namespace grainbridge::coupling::report {

namespace {

void check_same_length(std::span<const double> x, std::span<const double> y) {
  if (x.size() != y.size()) throw InputError("fit: the two series differ in length");
}

double mean(std::span<const double> v) {
  double s = 0.0;
  for (double x : v) s += x;
  return s / static_cast<double>(v.size());
}

double sum_of_squares_about_mean(std::span<const double> v) {
  const double m = mean(v);
  double s = 0.0;
  for (double x : v) s += (x - m) * (x - m);
  return s;
}

}  // namespace

std::optional<LineWithR2> fit_line_r2(std::span<const double> x, std::span<const double> y) {
  check_same_length(x, y);
  std::vector<analysis::Point2> points;
  for (std::size_t k = 0; k < x.size(); ++k) points.emplace_back(x[k], y[k]);
  const auto line = analysis::fit_line(points);
  if (!line) return std::nullopt;
  double residual = 0.0;
  for (std::size_t k = 0; k < x.size(); ++k)
    residual += std::pow(y[k] - line->slope * x[k] - line->intercept, 2);
  const double total = sum_of_squares_about_mean(y);
  return LineWithR2{line->slope, line->intercept, total > 0.0 ? 1.0 - residual / total : 1.0, x.size()};
}

std::optional<double> pearson(std::span<const double> x, std::span<const double> y) {
  check_same_length(x, y);
  if (x.size() < 3) return std::nullopt;  // two points are always on a line: r = +-1 says nothing
  const double mx = mean(x), my = mean(y);
  double sxy = 0.0;
  for (std::size_t k = 0; k < x.size(); ++k) sxy += (x[k] - mx) * (y[k] - my);
  const double sxx = sum_of_squares_about_mean(x), syy = sum_of_squares_about_mean(y);
  if (sxx <= 0.0 || syy <= 0.0) return std::nullopt;
  return sxy / std::sqrt(sxx * syy);
}

std::optional<LambdaFit> fit_lambda(std::span<const double> theta, std::span<const double> bond,
                                    std::span<const double> froude) {
  check_same_length(theta, bond);
  check_same_length(theta, froude);
  const auto n = static_cast<Eigen::Index>(theta.size());
  if (n < 4) return std::nullopt;
  Eigen::MatrixXd design(n, 3);
  Eigen::VectorXd rhs(n);
  for (Eigen::Index k = 0; k < n; ++k) {
    design.row(k) << 1.0, std::sqrt(bond[k]), froude[k];
    rhs(k) = theta[k];
  }
  const Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(design);
  if (qr.rank() < 3) return std::nullopt;
  const Eigen::Vector3d c = qr.solve(rhs);
  if (std::abs(c(1)) < 1e-12 * (std::abs(c(2)) + 1.0)) return std::nullopt;
  LambdaFit fit;
  fit.lambda = c(2) / c(1);
  std::vector<double> collapse(theta.size());
  for (std::size_t k = 0; k < theta.size(); ++k) collapse[k] = std::sqrt(bond[k]) + fit.lambda * froude[k];
  fit.line = *fit_line_r2(collapse, theta);
  return fit;
}

}  // namespace grainbridge::coupling::report
