#pragma once
// The angles of the free surface (docs/analysis.md, "Which angle"): the maximum local slope from
// toe to top (the paper's dynamic angle of repose, each local slope a least-squares line over
// +-2.5 d), the mean slope of the central part (what the flat-surface layer model takes), and the
// slope of the surface's straight part (the line a reader of the paper's profiles fits).
#include <vector>

#include "analysis/polyline.hpp"

namespace grainbridge::analysis {

struct ReposeOptions {
  double half_window_d = 2.5;         // local fit over x0 +- half_window_d * d
  double central_fraction = 1.0 / 3;  // share of the surface's x extent used for the mean slope
  // The straight part: the run of stations around the middle whose local slope stays within this
  // of the central slope.
  double straight_tolerance_deg = 5.0;
};

struct LocalSlope {
  double x = 0.0;          // m, the station
  double angle_deg = 0.0;  // local slope, positive where the surface rises on average
};

struct ReposeAngle {
  double repose_angle_deg = 0.0;                  // maximum local slope (the paper's theta)
  double surface_slope_deg = 0.0;                 // least-squares slope of the central part
  double straight_slope_deg = 0.0;                // least-squares slope of the straight part
  double straight_from = 0.0, straight_to = 0.0;  // m, x extent of the straight part
  double x_at_maximum = 0.0;                      // m, where the maximum local slope sits
  // The local slope at every station (a surface point whose full window lies on the surface),
  // increasing x.
  std::vector<LocalSlope> local;
};

// Slopes are taken positive in the direction the surface rises on average, so a drum turning
// either way gives a positive angle. InputError when the surface is too short for one window.
ReposeAngle measure_repose_angle(const Polyline& surface, double mean_diameter,
                                 const ReposeOptions& options = {});

}  // namespace grainbridge::analysis
