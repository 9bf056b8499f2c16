#include "coupling/calibration/fields_cells.hpp"

#include <algorithm>
#include <cmath>

#include "coarse_grain/fields/derived_fields.hpp"
#include "coarse_grain/fields/fields.hpp"
#include "common/error.hpp"

namespace grainbridge::calibration {

namespace {

// A dataset over the xy grid with `components` values per point (1, 3, or 9 for a 3x3 tensor).
std::vector<double> read_field(const coarse_grain::Fields& fields, const std::filesystem::path& path,
                               const std::string& name, int components) {
  if (!fields.has(name))
    throw InputError(path.string() + ": /fields: dataset '" + name +
                     "': missing, calibration needs it (coarse-grain with --fields including it)");
  const auto& a = fields.at(name);
  if (a.components != components)
    throw InputError(path.string() + ": /fields: dataset '" + name + "': expected [ny][nx]" +
                     std::string(components == 9   ? "[3][3]"
                                 : components == 3 ? "[3]"
                                                   : "") +
                     " over the xy grid");
  return a.values;
}

std::vector<double> read_optional(const coarse_grain::Fields& fields, const std::filesystem::path& path,
                                  const std::string& name, int components, std::vector<std::string>& notes) {
  if (fields.has(name)) return read_field(fields, path, name, components);
  notes.push_back("dataset '" + name + "' absent");
  return {};
}

double parameter_or(const coarse_grain::Fields& fields, const std::string& name, double given) {
  if (given > 0.0) return given;
  const auto it = fields.parameters.find(name);
  return it == fields.parameters.end() ? 0.0 : it->second;
}

PlaneStress plane(const std::vector<double>& tensor, std::size_t k) {
  return {tensor[9 * k + 0], tensor[9 * k + 4], 0.5 * (tensor[9 * k + 1] + tensor[9 * k + 3])};
}

// gamma_dot = 2 sqrt(((Dxx - Dyy)/2)^2 + Dxy^2) from the strain-rate tensor (docs/calibration.md, "Input:
// FIELDS.h5").
double median(std::vector<double> v) {
  if (v.empty()) return std::nan("");
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2), v.end());
  return v[v.size() / 2];
}

}  // namespace

void set_distances(Cells& cells, const std::vector<bool>& from, const std::vector<bool>& to, int nx, int ny,
                   double CellSample::*distance) {
  auto index = [nx](int i, int j) { return static_cast<std::size_t>(j) * nx + i; };
  std::vector<std::size_t> boundary;  // cells of `to` with a neighbour outside `to`
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      if (!to[index(i, j)]) continue;
      const bool edge = (i > 0 && !to[index(i - 1, j)]) || (i + 1 < nx && !to[index(i + 1, j)]) ||
                        (j > 0 && !to[index(i, j - 1)]) || (j + 1 < ny && !to[index(i, j + 1)]);
      if (edge) boundary.push_back(index(i, j));
    }
  for (std::size_t k = 0; k < cells.size(); ++k) {
    if (!from[k]) continue;
    double best = std::numeric_limits<double>::infinity();
    for (std::size_t b : boundary)
      best = std::min(best, std::hypot(cells[k].x - cells[b].x, cells[k].y - cells[b].y));
    cells[k].*distance = boundary.empty() ? unknown : best;
  }
}

