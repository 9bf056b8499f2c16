#pragma once
// Hand-built frames with exactly known fields, shared by the coarse-graining tests.
#include <cmath>
#include <numbers>
#include <random>

#include "coarse_grain/coarse_grainer.hpp"
#include "coarse_grain/settings.hpp"
#include "common/frame.hpp"

namespace grainbridge::coarse_grain::testing {

inline double sphere_mass(double radius, double density) {
  return density * 4.0 / 3.0 * std::numbers::pi * std::pow(radius, 3);
}

inline void add_particle(Frame& f, const Vec3& x, double radius, double density,
                         const Vec3& v = Vec3::Zero()) {
  f.id.push_back(static_cast<std::int64_t>(f.id.size()));
  f.position.push_back(x);
  f.velocity.push_back(v);
  f.angular_velocity.push_back(Vec3::Zero());
  f.force.push_back(Vec3::Zero());
  f.radius.push_back(radius);
  f.mass.push_back(sphere_mass(radius, density));
}

// f: force on i (normal part and, optionally, its capillary share); branch: x_i - x_j, or
// x_i - contact point for a wall (j < 0).
inline void add_contact(Frame& f, std::int64_t i, std::int64_t j, const Vec3& branch,
                        const Vec3& force_normal, const Vec3& force_tangential = Vec3::Zero(),
                        const Vec3& force_capillary = Vec3::Zero()) {
  auto& c = f.contacts;
  c.pairs.push_back({i, j});
  c.branch.push_back(branch);
  c.force_normal.push_back(force_normal);
  c.force_tangential.push_back(force_tangential);
  c.force_capillary.push_back(force_capillary);
  c.bridge.push_back(force_capillary.squaredNorm() > 0.0 ? 1 : 0);
}

// Random positions in a box, velocities uniform in [-1, 1]^3 m/s.
inline Frame random_frame(int n, const Vec3& lo, const Vec3& hi, unsigned seed, double radius = 1e-3) {
  std::mt19937 gen(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  Frame f;
  for (int p = 0; p < n; ++p) {
    const Vec3 x = lo + Vec3(u(gen), u(gen), u(gen)).cwiseProduct(hi - lo);
    add_particle(f, x, radius * (0.9 + 0.2 * u(gen)), 2500.0,
                 Vec3(2 * u(gen) - 1, 2 * u(gen) - 1, 2 * u(gen) - 1));
  }
  return f;
}

// A configuration on the frames' bounding box through the same resolution as the command line.
inline CoarseGrainConfig config_for(const Frame& frame, CoarseGrainSettings settings) {
  FrameSummary summary;
  summary.add(frame);
  return resolve(settings, summary);
}

inline Fields coarse_grain_frames(const std::vector<Frame>& frames, const CoarseGrainConfig& config) {
  CoarseGrainer grainer(config);
  for (const auto& f : frames) grainer.add(f);
  return grainer.finish();
}

inline double grid_integral(const Fields& fields, const std::string& name, int component = 0) {
  double sum = 0.0;
  const auto& a = fields.at(name);
  for (std::size_t g = 0; g < fields.grid.size(); ++g) sum += a.at(g, component);
  const Grid& grid = fields.grid;
  double cell = 1.0;
  for (int k = 0; k < 3; ++k) cell *= grid.spacing[k];  // averaged directions: the slab (and strip)
  return sum * cell;
}

}  // namespace grainbridge::coarse_grain::testing
