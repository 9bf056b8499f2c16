#include "dem/walls/walls.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace grainbridge::dem {

Walls::Walls(std::optional<DrumWalls> drum, std::vector<PlaneWall> planes)
    : drum_(std::move(drum)), planes_(std::move(planes)) {
  if (drum_)
    for (int k = 0; k < drum_->lifters; ++k)
      lifter_base_angle_.push_back(-0.5 * std::numbers::pi + 2.0 * std::numbers::pi * k / drum_->lifters);
}

WallFrame Walls::frame(const WallState& s) const {
  WallFrame f{s, {}, {}};
  for (double base : lifter_base_angle_) {
    f.lifter_x.push_back(drum_->radius * std::cos(base + s.drum_angle));
    f.lifter_y.push_back(drum_->radius * std::sin(base + s.drum_angle));
  }
  return f;
}

bool Walls::outside(const Vec3& x, const WallState& s) const {
  if (drum_) {
    if (axis_distance(x) > drum_->radius) return true;
    if (drum_->end_plates && (x.z() < 0.0 || x.z() > drum_->depth)) return true;
  }
  for (const PlaneWall& w : planes_)
    if ((x - w.point - w.velocity * s.time).dot(w.normal) < 0.0) return true;
  return false;
}

bool Walls::bridges() const {
  const bool drum = drum_ && (drum_->wall_bridges || (drum_->end_plates && drum_->end_plate_bridges));
  return drum || std::any_of(planes_.begin(), planes_.end(), [](const PlaneWall& w) { return w.bridges; });
}

// Mantle, one lifter, two end plates at a corner, plus every plane.
int Walls::max_touches() const { return (drum_ ? 4 : 0) + static_cast<int>(planes_.size()); }

}  // namespace grainbridge::dem
