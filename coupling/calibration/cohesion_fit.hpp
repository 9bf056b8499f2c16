#pragma once
// Form A cohesion (docs/calibration.md, "Fits"): tau = mu(I) P + c with the dry mu(I) held fixed, so c
// is a weighted mean; and the independent effective-stress estimate from the capillary stress
// (Badetti et al. 2018): c = sigma^cap_12 - mu sigma^cap_22 in the same cells.
#include "common/scales.hpp"
#include "coupling/calibration/cell_sample.hpp"
#include "coupling/calibration/mu_i_fit.hpp"

namespace grainbridge::calibration {

struct CohesionFit {
  Estimate c;        // Pa
  Estimate kappa_c;  // c / sigma*; zero interval when sigma* = 0 (dry)
  double residual_rms_mu = 0.0;
  int cells = 0;
};

CohesionFit fit_cohesion(const Cells& cells, const MuI& dry, double stress_scale);

// The capillary stress projected on the total in-plane shear direction (the "12" component of
// the shear frame) and its pressure (the "22" component when normal stress differences vanish).
double capillary_shear_along_flow(const CellSample& cell);

// Mean over the cells of sigma^cap_12 - mu(I) sigma^cap_22 (compression-positive, so a tensile
// capillary pressure raises c), with a 95 % interval from the scatter.
Estimate capillary_cohesion(const Cells& cells, const MuI& dry);

}  // namespace grainbridge::calibration
