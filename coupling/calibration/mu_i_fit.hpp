#pragma once
// The dry mu(I) law's weighted least-squares fit to selected cells (docs/calibration.md, "Fits"):
// tau_k = mu(I_k) P_k with weights 1 / s_k^2 from the block errors. The law itself is the
// continuum's, so what is fitted is exactly what the layer model evaluates.
#include <Eigen/Core>

#include "continuum/rheology.hpp"
#include "coupling/calibration/cell_sample.hpp"

namespace grainbridge::calibration {

using MuI = continuum::MuICoefficients;

struct Estimate {
  double value = 0.0;
  double half_width_95 = 0.0;  // 95 % interval value +- half_width_95
};

struct DryFit {
  MuI law;
  Estimate mu_s, mu_2, I_0;
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
  double residual_rms_mu = 0.0;  // RMS of tau/P - mu(I) over the cells
  int cells = 0;
  int iterations = 0;
  bool converged = false;
};

// The weight of a cell's shear stress: its block error, or 1 Pa when the fields carry none.
double shear_stress_sigma(const CellSample& cell);

// Levenberg-Marquardt in (ln mu_s, ln(mu_2 - mu_s), ln I_0) so that 0 < mu_s < mu_2 and
// I_0 > 0 hold by construction; intervals from the Jacobian in (mu_s, mu_2, I_0).
DryFit fit_mu_i(const Cells& cells, int max_iterations = 500);

// RMS over the cells of (tau - c)/P - mu(I): the misfit in friction units.
double mu_residual_rms(const Cells& cells, const MuI& law, double cohesion);

}  // namespace grainbridge::calibration
