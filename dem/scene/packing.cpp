#include "dem/scene/packing.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace grainbridge::dem {

namespace {
constexpr double lattice_gap = 1.02;  // lattice spacing / largest diameter

// Where the lattice's centres may lie: within rho_max of the axis, between z_lo and z_hi.
struct Room {
  double a, rho_max, z_lo, z_hi;
};

Room room(const DrumWalls& w, double d_max) {
  const double a = lattice_gap * d_max;
  const double r_max = 0.5 * d_max;
  const double margin = a - d_max;  // covers the jitter
  return {a, w.radius - w.lifter_diameter - r_max - margin, r_max + margin, w.depth - r_max - margin};
}

std::string metres(double x) {
  std::ostringstream out;
  out.precision(4);
  out << x << " m";
  return out.str();
}
}  // namespace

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
  const auto [a, rho_max, z_lo, z_hi] = room(drum.walls, d_max);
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

std::string packing_obstacle(const DrumSettings& drum, double d_max) {
  const DrumWalls& w = drum.walls;
  const Room r = room(w, d_max);
  const double clearance = 2.0 * (r.a - d_max);  // the lattice slack, on both sides
  std::string why;
  if (r.z_hi < r.z_lo)
    why = "the drum's depth " + metres(w.depth) + " between the end plates is below the " +
          metres(d_max + clearance) + " that one particle needs";
  if (r.rho_max <= 0.0)
    why += (why.empty() ? "" : ", and ") + std::string("the drum's radius ") + metres(w.radius) +
           (w.lifter_diameter > 0.0 ? " less its lifters' diameter " + metres(w.lifter_diameter) : "") +
           " is not above the " + metres(0.5 * (d_max + clearance)) + " that one particle needs";
  return why;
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
