#pragma once
// Which directions the fields resolve and which are averaged out (docs/coarse-graining.md, "Coordinates"):
// the drum cross-section (x, y) averaged over an axial slab, full 3D, or a 1D profile along a line in the
// cross-section (averaged over a strip across it and over the slab). Particles outside the
// selection (slab, strip) are left out; their forces on selected particles become boundary terms.
#include <Eigen/Core>
#include <string>

namespace grainbridge::coarse_grain {

enum class CoordinateKind { xy, xyz, line };

CoordinateKind parse_coordinate_kind(const std::string& name);  // "xy" | "xyz" | "line"
std::string coordinate_name(CoordinateKind kind);

struct Line {
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();      // m, a point of the line (z ignored)
  Eigen::Vector3d direction = Eigen::Vector3d::UnitY();  // in the cross-section (z ignored)
  double strip_width = 0.0;                              // m, full width across the line
};

class Coordinates {
 public:
  // z_min, z_max: the averaging slab (also the selection in z for every kind).
  Coordinates(CoordinateKind kind, double z_min, double z_max, Line line = {});

  CoordinateKind kind() const { return kind_; }
  int dimension() const { return kind_ == CoordinateKind::xyz ? 3 : kind_ == CoordinateKind::xy ? 2 : 1; }
  double z_min() const { return z_min_; }
  double z_max() const { return z_max_; }
  const Line& line() const { return line_; }
  // Length (xy) or area (line) divided out for the averaged directions; 1 for xyz.
  double averaged_measure() const;

  // Position or vector in resolved components (the first dimension() entries; the rest zero).
  Eigen::Vector3d resolve_point(const Eigen::Vector3d& x) const;
  Eigen::Vector3d resolve_vector(const Eigen::Vector3d& v) const;
  bool selects(const Eigen::Vector3d& x) const;
  // Unit vector in space of resolved axis `axis` (for gradients).
  Eigen::Vector3d axis_direction(int axis) const;

 private:
  CoordinateKind kind_;
  double z_min_, z_max_;
  Line line_;
  Eigen::Vector3d across_;  // in-plane unit normal of the line
};

}  // namespace grainbridge::coarse_grain
