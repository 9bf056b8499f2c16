#pragma once
// Calibration cells from a coarse-grained FIELDS.h5 (docs/coarse-graining.md, "FIELDS.h5 layout"):
// an xy grid with pressure, shear_stress, inertial_number, shear_strain_rate_paper (lab frame),
// solid_fraction (+ stress_capillary, stress, strain_rate and _error twins when present).
// Distances to the free surface (phi = phi_bed / 2), to the flow-solid interface
// (|eps_s| = eps_crit) and to the drum mantle are computed on the grid.
#include <filesystem>
#include <string>
#include <vector>

#include "analysis/flow_depth.hpp"
#include "coupling/calibration/cell_sample.hpp"

namespace grainbridge::calibration {

struct FieldsCellsOptions {
  double omega = 0.0;                                                  // rad/s of the case
  double interface_factor = 10.0;                                      // eps_crit = interface_factor * omega
  analysis::ShearFrame shear_frame = analysis::ShearFrame::invariant;  // of eps_s
  double particle_diameter = 0.0;  // m; 0: the file's mean_diameter attribute
  double particle_density = 0.0;   // kg/m^3; 0: the file's particle_density attribute
  double drum_radius = 0.0;        // m; 0: no wall distance
  double lifter_diameter = 0.0;    // m, bulges protrude this far from the mantle
};

struct FieldsCells {
  Cells cells;  // every grid point with finite, positive-density data
  double particle_diameter = 0.0;
  double particle_density = 0.0;
  double width = 0.0;                   // CG kernel width from the file, 0 if not recorded
  std::optional<double> contact_angle;  // rad, of the file's capillary force scale when it records one
  std::optional<double> surface_tension, capillary_force_scale;  // N/m, N: when the file records them
  double phi_bed = 0.0;            // median solid fraction of the non-flowing dense cells
  double phi_layer = 0.0;          // mean solid fraction of the flowing cells below the surface
  std::vector<std::string> notes;  // what was missing or assumed
};

// InputError naming the file and dataset when a required dataset is missing or misshaped.
FieldsCells read_fields_cells(const std::filesystem::path& path, const FieldsCellsOptions& options);

// Nearest distance from every cell of `from` to any cell of `to` (cell centres), brute force
// over the boundary cells of `to`; NaN where `to` is empty.
void set_distances(Cells& cells, const std::vector<bool>& from, const std::vector<bool>& to, int nx, int ny,
                   double CellSample::*distance);

}  // namespace grainbridge::calibration
