#include "coarse_grain/accumulation/sums.hpp"

#include <algorithm>
#include <cmath>

namespace grainbridge::coarse_grain {

namespace {

template <class S, class F>
void for_each_particle_array(S& s, F&& f) {
  f(s.mass), f(s.volume), f(s.momentum), f(s.momentum_flux);
}

template <class S, class F>
void for_each_contact_array(S& s, F&& f) {
  f(s.contact), f(s.capillary);
  for (auto& b : s.boundary) f(b);
}

template <class S, class F>
void for_each_array(S& s, F&& f) {
  for_each_particle_array(s, f);
  for_each_contact_array(s, f);
}

void scale(std::vector<double>& v, double factor) {
  for (auto& x : v) x *= factor;
}

}  // namespace

Sums::Sums(unsigned needs_, std::size_t points_) : needs(needs_), points(points_) {
  const auto allocate = [&](std::vector<double>& v, unsigned flag, std::size_t components) {
    if (needs & flag) v.assign(points * components, 0.0);
  };
  allocate(mass, need::mass, 1);
  allocate(volume, need::volume, 1);
  allocate(momentum, need::momentum, 3);
  allocate(momentum_flux, need::momentum_flux, 9);
  allocate(contact, need::contact, 9);
  allocate(capillary, need::capillary, 9);
  for (auto& b : boundary) allocate(b, need::boundary, 3);
}

void Sums::add(const Sums& other) {
  std::vector<const std::vector<double>*> sources;
  for_each_array(other, [&](const std::vector<double>& v) { sources.push_back(&v); });
  std::size_t k = 0;
  for_each_array(*this, [&](std::vector<double>& v) {
    const auto& src = *sources[k++];
    for (std::size_t i = 0; i < v.size(); ++i) v[i] += src[i];
  });
  frames += other.frames;
  contact_frames += other.contact_frames;
}

void Sums::to_mean() {
  if (frames > 0) for_each_particle_array(*this, [&](std::vector<double>& v) { scale(v, 1.0 / frames); });
  if (contact_frames > 0)
    for_each_contact_array(*this, [&](std::vector<double>& v) { scale(v, 1.0 / contact_frames); });
  frames = std::min<std::size_t>(frames, 1);
  contact_frames = std::min<std::size_t>(contact_frames, 1);
}

std::optional<std::pair<std::string, std::size_t>> Sums::first_non_finite() const {
  const std::pair<const std::vector<double>*, const char*> arrays[] = {
      {&mass, "mass"},
      {&volume, "radius"},
      {&momentum, "mass and velocity"},
      {&momentum_flux, "mass and velocity"},
      {&contact, "contact force and branch vector"},
      {&capillary, "capillary force and branch vector"}};
  const auto components = [&](const std::vector<double>& v) { return points == 0 ? 1 : v.size() / points; };
  for (const auto& [v, inputs] : arrays)
    for (std::size_t i = 0; i < v->size(); ++i)
      if (!std::isfinite((*v)[i])) return std::pair{std::string(inputs), i / components(*v)};
  for (const auto& b : boundary)
    for (std::size_t i = 0; i < b.size(); ++i)
      if (!std::isfinite(b[i])) return std::pair{std::string("wall contact force"), i / 3};
  return std::nullopt;
}

void Sums::clear() {
  for_each_array(*this, [](std::vector<double>& v) { std::fill(v.begin(), v.end(), 0.0); });
  frames = contact_frames = 0;
}

}  // namespace grainbridge::coarse_grain
