#include "coupling/report/plane_fields_file.hpp"

#include <cmath>

#include "common/error.hpp"
#include "common/hdf5.hpp"

namespace grainbridge::coupling::report {

namespace {

// Origin, spacing and count of one axis from its cell-centre coordinates.
void read_axis(const h5::Location& grid_group, const char* name, coarse_grain::Grid& grid, int axis) {
  if (!grid_group.exists(name)) grid_group.fail(std::string("dataset '") + name + "': expected the cell-centre coordinates");
  const auto x = grid_group.read<double>(name).data;
  if (x.size() < 2) grid_group.fail(std::string("dataset '") + name + "': expected at least 2 coordinates");
  const double spacing = (x.back() - x.front()) / static_cast<double>(x.size() - 1);
  for (std::size_t k = 1; k < x.size(); ++k)
    if (!(std::abs(x[k] - x[k - 1] - spacing) <= 1e-6 * std::abs(spacing)) || !(spacing > 0.0))
      grid_group.fail(std::string("dataset '") + name + "': expected evenly spaced, increasing coordinates");
  grid.n[axis] = static_cast<int>(x.size());
  grid.spacing[axis] = spacing;
  grid.origin[axis] = x.front() - 0.5 * spacing;
}

std::vector<double> read_scalar(const h5::Location& fields, const char* name, const coarse_grain::Grid& grid) {
  if (!fields.exists(name)) fields.fail(std::string("dataset '") + name + "': missing; the analysis needs it");
  auto array = fields.read<double>(name);
  const h5::Dims expected{static_cast<hsize_t>(grid.n[1]), static_cast<hsize_t>(grid.n[0])};
  if (array.dims != expected)
    fields.fail(std::string("dataset '") + name + "': expected shape [" + std::to_string(grid.n[1]) + "][" +
                std::to_string(grid.n[0]) + "] (y, x)");
  return std::move(array.data);
}

// eps_dot_s from the values of the frame's dataset.
std::vector<double> in_frame(std::vector<double> values, coarse_grain::analysis::ShearFrame frame) {
  for (double& e : values) e *= coarse_grain::analysis::shear_frame_scale(frame);
  return values;
}

std::optional<double> optional_attribute(const h5::Location& fields, const char* name) {
  if (!fields.has_attribute(name)) return std::nullopt;
  return fields.double_attribute(name);
}

}  // namespace

bool is_fields_file(const std::filesystem::path& path) {
  if (!std::filesystem::is_regular_file(path) || !h5::is_hdf5(path)) return false;
  return h5::File::open(path).exists("fields");
}

PlaneFields read_plane_fields(const std::filesystem::path& path, coarse_grain::analysis::ShearFrame frame) {
  const auto file = h5::File::open(path);
  if (!file.exists("fields")) file.fail("group '/fields': expected a coarse-grained fields file");
  const auto fields = file.group("fields");
  if (!fields.exists("grid")) fields.fail("group 'grid': missing");
  const auto grid_group = fields.group("grid");
  if (grid_group.exists("z")) grid_group.fail("dataset 'z': the drum analysis expects 2D (x, y) fields (--coordinates xy)");
  PlaneFields out;
  read_axis(grid_group, "x", out.grid, 0);
  read_axis(grid_group, "y", out.grid, 1);
  out.grid.resolved_dimensions = 2;
  out.solid_fraction = read_scalar(fields, "solid_fraction", out.grid);
  out.shear_strain_rate = in_frame(read_scalar(fields, coarse_grain::analysis::shear_frame_dataset(frame), out.grid), frame);
  out.mean_diameter = optional_attribute(fields, "mean_diameter");
  out.surface_tension = optional_attribute(fields, "surface_tension");
  return out;
}

}  // namespace grainbridge::coupling::report

#include "coarse_grain/coarse_grainer.hpp"
#include "coarse_grain/settings.hpp"

namespace grainbridge::coupling::report {

PlaneFields coarse_grain_plane_fields(const std::vector<std::filesystem::path>& inputs,
                                      const coarse_grain::ReadOptions& read, std::optional<double> surface_tension,
                                      double width_d, coarse_grain::analysis::ShearFrame frame) {
  namespace cg = coarse_grain;
  cg::CoarseGrainSettings settings;
  settings.width_d = width_d;
  settings.coordinates = cg::CoordinateKind::xy;
  const std::string eps_field = coarse_grain::analysis::shear_frame_dataset(frame);
  settings.fields = {"solid_fraction", eps_field};
  settings.surface_tension = surface_tension;
  settings.time_from = read.time_from;
  settings.time_to = read.time_to;
  cg::FrameSummary summary;
  cg::for_each_frame(inputs, read, [&](const Frame& f) { summary.add(f); });
  if (summary.frames == 0) throw InputError(inputs.front().string() + ": no frames between --from and --to");
  cg::CoarseGrainer grainer(cg::resolve(settings, summary));
  cg::for_each_frame(inputs, read, [&](const Frame& f) { grainer.add(f); });
  const cg::Fields fields = grainer.finish();
  PlaneFields out;
  out.grid = fields.grid;
  out.solid_fraction = fields.at("solid_fraction").values;
  out.shear_strain_rate = in_frame(fields.at(eps_field).values, frame);
  out.mean_diameter = summary.mean_diameter();
  out.surface_tension = surface_tension;
  return out;
}

}  // namespace grainbridge::coupling::report
