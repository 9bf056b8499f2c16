#include "coupling/calibration/layer_deficit.hpp"

#include <Eigen/Dense>
#include <cmath>
#include <sstream>

#include "common/error.hpp"
#include "coupling/calibration/levenberg_marquardt.hpp"

namespace grainbridge::calibration {

namespace {

// Model h_max at delta, or nullopt where the model has no flowing solution.
std::optional<double> model_h_max(const DeficitCase& c, double delta, const continuum::DrumLayerModel& model) {
  continuum::LayerProblem p = c.problem;
  p.slope_deficit = delta;
  p.slope_deficit_bond = 0.0;
  try {
    return model.solve(p).h_max;
  } catch (const RunError&) {
    return std::nullopt;
  }
}

}  // namespace

// A scan of delta over [-tan(theta)/2, 0.95 tan(theta)], then bisection inside the first pair of
// neighbouring solvable deltas whose h_max brackets the DEM's.
std::optional<double> matching_slope_deficit(const DeficitCase& c, std::string& why) {
  const continuum::DrumLayerModel model;
  const double tan_theta = std::tan(c.problem.theta);
  const double lo = -0.5 * tan_theta, hi = 0.95 * tan_theta;
  constexpr int samples = 48;
  std::optional<double> prev_h;
  double prev_delta = lo, h_min = INFINITY, h_max = -INFINITY;
  for (int k = 0; k <= samples; ++k) {
    const double delta = lo + (hi - lo) * k / samples;
    const auto h = model_h_max(c, delta, model);
    if (h) {
      h_min = std::min(h_min, *h);
      h_max = std::max(h_max, *h);
    }
    if (h && prev_h && (*prev_h - c.h_max_dem) * (*h - c.h_max_dem) <= 0.0) {
      double a = prev_delta, b = delta, fa = *prev_h - c.h_max_dem;
      for (int it = 0; it < 40 && b - a > 1e-7; ++it) {
        const double mid = 0.5 * (a + b);
        const auto hm = model_h_max(c, mid, model);
        if (!hm) break;
        const double fm = *hm - c.h_max_dem;
        if ((fm < 0.0) == (fa < 0.0)) {
          a = mid;
          fa = fm;
        } else {
          b = mid;
        }
      }
      return 0.5 * (a + b);
    }
    prev_h = h;
    prev_delta = delta;
  }
  std::ostringstream msg;
  msg << "no slope deficit in [" << lo << ", " << hi << "] gives the DEM's h_max = " << c.h_max_dem << " m";
  if (std::isfinite(h_min)) msg << " (the model's h_max spans " << h_min << " to " << h_max << " m where it solves)";
  else msg << " (the model solves nowhere on that range)";
  why = msg.str();
  return std::nullopt;
}

DeficitFit fit_slope_deficit(const std::vector<DeficitCase>& cases) {
  DeficitFit fit;
  std::vector<double> x, y;
  for (const auto& c : cases) {
    std::string why;
    const auto delta = matching_slope_deficit(c, why);
    fit.per_case.push_back(delta);
    if (!delta) {
      fit.notes.push_back(why);
      continue;
    }
    fit.notes.emplace_back();
    x.push_back(std::sqrt(c.problem.bond_number()));
    y.push_back(*delta);
  }
  fit.cases = static_cast<int>(x.size());
  if (x.empty()) throw RunError("slope deficit: the layer model matches the DEM's h_max on no training case");
  const auto n = static_cast<Eigen::Index>(x.size());
  double spread = 0.0;
  for (double v : x) spread = std::max(spread, std::abs(v - x.front()));
  if (n < 2 || spread < 1e-9) {  // one Bond number: a constant
    double mean = 0.0;
    for (double v : y) mean += v / static_cast<double>(n);
    double var = 0.0;
    for (double v : y) var += n > 1 ? (v - mean) * (v - mean) / static_cast<double>(n - 1) : 0.0;
    fit.constant = {mean, n > 1 ? student_t_95(static_cast<int>(n) - 1) * std::sqrt(var / static_cast<double>(n)) : 0.0};
    fit.bond = {0.0, 0.0};
    return fit;
  }
  Eigen::MatrixXd a(n, 2);
  Eigen::VectorXd b(n);
  for (Eigen::Index k = 0; k < n; ++k) {
    a(k, 0) = 1.0;
    a(k, 1) = x[k];
    b(k) = y[k];
  }
  const Eigen::Vector2d coef = a.colPivHouseholderQr().solve(b);
  const double dof = static_cast<double>(n - 2);
  const double s2 = dof > 0 ? (a * coef - b).squaredNorm() / dof : 0.0;
  const Eigen::Matrix2d cov = s2 * (a.transpose() * a).inverse();
  const double t = dof > 0 ? student_t_95(static_cast<int>(dof)) : 0.0;
  fit.constant = {coef(0), t * std::sqrt(cov(0, 0))};
  fit.bond = {coef(1), t * std::sqrt(cov(1, 1))};
  return fit;
}

}  // namespace grainbridge::calibration
