#include "coarse_grain/settings.hpp"

#include <array>
#include <cmath>
#include <iomanip>
#include <numbers>
#include <sstream>

#include "common/error.hpp"
#include "common/scales.hpp"
#include "common/thread_limit.hpp"

namespace grainbridge::coarse_grain {

namespace {

double default_width_d(KernelType kernel) {
  switch (kernel) {
    case KernelType::gauss:
      return 0.5;
    case KernelType::lucy:
      return 1.7;  // docs/coarse-graining.md, "Kernels"
    case KernelType::heaviside:
      return 2.0;  // the paper's 2 d bins
  }
  return 0.5;
}

double in_metres(const std::optional<double>& metres, const std::optional<double>& diameters, double d,
                 const char* name) {
  if (metres && diameters)
    throw InputError(std::string("--") + name + " and --" + name + "-d: expected only one of them");
  if (metres) return *metres;
  return *diameters * d;
}

// The averaging slab z0 .. z1 and the settings it came from, for a message.
std::string slab_from(const CoarseGrainSettings& s, double z0, double z1) {
  std::string from = s.z_min && s.z_max ? "--z-min/--z-max"
                     : s.z_min          ? "--z-min"
                     : s.z_max          ? "--z-max"
                     : s.slab == "core" ? "--slab core"
                     : s.depth          ? "--depth"
                                        : "the particles' z extent";
  if (s.z_min || s.z_max) from += " (z_min/z_max in a --config file)";
  return from + ": the averaging slab z = " + format_number(z0) + " .. " + format_number(z1) + " m";
}

Coordinates make_coordinates(const CoarseGrainSettings& s, const FrameSummary& summary, double d) {
  double z0 = s.depth ? 0.0 : summary.extent_lo.z(), z1 = s.depth ? *s.depth : summary.extent_hi.z();
  if (s.slab == "core")
    z0 += 2.0 * d, z1 -= 2.0 * d;
  else if (s.slab != "whole")
    throw InputError("slab '" + s.slab + "': expected whole or core");
  if (s.z_min) z0 = *s.z_min;
  if (s.z_max) z1 = *s.z_max;
  if (!(z1 > z0))
    throw InputError(slab_from(s, z0, z1) + ": expected " +
                     (s.z_min || s.z_max ? std::string("z_max above z_min")
                                         : "a depth T above 4 d = " + format_number(4.0 * d) +
                                               " m for the core slab |z - T/2| < T/2 - 2 d"));
  // Selected by their centres: a slab that misses every centre gave a fields file of empty cells.
  if (s.coordinates != CoordinateKind::xyz && (z0 > summary.hi.z() || z1 < summary.lo.z()))
    throw InputError(slab_from(s, z0, z1) +
                     " holds no particle centre, which lie at z = " + format_number(summary.lo.z()) + " .. " +
                     format_number(summary.hi.z()) + " m; expected a slab that overlaps them");
  return Coordinates(s.coordinates, z0, z1, s.line);
}

}  // namespace

void FrameSummary::add(const Frame& frame) {
  ++frames;
  for (std::size_t p = 0; p < frame.size(); ++p) {
    const Vec3& x = frame.position[p];
    const double r = p < frame.radius.size() ? frame.radius[p] : 0.0;
    lo = lo.cwiseMin(x), hi = hi.cwiseMax(x);
    extent_lo = extent_lo.cwiseMin(x - Vec3::Constant(r)),
    extent_hi = extent_hi.cwiseMax(x + Vec3::Constant(r));
    max_radius = std::max(max_radius, r);
    diameter_sum += 2.0 * r;
  }
  particles += frame.size();
}

double FrameSummary::mean_diameter() const {
  if (particles == 0) throw InputError("coarse-graining: the input holds no particles in the time window");
  return diameter_sum / particles;
}

Grid covering_grid(const Coordinates& coordinates, const Vec3& lo, const Vec3& hi, double margin,
                   double spacing) {
  Grid grid;
  const int dim = coordinates.dimension();
  grid.resolved_dimensions = dim;
  Vec3 r_lo = Vec3::Zero(), r_hi = Vec3::Zero();
  if (coordinates.kind() == CoordinateKind::line) {
    // The distance along the line over the corners of the (x, y) box.
    r_lo.x() = std::numeric_limits<double>::infinity(), r_hi.x() = -r_lo.x();
    for (double x : {lo.x(), hi.x()})
      for (double y : {lo.y(), hi.y()}) {
        const double u = coordinates.resolve_point(Vec3(x, y, 0.0)).x();
        r_lo.x() = std::min(r_lo.x(), u), r_hi.x() = std::max(r_hi.x(), u);
      }
  } else {
    r_lo = coordinates.resolve_point(lo), r_hi = coordinates.resolve_point(hi);
  }
  std::array<double, 3> count{1.0, 1.0, 1.0};
  for (int a = 0; a < dim; ++a) {
    const double cells = std::ceil((r_hi[a] - r_lo[a] + 2.0 * margin) / spacing);
    count[a] = cells < 1.0 ? 1.0 : cells;
  }
  std::ostringstream then;
  then << " of " << spacing << " m over";
  for (int a = 0; a < dim; ++a) then << (a ? ", " : " ") << r_lo[a] << " .. " << r_hi[a] << " m";
  then << " (the particles' bounding box) plus " << margin
       << " m on each side; give a coarser --spacing or --width, or look for particles far away in the input";
  check_grid_points({count.data(), static_cast<std::size_t>(dim)}, "grid spacing: the grid ", then.str());
  for (int a = 0; a < dim; ++a) {
    grid.origin[a] = r_lo[a] - margin;
    grid.spacing[a] = spacing;
    grid.n[a] = static_cast<int>(count[a]);
  }
  if (dim < 3)
    grid.origin.z() = coordinates.z_min(), grid.spacing.z() = coordinates.z_max() - coordinates.z_min();
  if (dim == 1)
    grid.origin.y() = -0.5 * coordinates.line().strip_width,
    grid.spacing.y() = coordinates.line().strip_width;
  return grid;
}

void check_grid_points(std::span<const double> counts, const std::string& what, const std::string& then) {
  double points = 1.0;
  for (const double n : counts) points *= n;
  if (points <= max_grid_points) return;
  const auto whole = [](double n) {  // counts in full, not as 2e+07; a count of 1e300 in exponent form
    std::ostringstream s;
    if (n < 1e15) s << std::fixed << std::setprecision(0);
    s << n;
    return s.str();
  };
  std::ostringstream message;
  message << what << "would have more than 2e8 points: " << whole(counts[0]);
  for (std::size_t a = 1; a < counts.size(); ++a) message << " x " << whole(counts[a]);
  message << " cells" << then;
  throw InputError(message.str());
}

CoarseGrainConfig resolve(const CoarseGrainSettings& s, const FrameSummary& summary) {
  const double d = summary.mean_diameter();
  CoarseGrainConfig c;
  c.kernel = s.kernel;
  c.width =
      (s.width || s.width_d) ? in_metres(s.width, s.width_d, d, "width") : default_width_d(s.kernel) * d;
  c.coordinates = make_coordinates(s, summary, d);
  const Kernel kernel(c.kernel, c.width, c.coordinates.dimension());
  const double spacing = (s.spacing || s.spacing_d)          ? in_metres(s.spacing, s.spacing_d, d, "spacing")
                         : s.kernel == KernelType::heaviside ? c.width
                                                             : 0.5 * kernel.equivalent_gauss_width();
  if (!(spacing > 0.0)) throw InputError("grid spacing: expected a positive length");
  c.grid = covering_grid(c.coordinates, summary.lo, summary.hi, kernel.reach() + summary.max_radius, spacing);
  c.fields = s.fields;
  c.mean_diameter = d;
  c.surface_tension = s.surface_tension;
  c.contact_angle = s.contact_angle;
  c.threads = s.threads;
  c.expected_frames = summary.frames;  // 8 blocks for the errors
  return c;
}

std::vector<std::string> split_field_list(const std::string& list) {
  std::vector<std::string> names;
  std::stringstream in(list);
  std::string name;
  while (std::getline(in, name, ','))
    if (!name.empty()) names.push_back(name);
  return names;
}

void read_settings(const TomlTable& t, CoarseGrainSettings& s) {
  const auto optional_length = [&](const char* key, std::optional<double>& target) {
    if (t.has(key)) target = t.required_number(key, Bounds::positive());
  };
  if (t.has("kernel"))
    s.kernel = parse_kernel_type(t.choice("kernel", "gauss", {"gauss", "lucy", "heaviside"}));
  optional_length("width", s.width);
  optional_length("width_d", s.width_d);
  optional_length("spacing", s.spacing);
  optional_length("spacing_d", s.spacing_d);
  optional_length("depth", s.depth);
  if (t.has("surface_tension"))
    s.surface_tension = t.required_number("surface_tension", Bounds::non_negative());
  if (t.has("contact_angle_deg"))
    s.contact_angle =
        t.required_number("contact_angle_deg", contact_angle_deg_bounds) * std::numbers::pi / 180.0;
  if (t.has("coordinates"))
    s.coordinates = parse_coordinate_kind(t.choice("coordinates", "xy", {"xy", "xyz", "line"}));
  s.slab = t.choice("slab", s.slab, {"whole", "core"});
  if (t.has("z_min")) s.z_min = t.required_number("z_min");
  if (t.has("z_max")) s.z_max = t.required_number("z_max");
  s.line.origin = t.vector3("line_origin", s.line.origin);
  s.line.direction = t.vector3("line_direction", s.line.direction);
  s.line.strip_width = t.number("strip_width", s.line.strip_width, Bounds::non_negative());
  if (t.has("fields")) {
    s.fields = split_field_list(t.string("fields", ""));
    check_field_names(s.fields);
  }
  s.time_from = t.number("from", s.time_from);
  s.time_to = t.number("to", s.time_to);
  s.threads = static_cast<int>(t.integer("threads", s.threads, 0, max_threads));
}

}  // namespace grainbridge::coarse_grain
