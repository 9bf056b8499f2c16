#pragma once
// The key of the spatial sort ([neighbour] sort, docs/scenes.md), in one process or spread over
// domains: cells one cut-off wide from the particles' lower corner, in columns across their
// longest extent. The cells are taken column after column (the longest axis slowest, the shortest
// fastest), so a particle's partners lie near it in memory (in its own column or the next), and a
// range of columns, which is what each thread's block of rows becomes, meets the next range across
// one cross-section of the bed: the rows whose data the two threads share are few.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>

#include "common/frame.hpp"

namespace grainbridge::dem {

struct ColumnOrder {
  Vec3 lo = Vec3::Zero();
  double cell = 1.0;
  std::array<int, 3> axis{0, 1, 2};  // slowest to fastest: longest extent first, ties by axis

  // The order of particles spanning the box [lo, hi].
  static ColumnOrder of(const Vec3& lo, const Vec3& hi, double cell) {
    ColumnOrder o{lo, cell, {0, 1, 2}};
    Vec3 extent = hi - lo;
    for (int a = 0; a < 3; ++a)
      if (!std::isfinite(extent[a])) extent[a] = 0.0;  // only in a step about to stop
    std::stable_sort(o.axis.begin(), o.axis.end(), [&](int a, int b) { return extent[a] > extent[b]; });
    return o;
  }

  // The cell's place in the order: 21 bits per axis.
  std::uint64_t key(const Vec3& x) const {
    std::uint64_t code = 0;
    for (const int a : axis) {
      const double c = (x[a] - lo[a]) / cell;  // not finite only in a step about to stop
      code = code << 21 | static_cast<std::uint64_t>(std::isfinite(c) ? std::clamp(c, 0.0, 2e6) : 0.0);
    }
    return code;
  }
};

}  // namespace grainbridge::dem
