#include "analysis/repose_angle.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

#include "common/error.hpp"

namespace grainbridge::analysis {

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

std::vector<LocalSlope> local_slopes(const Polyline& surface, double half_window, double orientation) {
  const double x0 = surface.front().x(), x1 = surface.back().x();
  std::vector<LocalSlope> local;
  for (const auto& p : surface) {
    if (p.x() - half_window < x0 || p.x() + half_window > x1) continue;
    const auto fit = fit_line(points_between(surface, p.x() - half_window, p.x() + half_window));
    if (fit) local.push_back({p.x(), degrees(orientation * fit->slope)});
  }
  return local;
}

// Grows a run of stations from the one nearest the middle while the local slope stays within the
// tolerance of the central slope, and fits a line over the points the run covers.
void measure_straight_part(ReposeAngle& r, const Polyline& surface, double orientation,
                           double tolerance_deg) {
  const double middle = 0.5 * (surface.front().x() + surface.back().x());
  const auto nearest =
      std::min_element(r.local.begin(), r.local.end(), [&](const LocalSlope& a, const LocalSlope& b) {
        return std::abs(a.x - middle) < std::abs(b.x - middle);
      });
  const auto straight = [&](const LocalSlope& s) {
    return std::abs(s.angle_deg - r.surface_slope_deg) <= tolerance_deg;
  };
  auto first = nearest, last = nearest;
  while (first != r.local.begin() && straight(*(first - 1))) --first;
  while (last + 1 != r.local.end() && straight(*(last + 1))) ++last;
  r.straight_from = first->x, r.straight_to = last->x;
  const auto fit = fit_line(points_between(surface, r.straight_from, r.straight_to));
  r.straight_slope_deg = fit ? degrees(orientation * fit->slope) : nearest->angle_deg;
}

}  // namespace

ReposeAngle measure_repose_angle(const Polyline& surface, double mean_diameter,
                                 const ReposeOptions& options) {
  if (surface.size() < 3) throw InputError("free surface: expected at least 3 points to measure a slope");
  const double x0 = surface.front().x(), x1 = surface.back().x();
  const double margin = 0.5 * (1.0 - options.central_fraction) * (x1 - x0);
  const auto central = fit_line(points_between(surface, x0 + margin, x1 - margin));
  if (!central) throw InputError("free surface: the central part holds fewer than two columns");
  const double orientation = central->slope < 0.0 ? -1.0 : 1.0;

  ReposeAngle result;
  result.surface_slope_deg = degrees(orientation * central->slope);
  result.local = local_slopes(surface, options.half_window_d * mean_diameter, orientation);
  if (result.local.empty())
    throw InputError("free surface: shorter than one slope window of +-" +
                     std::to_string(options.half_window_d) + " d");
  const auto steepest =
      std::max_element(result.local.begin(), result.local.end(),
                       [](const LocalSlope& a, const LocalSlope& b) { return a.angle_deg < b.angle_deg; });
  result.repose_angle_deg = steepest->angle_deg, result.x_at_maximum = steepest->x;
  measure_straight_part(result, surface, orientation, options.straight_tolerance_deg);
  return result;
}

}  // namespace grainbridge::analysis
