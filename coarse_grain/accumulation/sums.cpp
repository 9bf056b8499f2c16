#include "coarse_grain/accumulation/sums.hpp"

namespace grainbridge::coarse_grain {

namespace {

template <class S, class F>
void for_each_array(S& s, F&& f) {
  f(s.mass), f(s.volume), f(s.momentum), f(s.momentum_flux), f(s.contact), f(s.capillary);
  for (auto& b : s.boundary) f(b);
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
}

void Sums::scale(double factor) {
  for_each_array(*this, [&](std::vector<double>& v) {
    for (auto& x : v) x *= factor;
  });
}

}  // namespace grainbridge::coarse_grain
