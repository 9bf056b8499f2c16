#pragma once
// The dynamic angle of repose (docs/analysis.md): the maximum local slope of the free surface
// from toe to top, each local slope from a least-squares line over a window of +-2.5 d, and the
// mean slope of the central part of the surface as a second, less noise-sensitive figure.
#include "coarse_grain/analysis/polyline.hpp"

namespace grainbridge::coarse_grain::analysis {

struct ReposeOptions {
  double half_window_d = 2.5;         // local fit over x0 +- half_window_d * d
  double central_fraction = 1.0 / 3;  // share of the surface's x extent used for the mean slope
};

struct ReposeAngle {
  double repose_angle_deg = 0.0;  // maximum local slope (the paper's theta)
  double surface_slope_deg = 0.0; // least-squares slope of the central part
  double x_at_maximum = 0.0;      // m, where the maximum local slope sits
  int stations = 0;               // surface points whose full window lies on the surface
};

// Slopes are taken positive in the direction the surface rises on average, so a drum turning
// either way gives a positive angle. InputError when the surface is too short for one window.
ReposeAngle measure_repose_angle(const Polyline& surface, double mean_diameter, const ReposeOptions& options = {});

}  // namespace grainbridge::coarse_grain::analysis
