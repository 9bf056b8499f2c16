#include "dem/particles/particle_store.hpp"

#include <algorithm>
#include <numbers>

#include "common/reorder.hpp"

namespace grainbridge::dem {

void ParticleStore::add(std::int64_t pid, const Vec3& x, const Vec3& v, const Vec3& w, double r,
                        double density, bool is_fixed) {
  const double m = density * 4.0 / 3.0 * std::numbers::pi * r * r * r;
  id.push_back(pid);
  position.push_back(x);
  velocity.push_back(is_fixed ? Vec3::Zero() : v);
  angular_velocity.push_back(is_fixed ? Vec3::Zero() : w);
  force.push_back(Vec3::Zero());
  torque.push_back(Vec3::Zero());
  radius.push_back(r);
  mass.push_back(m);
  inverse_mass.push_back(is_fixed ? 0.0 : 1.0 / m);
  inverse_inertia.push_back(is_fixed ? 0.0 : 1.0 / (0.4 * m * r * r));
  fixed.push_back(is_fixed ? 1 : 0);
  owned = id.size();
}

void ParticleStore::permute(const std::vector<std::size_t>& order) {
  const auto reorder = [&](auto& values) { reorder_rows(values, order); };
  reorder(id), reorder(position), reorder(velocity), reorder(angular_velocity), reorder(force);
  reorder(torque), reorder(radius), reorder(mass), reorder(inverse_mass), reorder(inverse_inertia);
  reorder(fixed);
  if (!ghost.empty()) reorder(ghost);
}

double ParticleStore::max_radius() const {
  return radius.empty() ? 0.0 : *std::max_element(radius.begin(), radius.end());
}

double ParticleStore::min_radius() const {
  return radius.empty() ? 0.0 : *std::min_element(radius.begin(), radius.end());
}

}  // namespace grainbridge::dem
