#include "coarse_grain/analysis/repose_angle.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

#include "common/error.hpp"

namespace grainbridge::coarse_grain::analysis {

namespace {

double degrees(double slope) { return std::atan(slope) * 180.0 / std::numbers::pi; }

// The points with x in [lo, hi] (the polyline is sorted by x).
std::span<const Point2> points_between(const Polyline& line, double lo, double hi) {
  const auto less_x = [](const Point2& p, double value) { return p.x() < value; };
  const auto first = std::lower_bound(line.begin(), line.end(), lo, less_x);
  const auto last = std::upper_bound(line.begin(), line.end(), hi,
                                     [](double value, const Point2& p) { return value < p.x(); });
  return {first, last};
}

}  // namespace

ReposeAngle measure_repose_angle(const Polyline& surface, double mean_diameter, const ReposeOptions& options) {
  if (surface.size() < 3) throw InputError("free surface: expected at least 3 points to measure a slope");
  const double x0 = surface.front().x(), x1 = surface.back().x();
  const double margin = 0.5 * (1.0 - options.central_fraction) * (x1 - x0);
  const auto central = fit_line(points_between(surface, x0 + margin, x1 - margin));
  if (!central) throw InputError("free surface: the central part holds fewer than two columns");
  const double orientation = central->slope < 0.0 ? -1.0 : 1.0;

  ReposeAngle result;
  result.surface_slope_deg = degrees(orientation * central->slope);
  result.repose_angle_deg = -90.0;
  const double half_window = options.half_window_d * mean_diameter;
  for (const auto& p : surface) {
    if (p.x() - half_window < x0 || p.x() + half_window > x1) continue;
    const auto local = fit_line(points_between(surface, p.x() - half_window, p.x() + half_window));
    if (!local) continue;
    ++result.stations;
    const double angle = degrees(orientation * local->slope);
    if (angle > result.repose_angle_deg) result.repose_angle_deg = angle, result.x_at_maximum = p.x();
  }
  if (result.stations == 0)
    throw InputError("free surface: shorter than one slope window of +-" + std::to_string(options.half_window_d) + " d");
  return result;
}

}  // namespace grainbridge::coarse_grain::analysis
