#pragma once
// A regular grid of coarse-graining points, shared by the coarse-grainer (which fills fields on
// it) and the drum analysis (which reads them). Points are cell centres
// origin + (i + 1/2, j + 1/2, k + 1/2) * spacing; unresolved directions have n = 1.
#include <Eigen/Core>
#include <array>
#include <cstddef>

namespace grainbridge::coarse_grain {

using Vec3 = Eigen::Vector3d;

// The most points a grid may have (1.6 GB a field of doubles): beyond it a grid is refused as bad
// input before any memory is taken.
inline constexpr double max_grid_points = 2e8;

struct Grid {
  Vec3 origin = Vec3::Zero();   // lower corner (m)
  Vec3 spacing = Vec3::Ones();  // cell size (m)
  std::array<int, 3> n{1, 1, 1};
  int resolved_dimensions = 2;  // 2: (x, y) averaged over z; 3: (x, y, z)

  std::size_t size() const { return static_cast<std::size_t>(n[0]) * n[1] * n[2]; }
  // Row-major with x fastest: index = (k * ny + j) * nx + i, i.e. arrays [k][j][i].
  std::size_t index(int i, int j, int k = 0) const {
    return (static_cast<std::size_t>(k) * n[1] + j) * n[0] + i;
  }
  Vec3 point(int i, int j, int k = 0) const {
    return origin + Vec3((i + 0.5) * spacing[0], (j + 0.5) * spacing[1], (k + 0.5) * spacing[2]);
  }
  double cell_area() const { return spacing[0] * spacing[1]; }
  double cell_volume() const { return spacing[0] * spacing[1] * spacing[2]; }
};

}  // namespace grainbridge::coarse_grain
