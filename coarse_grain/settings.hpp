#pragma once
// What a user asks for (command line or a [coarse_grain] TOML table), in metres or in mean
// diameters, and its resolution against the particle data into a CoarseGrainConfig: default
// width 0.5 d (Gauss), 1.7 d (Lucy) or 2 d bins (Heaviside); default spacing w/2 (Gauss), the
// same resolution for Lucy, one bin for Heaviside; the grid covers the particles' bounding box
// plus the kernel reach and the largest radius.
#include <filesystem>
#include <limits>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "coarse_grain/coarse_grainer.hpp"
#include "common/frame.hpp"
#include "common/toml_input.hpp"

namespace grainbridge::coarse_grain {

struct CoarseGrainSettings {
  KernelType kernel = KernelType::gauss;
  std::optional<double> width, width_d;      // m, or mean diameters
  std::optional<double> spacing, spacing_d;  // m, or mean diameters
  CoordinateKind coordinates = CoordinateKind::xy;
  std::string slab = "whole";             // "whole" | "core" (|z - T/2| < T/2 - 2d)
  std::optional<double> depth;            // m, drum depth T (end plates at 0 and T)
  std::optional<double> z_min, z_max;     // m, explicit slab
  Line line;                              // for coordinates = line
  std::vector<std::string> fields;        // empty: all the data supports
  std::optional<double> surface_tension;  // N/m
  double contact_angle = 0.0;             // rad, with the surface tension: F0 = pi gamma d cos(theta_C)
  double time_from = -std::numeric_limits<double>::infinity();
  double time_to = std::numeric_limits<double>::infinity();
  int threads = 0;
};

// What the frames hold, gathered in a first pass over them.
struct FrameSummary {
  Vec3 lo = Vec3::Constant(std::numeric_limits<double>::infinity());  // particle centres
  Vec3 hi = Vec3::Constant(-std::numeric_limits<double>::infinity());
  double max_radius = 0.0, diameter_sum = 0.0;
  Vec3 extent_lo = lo, extent_hi = hi;  // including the radii
  std::size_t particles = 0, frames = 0;
  void add(const Frame& frame);
  double mean_diameter() const;
};

CoarseGrainConfig resolve(const CoarseGrainSettings& settings, const FrameSummary& summary);

// A grid of the given spacing for the coordinates, covering [lo, hi] (space) widened by margin.
Grid covering_grid(const Coordinates& coordinates, const Vec3& lo, const Vec3& hi, double margin,
                   double spacing);

// Throws InputError(`what` + "would have more than 2e8 points: N x M cells" + `then`)
// unless a grid of these cell counts per axis has at most max_grid_points points. The counts stay
// in floating point until they are bounded: the cast of a count beyond INT_MAX (a spacing far below
// the extent, or a coordinate of 1e300) is undefined and came out as a single cell, a grid of
// garbage instead of this error. A NaN count fails the bound too.
void check_grid_points(std::span<const double> counts, const std::string& what, const std::string& then);

// Reads the keys of a [coarse_grain] table into settings (unknown keys are errors).
void read_settings(const TomlTable& table, CoarseGrainSettings& settings);
std::vector<std::string> split_field_list(const std::string& list);

}  // namespace grainbridge::coarse_grain
