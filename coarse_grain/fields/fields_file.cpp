#include <cmath>
#include <numbers>
#include <sstream>
#include <string_view>

#include "coarse_grain/fields/fields.hpp"
#include "common/atomic_file.hpp"
#include "common/error.hpp"
#include "common/hdf5.hpp"
#include "common/scales.hpp"

namespace grainbridge::coarse_grain {

namespace {

const char* axis_names[] = {"x", "y", "z"};

// Dataset rank without the component dimensions: [x] for a line, [y][x] in 2D, [z][y][x] in 3D.
int spatial_rank(const Grid& grid) { return grid.resolved_dimensions; }

h5::Dims spatial_dims(const Grid& grid) {
  h5::Dims dims;
  for (int a = spatial_rank(grid) - 1; a >= 0; --a) dims.push_back(static_cast<hsize_t>(grid.n[a]));
  return dims;
}

std::vector<double> axis_coordinates(const Grid& grid, int axis) {
  std::vector<double> x(grid.n[axis]);
  for (int i = 0; i < grid.n[axis]; ++i) x[i] = grid.origin[axis] + (i + 0.5) * grid.spacing[axis];
  return x;
}

void write_grid(const h5::Location& root, const Grid& grid) {
  const auto g = root.create_group("grid");
  for (int a = 0; a < spatial_rank(grid); ++a) g.write(axis_names[a], axis_coordinates(grid, a));
  for (int a = 0; a < 3; ++a) {
    root.set_attribute(std::string("origin_") + axis_names[a], grid.origin[a]);
    root.set_attribute(std::string("spacing_") + axis_names[a], grid.spacing[a]);
    root.set_attribute(std::string("n_") + axis_names[a], static_cast<std::int64_t>(grid.n[a]));
  }
  root.set_attribute("resolved_dimensions", static_cast<std::int64_t>(grid.resolved_dimensions));
}

void write_array(const h5::Location& root, const std::string& name, const FieldArray& array,
                 const Grid& grid) {
  h5::Dims dims = spatial_dims(grid);
  if (array.components == 3) dims.push_back(3);
  if (array.components == 9) dims.insert(dims.end(), {3, 3});
  root.write(name, array.values.data(), dims, true);
}

// Origin, spacing and count of one axis from its cell-centre coordinates /fields/grid/<axis>.
void read_axis(const h5::Location& grid_group, int axis, Grid& grid) {
  const std::string name = axis_names[axis];
  const auto x = grid_group.read<double>(name).data;
  if (x.size() < 2) grid_group.fail("dataset '" + name + "': expected at least 2 coordinates");
  const double spacing = (x.back() - x.front()) / static_cast<double>(x.size() - 1);
  for (std::size_t k = 1; k < x.size(); ++k)
    if (!(std::abs(x[k] - x[k - 1] - spacing) <= 1e-6 * std::abs(spacing)) || !(spacing > 0.0))
      grid_group.fail("dataset '" + name + "': expected evenly spaced, increasing coordinates");
  grid.n[axis] = static_cast<int>(x.size());
  grid.spacing[axis] = spacing;
  grid.origin[axis] = x.front() - 0.5 * spacing;
}

// A spacing of zero or below, or an origin that is not finite, had passed to the analysis, which
// then crashed fitting a surface that ran backwards (spacing < 0) or named the wrong cause (= 0).
double grid_attribute(const h5::Location& root, const std::string& name, bool positive) {
  const double v = root.double_attribute(name);
  if (std::isfinite(v) && (!positive || v > 0.0)) return v;
  std::ostringstream what;
  what << "attribute '" << name << "' = " << v << ": expected a finite number" << (positive ? " > 0" : "");
  root.fail(what.str());
}

// Bounded as a 64-bit number before it becomes an int, whose cast beyond INT_MAX is undefined.
int cell_count(const h5::Location& root, int axis) {
  const std::string name = std::string("n_") + axis_names[axis];
  const std::int64_t n = root.int_attribute(name);
  if (n < 1 || static_cast<double>(n) > max_grid_points)
    root.fail("attribute '" + name + "' = " + std::to_string(n) + ": expected a count from 1 to 2e8");
  return static_cast<int>(n);
}

// The grid from the attributes this project writes, or else from the cell-centre coordinates
// alone (files written by other tools, e.g. h5py): as many resolved dimensions as axis datasets.
Grid read_grid(const h5::Location& root) {
  Grid grid;
  if (!root.has_attribute("resolved_dimensions")) {
    if (!root.exists("grid"))
      root.fail("group 'grid': missing, expected the cell-centre coordinates x, y (and z)");
    const auto g = root.group("grid");
    grid.resolved_dimensions = 0;
    for (int a = 0; a < 3 && g.exists(axis_names[a]); ++a) read_axis(g, a, grid), ++grid.resolved_dimensions;
    if (grid.resolved_dimensions == 0) g.fail("dataset 'x': expected the cell-centre coordinates");
    return grid;
  }
  grid.resolved_dimensions = static_cast<int>(root.int_attribute("resolved_dimensions"));
  if (grid.resolved_dimensions < 1 || grid.resolved_dimensions > 3)
    root.fail("attribute 'resolved_dimensions': expected 1, 2 or 3");
  double points = 1.0;
  for (int a = 0; a < 3; ++a) {
    grid.origin[a] = grid_attribute(root, std::string("origin_") + axis_names[a], false);
    grid.spacing[a] = grid_attribute(root, std::string("spacing_") + axis_names[a], true);
    grid.n[a] = cell_count(root, a);
    points *= grid.n[a];
  }
  if (points > max_grid_points)
    root.fail("attributes 'n_x', 'n_y', 'n_z': " + std::to_string(grid.n[0]) + " x " +
              std::to_string(grid.n[1]) + " x " + std::to_string(grid.n[2]) +
              " points; expected at most 2e8, as the coarse-grainer writes");
  return grid;
}

FieldArray read_array(const h5::Location& root, const std::string& name, const Grid& grid) {
  auto data = root.read<double>(name);
  const auto rank = static_cast<std::size_t>(spatial_rank(grid));
  const h5::Dims expected = spatial_dims(grid);
  if (data.dims.size() < rank || !std::equal(expected.begin(), expected.end(), data.dims.begin()))
    root.fail("dataset '" + name + "': expected leading dimensions matching the grid");
  FieldArray array;
  array.components = static_cast<int>(data.data.size() / grid.size());
  if (array.components != 1 && array.components != 3 && array.components != 9)
    root.fail("dataset '" + name + "': expected 1, 3 or 3x3 components per grid point");
  array.values = std::move(data.data);
  return array;
}

h5::Location fields_group(const h5::File& file) {
  if (!file.exists("fields")) file.fail("group '/fields': expected a coarse-grained fields file");
  return file.group("fields");
}

// The attributes that are sizes or counts: positive, or for the liquid and the counts of blocks
// at least zero. Every attribute is finite. A fields file edited or written elsewhere with a zero
// or nan diameter had been read as if the attribute were absent, or not noticed at all.
bool must_be_positive(std::string_view name) {
  for (std::string_view p :
       {"width", "cutoff", "mean_diameter", "particle_density", "averaged_measure", "frames"})
    if (name == p) return true;
  return false;
}

bool must_be_non_negative(std::string_view name) {
  for (std::string_view p :
       {"surface_tension", "capillary_force_scale", "blocks", "block_frames", "strip_width"})
    if (name == p) return true;
  return false;
}

// contact_angle is in rad, and in the range of every contact angle a user gives
// (contact_angle_deg_bounds, common/scales.hpp): a file edited or written elsewhere had been read
// with any non-negative angle, 90 degrees and beyond included.
void check_contact_angle(const h5::Location& root, double v) {
  const double degrees = v * 180.0 / std::numbers::pi;
  if (contact_angle_deg_bounds.contains(degrees)) return;
  std::ostringstream what;
  what << "attribute 'contact_angle' = " << v << " rad (" << degrees << " degrees): expected "
       << contact_angle_deg_bounds.describe() << " degrees";
  root.fail(what.str());
}

std::map<std::string, double> parameters_of(const h5::Location& root) {
  std::map<std::string, double> out;
  for (const char* name : parameter_names) {
    if (!root.has_attribute(name)) continue;
    const double v = root.double_attribute(name);
    if (name == std::string_view("contact_angle")) check_contact_angle(root, v);
    const bool bad = !std::isfinite(v) || (must_be_positive(name) && !(v > 0.0)) ||
                     (must_be_non_negative(name) && !(v >= 0.0));
    if (bad) {
      std::ostringstream what;
      what << "attribute '" << name << "' = " << v << ": expected a finite"
           << (must_be_positive(name)       ? " positive"
               : must_be_non_negative(name) ? " non-negative"
                                            : "")
           << " number";
      root.fail(what.str());
    }
    out[name] = v;
  }
  return out;
}

}  // namespace

const FieldArray& Fields::at(const std::string& name) const {
  const auto it = arrays.find(name);
  if (it == arrays.end()) throw InputError("field '" + name + "': not present in these fields");
  return it->second;
}

void write_fields(const Fields& fields, const std::filesystem::path& path) {
  write_atomically(path, [&](const std::filesystem::path& tmp) {
    const auto file = h5::File::create(tmp);
    const auto root = file.create_group("fields");
    write_grid(root, fields.grid);
    for (const auto& [name, value] : fields.parameters) root.set_attribute(name, value);
    for (const auto& [name, value] : fields.labels) root.set_attribute(name, value);
    for (const auto& [name, array] : fields.arrays) write_array(root, name, array, fields.grid);
    file.flush();
  });
}

Fields read_fields(const std::filesystem::path& path) {
  const auto file = h5::File::open(path);
  const auto root = fields_group(file);
  Fields fields;
  fields.grid = read_grid(root);
  for (const auto& name : root.children()) {
    if (name == "grid") continue;
    fields.arrays[name] = read_array(root, name, fields.grid);
  }
  fields.parameters = parameters_of(root);
  for (const char* name : label_names)
    if (root.has_attribute(name)) fields.labels[name] = root.string_attribute(name);
  return fields;
}

std::map<std::string, double> read_fields_parameters(const std::filesystem::path& path) {
  const auto file = h5::File::open(path);
  return parameters_of(fields_group(file));
}

}  // namespace grainbridge::coarse_grain