FieldsCells read_fields_cells(const std::filesystem::path& path, const FieldsCellsOptions& options) {
  const auto root = coarse_grain::read_fields(path);
  if (root.grid.resolved_dimensions != 2)
    throw InputError(path.string() + ": calibration needs xy fields (coarse-grain with --coordinates xy)");
  FieldsCells out;
  out.particle_diameter = parameter_or(root, "mean_diameter", options.particle_diameter);
  out.particle_density = parameter_or(root, "particle_density", options.particle_density);
  out.width = parameter_or(root, "width", 0.0);
  const auto recorded = [&](const char* name) {
    const auto it = root.parameters.find(name);
    return it == root.parameters.end() ? std::nullopt : std::optional(it->second);
  };
  out.contact_angle = recorded("contact_angle");
  out.surface_tension = recorded("surface_tension");
  out.capillary_force_scale = recorded("capillary_force_scale");
  if (out.particle_diameter <= 0.0)
    throw InputError(path.string() + ": no mean_diameter attribute: give --particle-diameter");
  if (out.particle_density <= 0.0)
    throw InputError(path.string() + ": no particle_density attribute: give --density");

  const auto p = read_field(root, path, "pressure", 1);
  const auto tau = read_field(root, path, "shear_stress", 1);
  const auto inertial = read_field(root, path, "inertial_number", 1);
  const bool lab = options.shear_frame == analysis::ShearFrame::lab;
  const auto eps_lab = lab ? read_field(root, path, "shear_strain_rate_paper", 1) : std::vector<double>{};
  const auto phi = read_field(root, path, "solid_fraction", 1);
  const auto p_err = read_optional(root, path, "pressure_error", 1, out.notes);
  const auto tau_err = read_optional(root, path, "shear_stress_error", 1, out.notes);
  const auto stress = read_optional(root, path, "stress", 9, out.notes);
  const auto strain_rate = read_optional(root, path, "strain_rate", 9, out.notes);
  const auto cap = read_optional(root, path, "stress_capillary", 9, out.notes);
  const auto velocity = read_optional(root, path, "velocity", 3, out.notes);
  const auto boundary_force = read_optional(root, path, "boundary_force", 3, out.notes);
  const auto shear_rate =
      root.has("shear_rate") ? read_field(root, path, "shear_rate", 1) : std::vector<double>{};
  if (stress.empty())
    out.notes.push_back("capillary stress projected on its own shear direction (co-axial assumption)");

  const auto& grid = root.grid;
  const std::size_t nx = static_cast<std::size_t>(grid.n[0]), ny = static_cast<std::size_t>(grid.n[1]);
  out.cells.resize(nx * ny);
  std::vector<bool> dense(nx * ny), flowing(nx * ny), bed(nx * ny);
  const double eps_crit = options.interface_factor * options.omega;
  std::vector<double> bed_phi;
  for (std::size_t k = 0; k < nx * ny; ++k) {
    auto& c = out.cells[k];
    const auto centre = grid.point(static_cast<int>(k % nx), static_cast<int>(k / nx));
    c.x = centre.x();
    c.y = centre.y();
    c.pressure = p[k];
    c.shear_stress = tau[k];
    c.inertial_number = inertial[k];
    c.solid_fraction = std::isfinite(phi[k]) ? phi[k] : 0.0;
    c.pressure_error = p_err.empty() ? unknown : p_err[k];
    c.shear_stress_error = tau_err.empty() ? unknown : tau_err[k];
    if (!cap.empty()) c.capillary = plane(cap, k);
    c.has_capillary = !cap.empty() && std::isfinite(c.capillary.xx) && std::isfinite(c.capillary.xy);
    c.stress = stress.empty() ? c.capillary : plane(stress, k);
    c.shear_rate = !shear_rate.empty()   ? shear_rate[k]
                   : strain_rate.empty() ? c.inertial_number * std::sqrt(c.pressure / out.particle_density) /
                                               out.particle_diameter
                                         : coarse_grain::shear_rate_of(&strain_rate[9 * k], 2);
    c.shear_strain_rate = lab ? eps_lab[k] : analysis::shear_frame_scale(options.shear_frame) * c.shear_rate;
    if (!velocity.empty()) {
      c.velocity_x = velocity[3 * k];
      c.velocity_y = velocity[3 * k + 1];
    }
    if (!boundary_force.empty()) {
      c.boundary_force_x = boundary_force[3 * k];
      c.boundary_force_y = boundary_force[3 * k + 1];
    }
    if (options.drum_radius > 0.0)
      c.distance_to_wall = options.drum_radius - options.lifter_diameter - std::hypot(c.x, c.y);
  }
  const double phi_max = [&] {
    std::vector<double> v;
    for (const auto& c : out.cells) v.push_back(c.solid_fraction);
    std::sort(v.begin(), v.end());
    return v[static_cast<std::size_t>(0.99 * static_cast<double>(v.size() - 1))];
  }();
  for (std::size_t k = 0; k < nx * ny; ++k) {
    const auto& c = out.cells[k];
    const bool is_flowing = std::isfinite(c.shear_strain_rate) && std::abs(c.shear_strain_rate) > eps_crit;
    if (c.solid_fraction > 0.5 * phi_max && !is_flowing) bed_phi.push_back(c.solid_fraction);
  }
  out.phi_bed = median(bed_phi);
  if (!std::isfinite(out.phi_bed)) out.phi_bed = phi_max;
  double layer_sum = 0.0;
  int layer_n = 0;
  for (std::size_t k = 0; k < nx * ny; ++k) {
    const auto& c = out.cells[k];
    dense[k] = c.solid_fraction >= 0.5 * out.phi_bed;
    flowing[k] = dense[k] && std::isfinite(c.shear_strain_rate) && std::abs(c.shear_strain_rate) > eps_crit;
    bed[k] = dense[k] && !flowing[k];
    out.cells[k].flowing = flowing[k];
    if (flowing[k]) {
      layer_sum += c.solid_fraction;
      ++layer_n;
    }
  }
  out.phi_layer = layer_n > 0 ? layer_sum / layer_n : std::nan("");
  std::vector<bool> empty(dense.size());
  std::transform(dense.begin(), dense.end(), empty.begin(), [](bool d) { return !d; });
  set_distances(out.cells, dense, empty, static_cast<int>(nx), static_cast<int>(ny),
                &CellSample::distance_to_surface);
  set_distances(out.cells, flowing, bed, static_cast<int>(nx), static_cast<int>(ny),
                &CellSample::distance_to_interface);
  std::erase_if(out.cells, [](const CellSample& c) {
    return !std::isfinite(c.pressure) || !std::isfinite(c.shear_stress) ||
           !std::isfinite(c.inertial_number) || c.solid_fraction <= 0.0;
  });
  return out;
}

}  // namespace grainbridge::calibration
