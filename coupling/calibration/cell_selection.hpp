#pragma once
// Which cells enter the fit (docs/calibration.md, "Cell selection"). Each criterion is a parameter; a
// criterion whose input is unknown for a cell (NaN distance, missing error) is skipped and counted as such.
#include <string>
#include <string_view>
#include <vector>

#include "common/toml_input.hpp"
#include "coupling/calibration/cell_sample.hpp"

namespace grainbridge::calibration {

struct SelectionCriteria {
  double omega = 0.0;                 // rad/s, drum rotation
  double interface_factor = 10.0;     // |eps_s| > interface_factor * omega (paper's interface)
  double shear_rate_factor = 20.0;    // gamma_dot > shear_rate_factor * omega
  double particle_diameter = 2.0e-3;  // m
  double surface_distance_d = 2.0;    // zeta > this many d below the free surface
  double bed_fraction = 0.8;          // phi > bed_fraction * phi_bed
  double phi_bed = 0.6;               // solid fraction of the bed
  double interface_distance_d = 2.0;  // > this many d from the flow-solid interface
  double min_inertial_number = 1e-3;
  double wall_distance = 0.0;           // m, 3 w for a CG width w
  double max_mu_relative_error = 0.10;  // block-error of mu = tau/P
};

// The ranges of calibrate's selection options, by the name a sweep spec's [calibrate] table gives
// them (the option is --NAME with dashes): one list, so that a spec refuses what calibrate would,
// before any DEM runs.
struct SelectionOptionBounds {
  const char* key;
  Bounds bounds;
};
inline const SelectionOptionBounds selection_option_bounds[] = {
    {"shear_rate_factor", Bounds::positive()},       {"surface_distance_d", Bounds::non_negative()},
    {"bed_fraction", Bounds::closed(0.0, 1.0)},      {"interface_distance_d", Bounds::non_negative()},
    {"min_inertial_number", Bounds::non_negative()}, {"max_mu_error", Bounds::positive()},
    {"wall_distance_widths", Bounds::non_negative()}};
Bounds selection_bounds(std::string_view key);  // of one of selection_option_bounds' keys

struct SelectionReport {
  int cells = 0;     // cells offered
  int selected = 0;  // cells that passed every criterion
  // cells removed by each criterion (a cell failing several counts for the first), and the
  // criteria that could not be applied to some cells for lack of input
  std::vector<std::pair<std::string, int>> rejected_by;
  std::vector<std::pair<std::string, int>> not_applied;
  std::vector<std::string> warnings;  // e.g. fewer than 50 cells survive
};

inline constexpr int few_cells_warning = 50;

struct Selection {
  Cells cells;
  SelectionReport report;
};

Selection select_cells(const Cells& cells, const SelectionCriteria& criteria);

// Relative block error of mu = tau / P (errors added in quadrature); NaN if either is unknown.
double mu_relative_error(const CellSample& cell);

}  // namespace grainbridge::calibration
