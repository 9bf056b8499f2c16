#pragma once
// The Morton (Z-order) code of a position over cells of a given width from a corner: the key of
// the spatial sort ([neighbour] sort), in one process or spread over domains.
#include <algorithm>
#include <cmath>
#include <cstdint>

#include "common/frame.hpp"

namespace grainbridge::dem {

// The bits of x spread to every third bit (21 bits in, 63 out).
inline std::uint64_t spread_bits(std::uint64_t x) {
  x &= 0x1fffff;
  x = (x | x << 32) & 0x1f00000000ffff;
  x = (x | x << 16) & 0x1f0000ff0000ff;
  x = (x | x << 8) & 0x100f00f00f00f00f;
  x = (x | x << 4) & 0x10c30c30c30c30c3;
  x = (x | x << 2) & 0x1249249249249249;
  return x;
}

inline std::uint64_t morton_code(const Vec3& x, const Vec3& lo, double cell) {
  std::uint64_t code = 0;
  for (int a = 0; a < 3; ++a) {
    const double c = (x[a] - lo[a]) / cell;  // not finite only in a step about to stop
    code |= spread_bits(static_cast<std::uint64_t>(std::isfinite(c) ? std::clamp(c, 0.0, 2e6) : 0.0)) << a;
  }
  return code;
}

}  // namespace grainbridge::dem
