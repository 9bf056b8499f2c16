#pragma once
// Deterministic test frames: every value is a function of (step, particle, component), so a frame
// read back can be checked against what was written without keeping it.
#include <cmath>
#include <cstdint>

#include "common/frame.hpp"

namespace grainbridge::test {

inline double pattern(std::int64_t step, std::size_t i, int component) {
  return std::sin(0.37 * static_cast<double>(step) + 1.3 * static_cast<double>(i) + 0.71 * component) *
         (1.0 + 1e-3 * static_cast<double>(step));
}

inline Vec3 pattern3(std::int64_t step, std::size_t i, int field) {
  return Vec3(pattern(step, i, 3 * field), pattern(step, i, 3 * field + 1), pattern(step, i, 3 * field + 2));
}

// Particles are listed in reverse id order, so the writer has to sort them.
inline Frame test_frame(std::int64_t step, std::size_t particles, bool capillary = true) {
  Frame f;
  f.step = step;
  f.time = 1e-5 * static_cast<double>(step);
  for (std::size_t k = 0; k < particles; ++k) {
    const std::size_t i = particles - 1 - k;
    f.id.push_back(static_cast<std::int64_t>(i));
    f.position.push_back(pattern3(step, i, 0));
    f.velocity.push_back(pattern3(step, i, 1));
    f.angular_velocity.push_back(pattern3(step, i, 2));
    f.force.push_back(pattern3(step, i, 3));
    f.radius.push_back(1e-3 * (1.0 + 0.05 * pattern(step, i, 12)));
    f.mass.push_back(1e-5 * (1.0 + 0.05 * pattern(step, i, 13)));
  }
  const std::size_t contacts = static_cast<std::size_t>(step % 7) * 3;
  for (std::size_t c = 0; c < contacts; ++c) {
    const auto i = static_cast<std::int64_t>(c % particles);
    f.contacts.pairs.push_back(
        {i, c % 5 == 0 ? wall_id::drum_mantle : (i + 1) % static_cast<std::int64_t>(particles)});
    f.contacts.branch.push_back(pattern3(step, c, 4));
    f.contacts.force_normal.push_back(pattern3(step, c, 5));
    f.contacts.force_tangential.push_back(pattern3(step, c, 6));
    if (capillary) f.contacts.force_capillary.push_back(pattern3(step, c, 7));
    f.contacts.bridge.push_back(static_cast<std::uint8_t>(c % 2));
  }
  return f;
}

// The frame in id order, as a reader returns it.
inline Frame sorted_by_id(const Frame& f) {
  Frame s = f;
  const std::size_t n = f.size();
  for (std::size_t k = 0; k < n; ++k) {
    const std::size_t from = n - 1 - k;  // test_frame lists ids in reverse
    s.id[k] = f.id[from];
    s.position[k] = f.position[from];
    s.velocity[k] = f.velocity[from];
    s.angular_velocity[k] = f.angular_velocity[from];
    s.force[k] = f.force[from];
    s.radius[k] = f.radius[from];
    s.mass[k] = f.mass[from];
  }
  return s;
}

inline bool same_frame(const Frame& a, const Frame& b) {
  return a.step == b.step && a.time == b.time && a.id == b.id && a.position == b.position &&
         a.velocity == b.velocity && a.angular_velocity == b.angular_velocity && a.force == b.force &&
         a.radius == b.radius && a.mass == b.mass && a.contacts.pairs == b.contacts.pairs &&
         a.contacts.branch == b.contacts.branch && a.contacts.force_normal == b.contacts.force_normal &&
         a.contacts.force_tangential == b.contacts.force_tangential &&
         a.contacts.force_capillary == b.contacts.force_capillary && a.contacts.bridge == b.contacts.bridge;
}

}  // namespace grainbridge::test
