#include "coupling/calibration/layer_measures.hpp"

#include <algorithm>
#include <cmath>
#include <map>

#include "coupling/calibration/levenberg_marquardt.hpp"

namespace grainbridge::calibration {

namespace {

bool has_velocity(const CellSample& c) { return std::isfinite(c.velocity_x) && std::isfinite(c.velocity_y); }

struct Extent {
  double lo = 0.0, hi = 0.0;
  bool contains(double x, double fraction) const {
    const double mid = 0.5 * (lo + hi), half = 0.5 * fraction * (hi - lo);
    return std::abs(x - mid) <= half;
  }
};

Extent flowing_extent(const Cells& cells) {
  Extent e{std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity()};
  for (const auto& c : cells)
    if (c.flowing) {
      e.lo = std::min(e.lo, c.x);
      e.hi = std::max(e.hi, c.x);
    }
  return e;
}

// chi of one column: u along the column's mean flow direction.
std::optional<double> column_shape_factor(const std::vector<const CellSample*>& column) {
  if (column.size() < 3) return std::nullopt;
  double sx = 0.0, sy = 0.0;
  for (const auto* c : column) {
    sx += c->velocity_x;
    sy += c->velocity_y;
  }
  const double norm = std::hypot(sx, sy);
  if (!(norm > 0.0)) return std::nullopt;
  double mean_u = 0.0, mean_u2 = 0.0;
  for (const auto* c : column) {
    const double u = (c->velocity_x * sx + c->velocity_y * sy) / norm;
    mean_u += u / static_cast<double>(column.size());
    mean_u2 += u * u / static_cast<double>(column.size());
  }
  if (!(mean_u > 0.0)) return std::nullopt;
  return mean_u2 / (mean_u * mean_u);
}

// +1 or -1: the sense in which the non-flowing cells turn rigidly, v = sense omega (-y, x).
double rotation_sense(const Cells& cells, double omega) {
  double misfit_plus = 0.0, misfit_minus = 0.0;
  for (const auto& c : cells) {
    if (c.flowing || !has_velocity(c) || !(c.solid_fraction > 0.3)) continue;
    misfit_plus += std::hypot(c.velocity_x + omega * c.y, c.velocity_y - omega * c.x);
    misfit_minus += std::hypot(c.velocity_x - omega * c.y, c.velocity_y + omega * c.x);
  }
  return misfit_plus <= misfit_minus ? 1.0 : -1.0;
}

}  // namespace

std::optional<Estimate> sample_mean(const std::vector<double>& v) {
  if (v.empty()) return std::nullopt;
  double mean = 0.0;
  for (double x : v) mean += x / static_cast<double>(v.size());
  if (v.size() < 2) return Estimate{mean, 0.0};
  double var = 0.0;
  for (double x : v) var += (x - mean) * (x - mean) / static_cast<double>(v.size() - 1);
  return Estimate{
      mean, student_t_95(static_cast<int>(v.size()) - 1) * std::sqrt(var / static_cast<double>(v.size()))};
}

LayerMeasures measure_layer(const Cells& cells, const LayerMeasureOptions& o) {
  LayerMeasures out;
  const Extent extent = flowing_extent(cells);
  if (!(extent.hi > extent.lo)) {
    out.notes.push_back("no flowing layer: chi and mu_w not measured");
    return out;
  }
  std::map<double, std::vector<const CellSample*>> columns;
  for (const auto& c : cells)
    if (c.flowing && has_velocity(c) && extent.contains(c.x, o.central_fraction)) columns[c.x].push_back(&c);
  std::vector<double> chis;
  for (const auto& [x, column] : columns)
    if (const auto chi = column_shape_factor(column)) chis.push_back(*chi);
  out.chi_columns = static_cast<int>(chis.size());
  out.chi = chis.size() >= 2 ? sample_mean(chis) : std::nullopt;
  if (!out.chi) out.notes.push_back("chi: fewer than 2 central columns with a flowing layer and velocities");

  // mu_w per x-band of the layer, then the mean over bands (cells within a band are correlated).
  constexpr int bands = 6;
  std::vector<double> traction(bands, 0.0), pressure(bands, 0.0);
  const double plate_omega = rotation_sense(cells, o.omega) * o.omega;
  for (const auto& c : cells) {
    if (!c.flowing || !has_velocity(c) || !std::isfinite(c.boundary_force_x) || !(c.pressure > 0.0)) continue;
    if (std::isfinite(c.distance_to_wall) && c.distance_to_wall < o.wall_distance) continue;
    const double slip_x = c.velocity_x + plate_omega * c.y, slip_y = c.velocity_y - plate_omega * c.x;
    const double speed = std::hypot(slip_x, slip_y);
    if (!(speed > 0.0)) continue;
    const int band =
        std::clamp(static_cast<int>(bands * (c.x - extent.lo) / (extent.hi - extent.lo)), 0, bands - 1);
    traction[band] -= (c.boundary_force_x * slip_x + c.boundary_force_y * slip_y) / speed;
    pressure[band] += c.pressure;
    ++out.mu_w_cells;
  }
  if (!(o.drum_depth > 0.0)) {
    out.notes.push_back("mu_w: drum depth unknown");
    return out;
  }
  std::vector<double> per_band;
  for (int b = 0; b < bands; ++b)
    if (pressure[b] > 0.0) per_band.push_back(o.drum_depth * traction[b] / (2.0 * pressure[b]));
  out.mu_w = per_band.size() >= 2 ? sample_mean(per_band) : std::nullopt;
  if (!out.mu_w)
    out.notes.push_back(
        "mu_w: no flowing cells with wall forces away from the mantle (fields lack boundary_force?)");
  return out;
}

}  // namespace grainbridge::calibration
