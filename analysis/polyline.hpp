#pragma once
// Lines in the drum cross-section (x, y): the free surface, the flow-solid interface.
#include <Eigen/Core>
#include <optional>
#include <span>
#include <vector>

namespace grainbridge::analysis {

using Point2 = Eigen::Vector2d;
using Polyline = std::vector<Point2>;  // ordered by increasing x

struct LineFit {
  double slope = 0.0;
  double intercept = 0.0;
};

// Least-squares line y = slope x + intercept through the points.
// std::nullopt when fewer than two distinct x.
std::optional<LineFit> fit_line(std::span<const Point2> points);

// y of the polyline at x by linear interpolation; std::nullopt outside its x range.
std::optional<double> height_at(const Polyline& line, double x);

// The first crossing of the ray origin + s direction (s > 0) with the polyline; returns s.
std::optional<double> ray_crossing(const Polyline& line, const Point2& origin, const Point2& direction);

}  // namespace grainbridge::analysis
