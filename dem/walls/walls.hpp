#pragma once
// Analytic walls: the rotating drum (mantle = inner cylinder about z through the origin, end
// plates at z = 0 and z = depth, lifters = cylindrical bulges whose axes lie on the mantle) and
// moving planes for verification scenes. All walls rotate or move kinematically; their surface
// velocity at the contact point enters the contact law.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <optional>
#include <vector>

#include "common/frame.hpp"

namespace grainbridge::dem {

struct DrumWalls {
  double radius = 0.0;
  double depth = 0.0;
  int lifters = 0;
  double lifter_diameter = 0.0;
  bool end_plates = true;
  bool wall_bridges = true;  // mantle and lifters carry capillary bridges
  bool end_plate_bridges = false;
};

struct PlaneWall {
  Vec3 point = Vec3::Zero();     // at t = 0
  Vec3 normal = Vec3::UnitY();   // unit, pointing into the domain
  Vec3 velocity = Vec3::Zero();  // m/s, constant
  bool bridges = true;
};

// One wall surface near a particle.
struct WallTouch {
  std::int64_t key;       // history key: unique per wall surface (each lifter its own)
  std::int64_t frame_id;  // wall id written to frames (common/frame.hpp wall_id)
  Vec3 n;                 // unit normal from the wall into the particle
  double overlap;         // r - distance to the surface
  Vec3 point;             // contact point on the wall surface
  Vec3 velocity;          // wall surface velocity at `point`
  bool bridges;
};

inline constexpr std::int64_t lifter_key(int k) { return -1000 - k; }

struct WallState {
  double drum_angle = 0.0;  // rad, anticlockwise seen from +z
  double drum_omega = 0.0;  // rad/s
  double time = 0.0;        // s (planes move as point + velocity t)
};

// Wall positions at one instant, computed once per step (lifter axes).
struct WallFrame {
  WallState state;
  std::vector<double> lifter_x, lifter_y;
};

class Walls {
 public:
  Walls() = default;
  Walls(std::optional<DrumWalls> drum, std::vector<PlaneWall> planes);

  // Calls visit(touch) for every surface with overlap > -reach (a particle can feel a bridge from
  // a surface it does not touch).
  template <class Visit>
  void near(const Vec3& x, double r, double reach, const WallFrame& f, Visit&& visit) const;
  template <class Visit>
  void near(const Vec3& x, double r, double reach, const WallState& s, Visit&& visit) const {
    near(x, r, reach, frame(s), visit);
  }
  WallFrame frame(const WallState& s) const;

  // Centre outside the region the walls enclose (the instability guard): the drum interior or
  // the inner side of every plane.
  bool outside(const Vec3& x, const WallState& s) const;

  const std::optional<DrumWalls>& drum() const { return drum_; }
  const std::vector<PlaneWall>& planes() const { return planes_; }
  bool empty() const { return !drum_ && planes_.empty(); }
  // Some surface carries capillary bridges (a wet scene's walls are otherwise dry contacts).
  bool bridges() const;
  int max_touches() const;

 private:
  std::optional<DrumWalls> drum_;
  std::vector<PlaneWall> planes_;
  std::vector<double> lifter_base_angle_;
};

// Distance from the drum axis. sqrt rather than std::hypot, which guards against overflow that
// positions in metres never reach and costs the wall loop a library call per particle.
inline double axis_distance(const Vec3& x) { return std::sqrt(x.x() * x.x() + x.y() * x.y()); }

inline Vec3 drum_surface_velocity(double omega, const Vec3& p) {
  return Vec3(-omega * p.y(), omega * p.x(), 0.0);
}

template <class Visit>
void Walls::near(const Vec3& x, double r, double reach, const WallFrame& f, Visit&& visit) const {
  const WallState& s = f.state;
  if (drum_) {
    const DrumWalls& d = *drum_;
    const double rho = axis_distance(x);
    if (rho > 0.0) {
      const double overlap = rho + r - d.radius;
      if (overlap > -reach) {
        const Vec3 radial(x.x() / rho, x.y() / rho, 0.0);
        const Vec3 point(d.radius * radial.x(), d.radius * radial.y(), x.z());
        visit(WallTouch{wall_id::drum_mantle, wall_id::drum_mantle, -radial, overlap, point,
                        drum_surface_velocity(s.drum_omega, point), d.wall_bridges});
      }
    }
    const double lifter_r = 0.5 * d.lifter_diameter;
    if (d.lifters > 0 && rho > d.radius - lifter_r - r - reach) {
      // Only the lifter nearest in angle and its two neighbours can be within reach.
      const double spacing = 2.0 * std::numbers::pi / d.lifters;
      const double phi = std::atan2(x.y(), x.x()) - lifter_base_angle_[0] - s.drum_angle;
      const auto nearest = static_cast<long>(std::floor(phi / spacing + 0.5));
      const int candidates = std::min(d.lifters, 3);
      for (int c = 0; c < candidates; ++c) {
        const long m = nearest + (c == 0 ? 0 : c == 1 ? -1 : 1);
        const int k = static_cast<int>(((m % d.lifters) + d.lifters) % d.lifters);
        const Vec3 axis(f.lifter_x[k], f.lifter_y[k], x.z());
        const Vec3 diff = x - axis;
        const double dist = diff.norm();
        const double overlap = lifter_r + r - dist;
        if (overlap > -reach && dist > 0.0) {
          const Vec3 n = diff / dist;
          const Vec3 point = axis + lifter_r * n;
          visit(WallTouch{lifter_key(k), wall_id::lifter, n, overlap, point,
                          drum_surface_velocity(s.drum_omega, point), d.wall_bridges});
        }
      }
    }
    if (d.end_plates) {
      const Vec3 front(x.x(), x.y(), 0.0), back(x.x(), x.y(), d.depth);
      if (r - x.z() > -reach)
        visit(WallTouch{wall_id::end_plate_front, wall_id::end_plate_front, Vec3::UnitZ(), r - x.z(), front,
                        drum_surface_velocity(s.drum_omega, front), d.end_plate_bridges});
      if (r - (d.depth - x.z()) > -reach)
        visit(WallTouch{wall_id::end_plate_back, wall_id::end_plate_back, -Vec3::UnitZ(),
                        r - (d.depth - x.z()), back, drum_surface_velocity(s.drum_omega, back),
                        d.end_plate_bridges});
    }
  }
  for (std::size_t k = 0; k < planes_.size(); ++k) {
    const PlaneWall& w = planes_[k];
    const Vec3 origin = w.point + w.velocity * s.time;
    const double dist = (x - origin).dot(w.normal);
    const double overlap = r - dist;
    if (overlap > -reach) {
      const std::int64_t id = wall_id::first_plane - static_cast<std::int64_t>(k);
      visit(WallTouch{id, id, w.normal, overlap, x - dist * w.normal, w.velocity, w.bridges});
    }
  }
}

}  // namespace grainbridge::dem
