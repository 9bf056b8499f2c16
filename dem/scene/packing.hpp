#pragma once
// Generated packings: radii uniform on [d(1-s)/2, d(1+s)/2], placed without overlap on a jittered
// cubic lattice inside the drum, filled from the bottom up. The random numbers come from
// std::mt19937_64 (its output sequence is fixed by the C++ standard) mapped to [0, 1) by our own
// 53-bit rule, so a seed gives the same packing with any standard library.
#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include "dem/scene/scene.hpp"

namespace grainbridge::dem {

class PortableRng {
 public:
  explicit PortableRng(std::uint64_t seed) : engine_(seed) {}
  double uniform() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }  // [0, 1)
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
  std::string state() const;
  void restore(const std::string& state);

 private:
  std::mt19937_64 engine_;
};

// Lattice sites available in the drum for particles of diameter up to d_max, lowest first; at
// most `wanted` of them (a large drum holds billions of sites that a packing of a few does not use).
std::vector<Vec3> packing_sites(const DrumSettings& drum, double d_max, std::size_t wanted);
// Why not one lattice site is left for particles of diameter up to d_max: the drum's depth between
// the end plates, or its radius less the lifters, against the room one particle needs; empty when
// a site is left.
std::string packing_obstacle(const DrumSettings& drum, double d_max);
std::vector<ExplicitParticle> generate_packing(const GeneratedPacking& packing, const DrumSettings& drum,
                                               PortableRng& rng);

}  // namespace grainbridge::dem
