#include "analysis/polyline.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace grainbridge::analysis {

std::optional<LineFit> fit_line(std::span<const Point2> points) {
  const double n = static_cast<double>(points.size());
  if (points.size() < 2) return std::nullopt;
  Point2 mean = Point2::Zero();
  for (const auto& p : points) mean += p;
  mean /= n;
  double sxx = 0.0, sxy = 0.0;
  for (const auto& p : points) {
    sxx += (p.x() - mean.x()) * (p.x() - mean.x());
    sxy += (p.x() - mean.x()) * (p.y() - mean.y());
  }
  if (sxx <= 0.0) return std::nullopt;
  const double slope = sxy / sxx;
  return LineFit{slope, mean.y() - slope * mean.x()};
}

std::optional<double> height_at(const Polyline& line, double x) {
  if (line.empty() || x < line.front().x() || x > line.back().x()) return std::nullopt;
  const auto upper = std::lower_bound(line.begin(), line.end(), x,
                                      [](const Point2& p, double value) { return p.x() < value; });
  if (upper == line.begin()) return upper->y();
  const auto lower = upper - 1;
  const double dx = upper->x() - lower->x();
  if (dx <= 0.0) return upper->y();
  const double t = (x - lower->x()) / dx;
  return lower->y() + t * (upper->y() - lower->y());
}

std::optional<double> ray_crossing(const Polyline& line, const Point2& origin, const Point2& direction) {
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k + 1 < line.size(); ++k) {
    const Point2 edge = line[k + 1] - line[k];
    const double denom = direction.x() * edge.y() - direction.y() * edge.x();
    if (std::abs(denom) < 1e-300) continue;
    const Point2 w = line[k] - origin;
    const double s = (w.x() * edge.y() - w.y() * edge.x()) / denom;            // along the ray
    const double t = (w.x() * direction.y() - w.y() * direction.x()) / denom;  // along the edge
    if (s > 0.0 && t >= 0.0 && t <= 1.0) best = std::min(best, s);
  }
  if (!std::isfinite(best)) return std::nullopt;
  return best;
}

}  // namespace grainbridge::analysis
