#include "analysis/flow_depth.hpp"

#include <algorithm>
#include <cmath>

#include "analysis/free_surface.hpp"
#include "common/error.hpp"

namespace grainbridge::analysis {

namespace {

// Height where |eps| crosses `level` between cell rows j (value a) and j + 1 (value b).
double crossing_height(const coarse_grain::Grid& grid, int i, int j, double a, double b, double level) {
  const double t = (a - level) / (a - b);
  return grid.point(i, j).y() + t * grid.spacing[1];
}

struct ColumnRegions {
  std::optional<double> interface, shear_band_top;
  bool under_plug = false;
};

// What the column above the shear's start does: a plug slides downhill on its shear band, faster
// than a critical shear carries a grain over one cell; the bed above noise at the wall turns with
// the drum, uphill. Cells without data say nothing.
struct PlugTest {
  std::span<const double> velocity;  // [j][i][3]; empty: no column passes
  Point2 downhill = Point2::Zero();  // unit vector along the surface, towards its lower end
  double min_speed = 0.0;            // m/s

  bool slides(const coarse_grain::Grid& grid, int i, int from_j, int to_j) const {
    if (velocity.empty()) return false;
    int cells = 0;
    for (int j = from_j; j <= to_j; ++j) {
      const std::size_t k = 3 * grid.index(i, j);
      const Point2 v(velocity[k], velocity[k + 1]);
      if (!v.allFinite()) continue;
      if (v.dot(downhill) < min_speed) return false;
      ++cells;
    }
    return cells > 0;
  }
};

// Walks down from the surface: through the plug (low shear, possibly above eps_crit), into the
// shear band, and out of the flowing layer where |eps| drops below eps_crit.
ColumnRegions column_regions(const coarse_grain::Grid& grid, std::span<const double> eps, int i,
                             double surface_y, const InterfaceOptions& options, double critical,
                             const PlugTest& plug) {
  const auto rate = [&](int j) {
    const double v = std::abs(eps[grid.index(i, j)]);
    return std::isfinite(v) ? v : 0.0;  // no data is no flow
  };
  int top = static_cast<int>(std::floor((surface_y - grid.origin.y()) / grid.spacing[1] - 0.5));
  top = std::min(top, grid.n[1] - 1);
  int start = top;
  const double skin_bottom = surface_y - options.max_skin_depth;
  while (start >= 0 && rate(start) < critical) --start;  // thin dilute skin at the surface
  if (start < 0) return {};
  ColumnRegions out;
  out.under_plug = grid.point(i, start).y() < skin_bottom;
  if (out.under_plug && !plug.slides(grid, i, start + 1, top)) return {};
  int bottom = start;
  double column_max = 0.0;
  while (bottom >= 0 && rate(bottom) >= critical) column_max = std::max(column_max, rate(bottom)), --bottom;
  if (bottom >= 0) out.interface = crossing_height(grid, i, bottom, rate(bottom), rate(bottom + 1), critical);
  const double band_level = std::max(critical, options.shear_band_fraction * column_max);
  for (int j = start; j > bottom; --j) {
    if (rate(j) < band_level) continue;
    out.shear_band_top =
        j == top ? grid.point(i, j).y() : crossing_height(grid, i, j, rate(j), rate(j + 1), band_level);
    break;
  }
  return out;
}

}  // namespace

const char* shear_frame_name(ShearFrame frame) { return frame == ShearFrame::lab ? "lab" : "invariant"; }

const char* shear_frame_dataset(ShearFrame frame) {
  return frame == ShearFrame::lab ? "shear_strain_rate_paper" : "shear_rate";
}

double shear_frame_scale(ShearFrame frame) { return frame == ShearFrame::lab ? 1.0 : 0.5; }

FlowRegions find_flow_regions(const coarse_grain::Grid& grid, const Polyline& surface,
                              std::span<const double> shear_strain_rate, const InterfaceOptions& options,
                              std::span<const double> velocity) {
  check_plane_field(grid, shear_strain_rate, "shear_strain_rate");
  if (!velocity.empty() && velocity.size() != 3 * grid.size())
    throw InputError("flow-solid interface: expected 3 velocity components per grid point");
  if (!(options.omega > 0.0))
    throw InputError("flow-solid interface: expected omega > 0 rad/s (the drum rotation rate)");
  FlowRegions regions;
  regions.critical_rate = options.critical_factor * options.omega;
  PlugTest plug;
  if (surface.size() >= 2) {
    const Point2 chord = surface.back() - surface.front();
    plug = {velocity, (chord.y() > 0.0 ? -chord : chord).normalized(),
            regions.critical_rate * grid.spacing[1]};
  }
  for (int i = 0; i < grid.n[0]; ++i) {
    const double x = grid.point(i, 0).x();
    const auto surface_y = height_at(surface, x);
    if (!surface_y) continue;
    ++regions.surface_columns;
    const auto column =
        column_regions(grid, shear_strain_rate, i, *surface_y, options, regions.critical_rate, plug);
    if (column.interface)
      regions.interface.emplace_back(x, *column.interface), regions.plug_columns += column.under_plug;
    if (column.shear_band_top) regions.shear_band_top.emplace_back(x, *column.shear_band_top);
  }
  return regions;
}

namespace {

// The index of the first point of each piece: a step steeper than max_step_slope starts a new one.
std::vector<std::size_t> piece_of_each_point(const Polyline& interface, double max_step_slope) {
  std::vector<std::size_t> piece(interface.size(), 0);
  for (std::size_t k = 1; k < interface.size(); ++k) {
    const Point2 step = interface[k] - interface[k - 1];
    piece[k] = std::abs(step.y()) > max_step_slope * std::abs(step.x()) ? k : piece[k - 1];
  }
  return piece;
}

}  // namespace

FlowDepth measure_flow_depth(const Polyline& interface, const Polyline& surface, double mean_diameter,
                             const FlowDepthOptions& options) {
  FlowDepth depth;
  const double half_segment = 0.5 * options.segment_length_d * mean_diameter;
  const auto piece = piece_of_each_point(interface, options.max_step_slope);
  for (std::size_t s = 0; s < interface.size(); ++s) {
    const Point2& station = interface[s];
    Polyline segment;
    for (std::size_t k = 0; k < interface.size(); ++k)
      if (piece[k] == piece[s] && std::abs(interface[k].x() - station.x()) <= half_segment)
        segment.push_back(interface[k]);
    const auto tangent = fit_line(segment);
    if (!tangent) continue;
    const Point2 normal = Point2(-tangent->slope, 1.0).normalized();  // points up, into the layer
    const auto h = ray_crossing(surface, station, normal);
    if (!h) continue;
    depth.profile.emplace_back(station.x(), *h);
    if (*h > depth.h_max) depth.h_max = *h, depth.x_at_h_max = station.x();
  }
  return depth;
}

}  // namespace grainbridge::analysis
