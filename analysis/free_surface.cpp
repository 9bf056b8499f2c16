#include "analysis/free_surface.hpp"

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "common/error.hpp"

namespace grainbridge::analysis {

void check_plane_field(const coarse_grain::Grid& grid, std::span<const double> field, const char* name) {
  if (grid.n[2] != 1 || grid.n[0] < 2 || grid.n[1] < 2)
    throw InputError(std::string("analysis of '") + name +
                     "': expected a 2D (x, y) grid of at least 2 x 2 cells");
  if (field.size() != grid.size())
    throw InputError(std::string("field '") + name + "': expected " + std::to_string(grid.size()) +
                     " values (ny x nx), got " + std::to_string(field.size()));
}

double bed_solid_fraction(std::span<const double> solid_fraction, double percentile) {
  std::vector<double> filled;
  for (double phi : solid_fraction)
    if (phi > 0.0 && std::isfinite(phi)) filled.push_back(phi);
  if (filled.empty()) throw InputError("solid_fraction: expected a bed, every cell is empty");
  const auto k = static_cast<std::size_t>(std::clamp(percentile, 0.0, 1.0) * (filled.size() - 1));
  std::nth_element(filled.begin(), filled.begin() + k, filled.end());
  return filled[k];
}

namespace {

// Top of the densest run of cells at or above `level` in column i, interpolated linearly to the
// crossing with the cell above. Runs are weighted by their summed solid fraction, so a particle
// flying above the bed (a short, dilute run) never wins over the bed itself.
std::optional<double> column_surface(const coarse_grain::Grid& grid, std::span<const double> phi, int i,
                                     double level) {
  int best_top = -1;
  double best_mass = 0.0, mass = 0.0;
  for (int j = 0; j < grid.n[1]; ++j) {
    const double v = phi[grid.index(i, j)];
    if (v >= level) {
      mass += v;
      const bool run_ends = j + 1 == grid.n[1] || phi[grid.index(i, j + 1)] < level;
      if (run_ends && mass > best_mass) best_mass = mass, best_top = j;
      if (run_ends) mass = 0.0;
    }
  }
  if (best_top < 0 || best_top + 1 == grid.n[1]) return std::nullopt;  // no bed, or bed fills the column
  const double below = phi[grid.index(i, best_top)];
  const double above = phi[grid.index(i, best_top + 1)];
  const double t = (below - level) / (below - above);
  return grid.point(i, best_top).y() + t * grid.spacing[1];
}

// Keeps the longest piece of consecutive columns whose heights do not jump.
Polyline longest_continuous_piece(const std::vector<std::optional<Point2>>& columns, double max_jump) {
  Polyline best, current;
  auto close_piece = [&] {
    if (current.size() > best.size()) best = current;
    current.clear();
  };
  for (const auto& p : columns) {
    if (!p) {
      close_piece();
      continue;
    }
    if (!current.empty() && std::abs(p->y() - current.back().y()) > max_jump) close_piece();
    current.push_back(*p);
  }
  close_piece();
  return best;
}

}  // namespace

FreeSurface extract_free_surface(const coarse_grain::Grid& grid, std::span<const double> solid_fraction,
                                 const FreeSurfaceOptions& options) {
  check_plane_field(grid, solid_fraction, "solid_fraction");
  FreeSurface surface;
  surface.bed_solid_fraction =
      options.bed_solid_fraction.value_or(bed_solid_fraction(solid_fraction, options.bed_percentile));
  surface.level = options.level_fraction * surface.bed_solid_fraction;
  std::vector<std::optional<Point2>> columns(grid.n[0]);
  for (int i = 0; i < grid.n[0]; ++i)
    if (auto y = column_surface(grid, solid_fraction, i, surface.level))
      columns[i] = Point2(grid.point(i, 0).x(), *y);
  surface.points = longest_continuous_piece(columns, options.max_jump_cells * grid.spacing[1]);
  return surface;
}

}  // namespace grainbridge::analysis
