#pragma once
// The 2D (x, y) fields the drum analysis needs, taken from a FIELDS.h5 file (read by
// coarse_grain::read_fields, the one reader of that format; layout: docs/coarse-graining.md,
// "FIELDS.h5 layout") or coarse-grained from particle frames.
#include <filesystem>
#include <functional>
#include <optional>
#include <span>
#include <vector>

#include "analysis/flow_depth.hpp"
#include "coarse_grain/grid.hpp"
#include "coarse_grain/readers/read_frames.hpp"

namespace grainbridge::analysis {

struct PlaneFields {
  coarse_grain::Grid grid;
  std::vector<double> solid_fraction;     // [j][i]
  std::vector<double> shear_strain_rate;  // [j][i], 1/s: eps_dot_s in the frame asked for
  std::vector<double> velocity;           // [j][i][3], m/s; empty when the file has none
  std::optional<double> mean_diameter;    // m, from the /fields attributes when present
  std::optional<double> surface_tension;  // N/m, idem
};

// True if the file is HDF5 with a /fields group.
bool is_fields_file(const std::filesystem::path& path);

// InputError naming the file and the missing or malformed dataset (e.g. a 3D or 1D grid).
PlaneFields read_plane_fields(const std::filesystem::path& path, ShearFrame frame);

// Coarse-grains particle files (our snapshots, LIGGGHTS/LAMMPS dumps) into the plane fields of the
// analysis: Gaussian kernel of width width_d mean diameters in the (x, y) cross-section, averaged
// over z, with the coarse-grainer's default grid. InputError when no frame lies in the window.
PlaneFields coarse_grain_plane_fields(const std::vector<std::filesystem::path>& inputs,
                                      const coarse_grain::ReadOptions& read,
                                      std::optional<double> surface_tension, double width_d,
                                      ShearFrame frame);

using FrameSolidFractionVisit =
    std::function<void(double time, const coarse_grain::Grid& grid, std::span<const double> solid_fraction)>;

// Coarse-grains each frame alone, as coarse_grain_plane_fields does their mean (the same kernel,
// width and grid), and hands its solid fraction to visit. Returns the frames' mean diameter.
double for_each_frame_solid_fraction(const std::vector<std::filesystem::path>& inputs,
                                     const coarse_grain::ReadOptions& read, double width_d,
                                     const FrameSolidFractionVisit& visit);

}  // namespace grainbridge::analysis
