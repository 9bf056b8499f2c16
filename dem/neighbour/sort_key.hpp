#pragma once
// The key of the spatial sort ([neighbour] sort, docs/scenes.md), in one process or spread over
// domains: cells one cut-off wide from the lower corner of all particles' bounding box, taken slab
// after slab across its longest extent (a slab: the cells of one index along that axis), and
// within a slab along the next longest axis, then the shortest. A particle's partners then lie near
// it in memory (in its own slab or the next), and a range of slabs, which is what each thread's
// block of rows becomes, meets the next range across one cross-section of the bed: the rows whose
// data two threads share are few.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>

#include "common/frame.hpp"

namespace grainbridge::dem {

// The bounding box of the positions added. Only in a step about to stop is a coordinate not finite:
// a NaN is left out, whichever position comes first, and an infinite one leaves its axis an
// extent that SlabOrder takes as 0.
struct Bounds {
  Vec3 lo = Vec3::Constant(std::numeric_limits<double>::infinity());
  Vec3 hi = Vec3::Constant(-std::numeric_limits<double>::infinity());
  void add(const Vec3& x) { lo = lo.cwiseMin(x), hi = hi.cwiseMax(x); }
};

struct SlabOrder {
  Vec3 lo = Vec3::Zero();
  double cell = 1.0;
  std::array<int, 3> axis{0, 1, 2};  // slowest to fastest: longest extent first, ties by axis

  static constexpr int bits = 21;           // per axis
  static constexpr double max_index = 2e6;  // < 2^21: an index never spills into the next field

  // The order of particles whose bounding box is `box`.
  static SlabOrder of(const Bounds& box, double cell) {
    SlabOrder o{box.lo, cell, {0, 1, 2}};
    Vec3 extent = box.hi - box.lo;
    for (int a = 0; a < 3; ++a)
      if (!std::isfinite(extent[a])) extent[a] = 0.0;
    std::stable_sort(o.axis.begin(), o.axis.end(), [&](int a, int b) { return extent[a] > extent[b]; });
    return o;
  }

  // The cell's place in the order.
  std::uint64_t key(const Vec3& x) const {
    std::uint64_t code = 0;
    for (const int a : axis) {
      const double c = (x[a] - lo[a]) / cell;  // not finite only in a step about to stop
      code =
          code << bits | static_cast<std::uint64_t>(std::isfinite(c) ? std::clamp(c, 0.0, max_index) : 0.0);
    }
    return code;
  }
};

}  // namespace grainbridge::dem
