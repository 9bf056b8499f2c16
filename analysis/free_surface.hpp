#pragma once
// The free surface of the bed: the solid-fraction iso-line at half the bed value
// (docs/analysis.md), extracted column by column on a 2D (x, y) grid.
#include <span>

#include "analysis/polyline.hpp"
#include "coarse_grain/grid.hpp"

namespace grainbridge::analysis {

struct FreeSurfaceOptions {
  double level_fraction = 0.5;               // iso-line at level_fraction * bed value
  double bed_percentile = 0.9;               // bed value = this percentile of the non-empty cells
  std::optional<double> bed_solid_fraction;  // overrides the percentile when given
  // A step larger than this (in cells of y) between neighbouring columns ends a piece: 6 cells is a
  // local slope of 80.5 deg, steeper than any rolling or cohesive surface measured here (a steep
  // wet upper end reaches 5 cells), and what is left are gaps, not surface.
  double max_jump_cells = 6.0;
};

struct FreeSurface {
  Polyline points;  // one point per column of the bed, increasing x
  double bed_solid_fraction = 0.0;
  double level = 0.0;  // the iso-value used
};

// Cells of a 2D field: values indexed [j][i] as in coarse_grain::Grid::index. InputError on a size mismatch.
void check_plane_field(const coarse_grain::Grid& grid, std::span<const double> field, const char* name);

double bed_solid_fraction(std::span<const double> solid_fraction, double percentile);

FreeSurface extract_free_surface(const coarse_grain::Grid& grid, std::span<const double> solid_fraction,
                                 const FreeSurfaceOptions& options = {});

}  // namespace grainbridge::analysis
