#include "coupling/calibration/cell_selection.hpp"

#include <cmath>
#include <functional>
#include <map>
#include <stdexcept>

namespace grainbridge::calibration {

Bounds selection_bounds(std::string_view key) {
  for (const auto& [name, bounds] : selection_option_bounds)
    if (key == name) return bounds;
  throw std::logic_error("selection_bounds: no option '" + std::string(key) + "'");
}

double mu_relative_error(const CellSample& c) {
  return std::hypot(c.shear_stress_error / c.shear_stress, c.pressure_error / c.pressure);
}

namespace {

// A criterion returns true (keep), false (reject) or NaN-input (not applicable) via `known`.
struct Criterion {
  std::string name;
  std::function<double(const CellSample&)> value;  // NaN: input unknown
  std::function<bool(double)> keep;
};

std::vector<Criterion> criteria_of(const SelectionCriteria& s) {
  const double d = s.particle_diameter;
  auto above = [](double limit) { return [limit](double v) { return v > limit; }; };
  return {
      {"positive_pressure", [](const CellSample& c) { return c.pressure; }, above(0.0)},
      {"flowing_eps_s", [](const CellSample& c) { return std::abs(c.shear_strain_rate); },
       above(s.interface_factor * s.omega)},
      {"flowing_shear_rate", [](const CellSample& c) { return c.shear_rate; },
       above(s.shear_rate_factor * s.omega)},
      {"surface_distance", [](const CellSample& c) { return c.distance_to_surface; },
       above(s.surface_distance_d * d)},
      {"bed_solid_fraction", [](const CellSample& c) { return c.solid_fraction; },
       above(s.bed_fraction * s.phi_bed)},
      {"interface_distance", [](const CellSample& c) { return c.distance_to_interface; },
       above(s.interface_distance_d * d)},
      {"inertial_number", [](const CellSample& c) { return c.inertial_number; },
       above(s.min_inertial_number)},
      {"wall_distance", [](const CellSample& c) { return c.distance_to_wall; }, above(s.wall_distance)},
      {"mu_error", mu_relative_error, [limit = s.max_mu_relative_error](double v) { return v < limit; }},
  };
}

}  // namespace

Selection select_cells(const Cells& cells, const SelectionCriteria& s) {
  const auto criteria = criteria_of(s);
  std::map<std::string, int> rejected, not_applied;
  Selection out;
  for (const auto& cell : cells) {
    bool keep = true;
    for (const auto& criterion : criteria) {
      const double v = criterion.value(cell);
      if (std::isnan(v)) {
        ++not_applied[criterion.name];
        continue;
      }
      if (!criterion.keep(v)) {
        ++rejected[criterion.name];
        keep = false;
        break;
      }
    }
    if (keep) out.cells.push_back(cell);
  }
  out.report.cells = static_cast<int>(cells.size());
  out.report.selected = static_cast<int>(out.cells.size());
  for (const auto& c : criteria) {
    if (rejected.count(c.name)) out.report.rejected_by.emplace_back(c.name, rejected[c.name]);
    if (not_applied.count(c.name)) out.report.not_applied.emplace_back(c.name, not_applied[c.name]);
  }
  if (out.report.selected < few_cells_warning) {
    out.report.warnings.push_back("only " + std::to_string(out.report.selected) +
                                  " cells survive the selection (fewer than " +
                                  std::to_string(few_cells_warning) + " makes the fit unreliable)");
  }
  return out;
}

}  // namespace grainbridge::calibration
