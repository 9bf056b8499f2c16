#pragma once
// Coarse-grained fields on a Grid: named arrays of scalars, vectors (3) or tensors (3x3) per grid
// point, stored point-major (all components of point 0, then point 1, ...), and the parameters
// they were made with. FIELDS.h5 layout: docs/coarse-graining.md, "FIELDS.h5 layout".
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "coarse_grain/grid.hpp"

namespace grainbridge::coarse_grain {

struct FieldArray {
  int components = 1;  // 1, 3 or 9 (3x3, row-major: component 3 a + b is (a, b))
  std::vector<double> values;
  double at(std::size_t point, int component = 0) const { return values[point * components + component]; }
};

struct Fields {
  Grid grid;
  std::map<std::string, FieldArray> arrays;
  std::map<std::string, double> parameters;   // numeric CG parameters (width, d, ...)
  std::map<std::string, std::string> labels;  // kernel, coordinates, pressure definition, ...

  bool has(const std::string& name) const { return arrays.count(name) != 0; }
  const FieldArray& at(const std::string& name) const;  // InputError naming the field if absent
};

// The attributes of /fields that read_fields() restores.
inline constexpr const char* parameter_names[] = {"width",
                                                  "cutoff",
                                                  "mean_diameter",
                                                  "particle_density",
                                                  "surface_tension",
                                                  "contact_angle",
                                                  "capillary_force_scale",
                                                  "z_min",
                                                  "z_max",
                                                  "averaged_measure",
                                                  "frames",
                                                  "blocks",
                                                  "block_frames",
                                                  "time_first",
                                                  "time_last",
                                                  "line_origin_x",
                                                  "line_origin_y",
                                                  "line_direction_x",
                                                  "line_direction_y",
                                                  "strip_width"};
inline constexpr const char* label_names[] = {"kernel", "coordinates", "pressure_definition",
                                              "stress_convention", "undefined_values"};

// Writes FIELDS.h5 atomically.
void write_fields(const Fields& fields, const std::filesystem::path& path);
Fields read_fields(const std::filesystem::path& path);
// The numeric attributes alone (parameter_names), without reading any array.
std::map<std::string, double> read_fields_parameters(const std::filesystem::path& path);
// VTK image data (.vti) for ParaView, one point array per field; written atomically.
void write_fields_vti(const Fields& fields, const std::filesystem::path& path);

}  // namespace grainbridge::coarse_grain
