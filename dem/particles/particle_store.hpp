#pragma once
// Struct-of-arrays particle store. The loops visit indices [0, owned); in a single process that is
// every particle. Under a domain decomposition the store also holds ghosts (copies of other
// domains' particles: they exert forces but are never integrated), flagged in `ghost`. Everything
// that must survive a re-ordering or a migration is keyed by `id`.
#include <cstdint>
#include <vector>

#include "common/frame.hpp"

namespace grainbridge::dem {

// Loops over fewer particles run on one thread: thread start-up would cost more than the work.
inline constexpr std::int64_t parallel_threshold = 512;

struct ParticleStore {
  std::vector<std::int64_t> id;
  std::vector<Vec3> position;           // m
  std::vector<Vec3> velocity;           // m/s
  std::vector<Vec3> angular_velocity;   // rad/s
  std::vector<Vec3> force;              // N
  std::vector<Vec3> torque;             // N m
  std::vector<double> radius;           // m
  std::vector<double> mass;             // kg
  std::vector<double> inverse_mass;     // 1/kg, 0 for a fixed particle
  std::vector<double> inverse_inertia;  // 1/(kg m^2), solid sphere I = 0.4 m r^2; 0 when fixed
  std::vector<std::uint8_t> fixed;
  // Under a domain decomposition (dem/parallel/domain.hpp) the ghosts stand among the owned
  // particles, every index in the particles' canonical order, and are flagged here; empty: none.
  std::vector<std::uint8_t> ghost;
  std::size_t owned = 0;

  std::size_t size() const { return id.size(); }
  bool is_ghost(std::size_t i) const { return !ghost.empty() && ghost[i] != 0; }
  void add(std::int64_t pid, const Vec3& x, const Vec3& v, const Vec3& w, double r, double density,
           bool is_fixed);
  // Renumbers the particles: new index k holds the particle that was at order[k].
  void permute(const std::vector<std::size_t>& order);
  double max_radius() const;
  double min_radius() const;
};

}  // namespace grainbridge::dem
