#pragma once
// Small scenes built in code for the verification tests, and an impact recorder.
#include <cmath>
#include <limits>

#include "dem/simulation/simulation.hpp"

namespace grainbridge::dem::testing {

inline Material material(double E, double nu, double rho, double e, double mu_s = 0.0, double mu_r = 0.0,
                         RollingModel rolling = RollingModel::none) {
  Material m;
  m.youngs_modulus = E;
  m.poisson_ratio = nu;
  m.density = rho;
  m.restitution = e;
  m.sliding_friction = mu_s;
  m.rolling_friction = mu_r;
  m.rolling_model = rolling;
  return m;
}

// A practically rigid wall of the same restitution and friction.
inline Material rigid(const Material& m) {
  Material w = m;
  w.youngs_modulus = 1e30;
  return w;
}

inline Scene bare_scene(const Material& m, double dt) {
  Scene s;
  s.name = "test";
  s.material = m;
  s.time.step = dt;
  s.time.settle = 0.0;
  s.max_overlap_ratio = 1.0;
  return s;
}

// A generated packing of soft glass beads (E = 1e7 Pa, long steps) settling in a small drum.
struct SoftDrum {
  double radius, depth;
  int lifters;
  double settle, speed_rpm;
  std::int64_t count;
  std::uint64_t seed;
};

inline Scene soft_drum_scene(const SoftDrum& d) {
  Scene s = bare_scene(material(1e7, 0.25, 2460, 0.9, 0.5, 0.001, RollingModel::epsd2), 0.0);
  s.time.step.reset();
  s.time.rayleigh_fraction = 0.2;
  s.time.settle = d.settle;
  s.max_overlap_ratio = 0.05;
  s.gravity = Vec3(0, -9.81, 0);
  DrumSettings drum;
  drum.walls.radius = d.radius;
  drum.walls.depth = d.depth;
  drum.walls.lifters = d.lifters;
  drum.walls.lifter_diameter = 2e-3;
  drum.speed_rpm = d.speed_rpm;
  s.drum = drum;
  s.packing = GeneratedPacking{d.count, 2e-3, 0.05, d.seed};
  return s;
}

inline ExplicitParticle sphere(const Vec3& x, const Vec3& v, double r, const Vec3& w = Vec3::Zero()) {
  ExplicitParticle p;
  p.position = x;
  p.velocity = v;
  p.angular_velocity = w;
  p.radius = r;
  return p;
}

// Two equal spheres on the x axis approaching at `speed` each, a hair apart.
inline Scene pair_impact(const Material& m, double r, double speed, double dt, const Vec3& w0 = Vec3::Zero(),
                         const Vec3& w1 = Vec3::Zero()) {
  Scene s = bare_scene(m, dt);
  const double gap = 2.0 * speed * dt;
  s.particles.push_back(sphere(Vec3(-r - gap, 0, 0), Vec3(speed, 0, 0), r, w0));
  s.particles.push_back(sphere(Vec3(r + gap, 0, 0), Vec3(-speed, 0, 0), r, w1));
  return s;
}

// A sphere hitting the plane y = 0 with velocity v (v.y < 0).
inline Scene wall_impact(const Material& m, const Material& wall, double r, const Vec3& v, double dt) {
  Scene s = bare_scene(m, dt);
  s.walls_material = wall;
  PlaneWall plane;
  s.planes.push_back(plane);
  s.particles.push_back(sphere(Vec3(0, r - 2.0 * v.y() * dt, 0), v, r));
  return s;
}

struct Impact {
  double max_overlap = 0.0;
  double max_force = 0.0;
  double duration = 0.0;
  Vec3 velocity = Vec3::Zero();  // of particle 0 after the contact
  Vec3 angular_velocity = Vec3::Zero();
};

// Steps until the contact has begun and ended; contact times are interpolated between steps.
template <class Overlap>
Impact record_impact(Simulation& sim, Overlap overlap, std::int64_t max_steps = 10'000'000) {
  Impact out;
  double previous = overlap(sim);
  double start = std::numeric_limits<double>::quiet_NaN();
  for (std::int64_t n = 0; n < max_steps; ++n) {
    const double t0 = sim.time();
    sim.step();
    const double now = overlap(sim);
    if (previous <= 0.0 && now > 0.0) start = t0 + sim.time_step() * (-previous) / (now - previous);
    if (now > 0.0) {
      out.max_overlap = std::max(out.max_overlap, now);
      out.max_force = std::max(out.max_force, sim.particles().force[0].norm());
    }
    if (previous > 0.0 && now <= 0.0 && !std::isnan(start)) {
      out.duration = t0 + sim.time_step() * previous / (previous - now) - start;
      break;
    }
    previous = now;
  }
  out.velocity = sim.particles().velocity[0];
  out.angular_velocity = sim.particles().angular_velocity[0];
  return out;
}

inline double pair_overlap(const Simulation& s) {
  const auto& p = s.particles();
  return p.radius[0] + p.radius[1] - (p.position[0] - p.position[1]).norm();
}

inline double plane_overlap(const Simulation& s) {
  return s.particles().radius[0] - s.particles().position[0].y();
}

inline Simulation make(const Scene& s) { return Simulation(s, scene_particles(s)); }

}  // namespace grainbridge::dem::testing
