#include "coupling/calibration/cohesion_fit.hpp"

#include <cmath>
#include <numbers>

#include "common/error.hpp"
#include "coupling/calibration/levenberg_marquardt.hpp"

namespace grainbridge::calibration {

CohesionFit fit_cohesion(const Cells& cells, const MuI& dry, double stress_scale) {
  if (cells.size() < 2)
    throw RunError("cohesion fit needs at least 2 selected cells, got " + std::to_string(cells.size()));
  // c is linear: the weighted mean of tau_k - mu(I_k) P_k with weights 1 / s_k^2.
  double sum_w = 0.0, sum_wr = 0.0;
  for (const auto& cell : cells) {
    const double w = 1.0 / std::pow(shear_stress_sigma(cell), 2);
    sum_w += w;
    sum_wr += w * (cell.shear_stress - dry(cell.inertial_number) * cell.pressure);
  }
  const double c = sum_wr / sum_w;
  double chi2 = 0.0;
  for (const auto& cell : cells) {
    chi2 += std::pow(
        (cell.shear_stress - dry(cell.inertial_number) * cell.pressure - c) / shear_stress_sigma(cell), 2);
  }
  const double n = static_cast<double>(cells.size());
  const double half_width = student_t_95(static_cast<int>(n) - 1) * std::sqrt(chi2 / (n - 1.0) / sum_w);
  CohesionFit fit;
  fit.c = {c, half_width};
  fit.kappa_c =
      stress_scale > 0.0 ? Estimate{c / stress_scale, half_width / stress_scale} : Estimate{0.0, 0.0};
  fit.residual_rms_mu = mu_residual_rms(cells, dry, c);
  fit.cells = static_cast<int>(cells.size());
  return fit;
}

double capillary_shear_along_flow(const CellSample& cell) {
  const double a = 0.5 * (cell.stress.xx - cell.stress.yy);
  const double b = cell.stress.xy;
  const double a_cap = 0.5 * (cell.capillary.xx - cell.capillary.yy);
  const double b_cap = cell.capillary.xy;
  const double tau = std::hypot(a, b);
  return tau > 0.0 ? (a * a_cap + b * b_cap) / tau : 0.0;
}

Estimate capillary_cohesion(const Cells& cells, const MuI& dry) {
  std::vector<double> c;
  for (const auto& cell : cells) {
    if (!cell.has_capillary) continue;
    c.push_back(capillary_shear_along_flow(cell) - dry(cell.inertial_number) * cell.capillary.pressure());
  }
  if (c.size() < 2)
    throw RunError("capillary cohesion estimate needs at least 2 cells with a capillary stress");
  const double n = static_cast<double>(c.size());
  double mean = 0.0;
  for (double v : c) mean += v / n;
  double var = 0.0;
  for (double v : c) var += (v - mean) * (v - mean) / (n - 1.0);
  return {mean, student_t_95(static_cast<int>(n) - 1) * std::sqrt(var / n)};
}

}  // namespace grainbridge::calibration
