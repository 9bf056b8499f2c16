#include "coarse_grain/coordinates/coordinates.hpp"

#include <cmath>

#include "common/error.hpp"

namespace grainbridge::coarse_grain {

CoordinateKind parse_coordinate_kind(const std::string& name) {
  if (name == "xy") return CoordinateKind::xy;
  if (name == "xyz") return CoordinateKind::xyz;
  if (name == "line") return CoordinateKind::line;
  throw InputError("coordinates '" + name + "': expected xy, xyz or line");
}

std::string coordinate_name(CoordinateKind kind) {
  switch (kind) {
    case CoordinateKind::xy:
      return "xy";
    case CoordinateKind::xyz:
      return "xyz";
    case CoordinateKind::line:
      return "line";
  }
  return "?";
}

Coordinates::Coordinates(CoordinateKind kind, double z_min, double z_max, Line line)
    : kind_(kind), z_min_(z_min), z_max_(z_max), line_(line) {
  if (!(z_max > z_min)) throw InputError("averaging slab: expected z_max > z_min");
  if (kind == CoordinateKind::line) {
    line_.origin.z() = 0.0;
    line_.direction.z() = 0.0;
    const double n = line_.direction.norm();
    if (!(n > 0.0) || !std::isfinite(n))
      throw InputError("line direction: expected a non-zero (x, y) vector");
    line_.direction /= n;
    if (!(line_.strip_width > 0.0)) throw InputError("line strip width: expected a positive length in m");
  }
  across_ = Eigen::Vector3d(-line_.direction.y(), line_.direction.x(), 0.0);
}

double Coordinates::averaged_measure() const {
  switch (kind_) {
    case CoordinateKind::xy:
      return z_max_ - z_min_;
    case CoordinateKind::xyz:
      return 1.0;
    case CoordinateKind::line:
      return (z_max_ - z_min_) * line_.strip_width;
  }
  return 1.0;
}

Eigen::Vector3d Coordinates::resolve_vector(const Eigen::Vector3d& v) const {
  switch (kind_) {
    case CoordinateKind::xy:
      return {v.x(), v.y(), 0.0};
    case CoordinateKind::xyz:
      return v;
    case CoordinateKind::line:
      return {v.dot(line_.direction), 0.0, 0.0};
  }
  return v;
}

Eigen::Vector3d Coordinates::resolve_point(const Eigen::Vector3d& x) const {
  if (kind_ == CoordinateKind::line) return resolve_vector(x - line_.origin);
  return resolve_vector(x);
}

bool Coordinates::selects(const Eigen::Vector3d& x) const {
  if (kind_ != CoordinateKind::xyz && !(x.z() >= z_min_ && x.z() <= z_max_)) return false;
  if (kind_ == CoordinateKind::line)
    return std::abs((x - line_.origin).dot(across_)) <= 0.5 * line_.strip_width;
  return true;
}

Eigen::Vector3d Coordinates::axis_direction(int axis) const {
  if (kind_ == CoordinateKind::line) return line_.direction;
  return Eigen::Vector3d::Unit(axis);
}

}  // namespace grainbridge::coarse_grain
