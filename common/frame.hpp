#pragma once
// The plain particle-and-contact frame: the one meeting point of the DEM (which writes it) and
// coarse-graining/analysis (which read it from our snapshots or from other codes' dumps).
#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <vector>

namespace grainbridge {

using Vec3 = Eigen::Vector3d;

// Contacts with walls name the wall by a negative partner id.
namespace wall_id {
inline constexpr std::int64_t drum_mantle = -1;
inline constexpr std::int64_t lifter = -2;
inline constexpr std::int64_t end_plate_front = -3;  // z = 0
inline constexpr std::int64_t end_plate_back = -4;   // z = depth
inline constexpr std::int64_t first_plane = -10;     // user wall k has id first_plane - k
inline constexpr bool is_wall(std::int64_t partner) { return partner < 0; }
}  // namespace wall_id

struct FrameContacts {
  std::vector<std::array<std::int64_t, 2>> pairs;  // particle ids (i, j); j < 0: a wall
  std::vector<Vec3> branch;                        // x_i - x_j; for a wall: x_i - contact point
  std::vector<Vec3> force_normal;                  // on i, along the normal, all normal terms (N)
  std::vector<Vec3> force_tangential;              // on i (N)
  std::vector<Vec3> force_capillary;  // on i, the capillary part of force_normal (N); may be empty
  std::vector<std::uint8_t> bridge;   // 1 while a liquid bridge holds the pair
  std::size_t size() const { return pairs.size(); }
};

struct Frame {
  double time = 0.0;  // s
  std::int64_t step = 0;
  std::vector<std::int64_t> id;
  std::vector<Vec3> position;          // m
  std::vector<Vec3> velocity;          // m/s
  std::vector<Vec3> angular_velocity;  // rad/s
  std::vector<Vec3> force;             // N, total on the particle
  std::vector<double> radius;          // m
  std::vector<double> mass;            // kg
  FrameContacts contacts;              // empty when the source had none
  // false: this frame's contacts were not recorded (a run that stores them only every
  // contact_interval, a dump without contact dumps), which is not the same as having none.
  bool contacts_recorded = true;
  std::size_t size() const { return id.size(); }
};

// The frame with its particles in id order; contacts name particles by id and stay as they are.
Frame in_id_order(Frame f);

}  // namespace grainbridge
