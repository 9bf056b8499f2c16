#include "dem/scene/packing.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace grainbridge::dem {

namespace {
constexpr double lattice_gap = 1.02;  // lattice spacing / largest diameter
}

std::string PortableRng::state() const {
  std::ostringstream out;
  out << engine_;
  return out.str();
}

void PortableRng::restore(const std::string& state) {
  std::istringstream in(state);
  in >> engine_;
}

std::vector<Vec3> packing_sites(const DrumSettings& drum, double d_max, std::size_t wanted) {
  const DrumWalls& w = drum.walls;
  const double a = lattice_gap * d_max;
  const double r_max = 0.5 * d_max;
  const double margin = a - d_max;  // covers the jitter
  const double rho_max = w.radius - w.lifter_diameter - r_max - margin;
  const double z_lo = r_max + margin, z_hi = w.depth - r_max - margin;
  std::vector<Vec3> sites;
  if (rho_max <= 0.0 || z_hi < z_lo) return sites;
  const auto n_xy = static_cast<std::int64_t>(std::floor(rho_max / a));
  const auto n_z = static_cast<std::int64_t>(std::floor((z_hi - z_lo) / a)) + 1;
  for (std::int64_t iy = -n_xy; iy <= n_xy; ++iy)
    for (std::int64_t ix = -n_xy; ix <= n_xy; ++ix) {
      const double x = ix * a, y = iy * a;
      if (std::hypot(x, y) > rho_max) continue;
      for (std::int64_t iz = 0; iz < n_z && sites.size() < wanted; ++iz)
        sites.emplace_back(x, y, z_lo + iz * a);
      if (sites.size() == wanted) return sites;
    }
  return sites;  // generated in increasing y, then x, then z: lowest first
}

std::vector<ExplicitParticle> generate_packing(const GeneratedPacking& packing, const DrumSettings& drum,
                                               PortableRng& rng) {
  const double d_max = packing.diameter * (1.0 + packing.size_spread);
  const std::vector<Vec3> sites = packing_sites(drum, d_max, static_cast<std::size_t>(packing.count));
  const double a = lattice_gap * d_max;
  std::vector<ExplicitParticle> out;
  const std::size_t count = sites.size();
  out.reserve(count);
  for (std::size_t k = 0; k < count; ++k) {
    ExplicitParticle p;
    const double d = packing.diameter * (1.0 + packing.size_spread * (2.0 * rng.uniform() - 1.0));
    p.radius = 0.5 * d;
    const double jitter = 0.25 * (a - d_max);  // two neighbours close in by < a - d_max
    p.position = sites[k];
    for (int axis = 0; axis < 3; ++axis) p.position[axis] += rng.uniform(-jitter, jitter);
    out.push_back(p);
  }
  return out;
}

}  // namespace grainbridge::dem
