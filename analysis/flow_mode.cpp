#include "analysis/flow_mode.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <string>
#include <vector>

#include "common/error.hpp"

namespace grainbridge::analysis {

namespace {

// Linear interpolation between order statistics (the "type 7" quantile).
double quantile(std::vector<double> values, double q) {
  std::sort(values.begin(), values.end());
  const double h = q * static_cast<double>(values.size() - 1);
  const auto lo = static_cast<std::size_t>(std::floor(h));
  const auto hi = std::min(lo + 1, values.size() - 1);
  return values[lo] + (h - static_cast<double>(lo)) * (values[hi] - values[lo]);
}

std::optional<double> mean_crossing_period(std::span<const double> times, std::span<const double> values,
                                           double mean) {
  std::vector<double> upward;
  for (std::size_t k = 1; k < values.size(); ++k) {
    if (!(values[k - 1] < mean && values[k] >= mean)) continue;
    const double s = (mean - values[k - 1]) / (values[k] - values[k - 1]);
    upward.push_back(times[k - 1] + s * (times[k] - times[k - 1]));
  }
  if (upward.size() < 2) return std::nullopt;
  return (upward.back() - upward.front()) / static_cast<double>(upward.size() - 1);
}

void add_rise_and_fall(AngleSeriesStatistics& s, std::span<const double> times,
                       std::span<const double> values) {
  int rising = 0, falling = 0;
  double rise = 0.0, fall = 0.0;
  for (std::size_t k = 2; k + 1 < values.size(); ++k) {
    const double step = (values[k + 1] - values[k - 2]) / 3.0;  // difference of consecutive 3-frame means
    const double dt = (times[k + 1] - times[k - 2]) / 3.0;
    if (!(dt > 0.0)) continue;
    if (step > 0.0) ++rising, rise += step / dt;
    if (step < 0.0) ++falling, fall -= step / dt;
  }
  if (rising + falling == 0) return;
  s.rising_share = static_cast<double>(rising) / (rising + falling);
  s.rise_rate = rising > 0 ? rise / rising : 0.0;
  s.fall_rate = falling > 0 ? fall / falling : 0.0;
}

// Mean local slope of the stations whose distance from the lower end lies in [from, to] of the extent.
double band_slope(const Polyline& surface, const ReposeAngle& angles, double from, double to) {
  const double x0 = surface.front().x(), x1 = surface.back().x();
  const bool rises_with_x = surface.back().y() > surface.front().y();
  double sum = 0.0;
  int count = 0;
  for (const auto& s : angles.local) {
    const double share = rises_with_x ? (s.x - x0) / (x1 - x0) : (x1 - s.x) / (x1 - x0);
    if (share >= from && share <= to) sum += s.angle_deg, ++count;
  }
  if (count == 0)
    throw InputError("surface shape: no slope station between " + std::to_string(from) + " and " +
                     std::to_string(to) + " of the surface");
  return sum / count;
}

std::string fixed(double value, int digits = 2) {
  char text[64];
  std::snprintf(text, sizeof text, "%.*f", digits, value);
  return text;
}

}  // namespace

AngleSeriesStatistics summarise_angle_series(std::span<const double> times,
                                             std::span<const double> angles_deg) {
  if (times.size() != angles_deg.size()) throw InputError("angle series: times and angles differ in length");
  if (angles_deg.size() < 2) throw InputError("angle series: expected at least 2 frames");
  AngleSeriesStatistics s;
  s.frames = static_cast<int>(angles_deg.size());
  const double n = static_cast<double>(angles_deg.size());
  s.mean_deg = std::accumulate(angles_deg.begin(), angles_deg.end(), 0.0) / n;
  double squares = 0.0;
  for (const double a : angles_deg) squares += (a - s.mean_deg) * (a - s.mean_deg);
  s.standard_deviation_deg = std::sqrt(squares / (n - 1.0));
  const std::vector<double> values(angles_deg.begin(), angles_deg.end());
  s.p05_deg = quantile(values, 0.05), s.p95_deg = quantile(values, 0.95);
  s.period = mean_crossing_period(times, angles_deg, s.mean_deg);
  add_rise_and_fall(s, times, angles_deg);
  return s;
}

SurfaceShape surface_shape(const Polyline& surface, const ReposeAngle& angles) {
  return {band_slope(surface, angles, 0.10, 0.35), band_slope(surface, angles, 0.65, 0.90)};
}

std::optional<double> solid_body_ratio(const coarse_grain::Grid& grid, std::span<const double> solid_fraction,
                                       std::span<const double> velocity, const Polyline& surface,
                                       double bed_solid_fraction, double depth_below_surface, double omega) {
  if (velocity.size() != 3 * grid.size() || solid_fraction.size() != grid.size()) return std::nullopt;
  double bed_speed = 0.0, drum_speed = 0.0;
  for (int j = 0; j < grid.n[1]; ++j)
    for (int i = 0; i < grid.n[0]; ++i) {
      const auto c = grid.index(i, j);
      const auto p = grid.point(i, j);
      const auto top = height_at(surface, p.x());
      if (solid_fraction[c] < 0.8 * bed_solid_fraction || !top || p.y() > *top - depth_below_surface)
        continue;
      const double r = std::hypot(p.x(), p.y());
      if (r <= 0.0) continue;
      bed_speed += std::abs(-p.y() * velocity[3 * c] + p.x() * velocity[3 * c + 1]) / r;
      drum_speed += std::abs(omega) * r;
    }
  if (!(drum_speed > 0.0)) return std::nullopt;
  return bed_speed / drum_speed;
}

FlowMode classify_flow_mode(const FlowModeInputs& in, const FlowModeOptions& o) {
  const std::string froude = "omega^2 R / g = " + fixed(in.rotational_froude, 4);
  if (in.rotational_froude >= o.centrifuging_froude)
    return {"centrifuging", froude + " >= " + fixed(o.centrifuging_froude)};
  if (in.rotational_froude >= o.cataracting_froude)
    return {"cataracting", froude + " >= " + fixed(o.cataracting_froude)};
  if (in.solid_body_ratio && *in.solid_body_ratio < o.slipping_ratio)
    return {"slipping", "the bed turns at " + fixed(*in.solid_body_ratio) + " of the drum's speed < " +
                            fixed(o.slipping_ratio)};
  const auto* series = in.slope_series ? &*in.slope_series : nullptr;
  const std::string swing = series ? "the per-frame slope swings " + fixed(series->spread_deg()) +
                                         " deg (p95 - p05) and rises " +
                                         fixed(100.0 * series->rising_share, 0) + " % of the time"
                                   : "";
  if (series && series->period && series->spread_deg() >= o.slumping_spread_deg &&
      series->rising_share >= o.slumping_rising_share)
    return {"slumping", swing + " (>= " + fixed(o.slumping_spread_deg) + " deg and " +
                            fixed(100.0 * o.slumping_rising_share, 0) + " %), period " +
                            fixed(*series->period, 3) + " s"};
  const std::string steady =
      series ? swing + ": no avalanche cycle; " : "no per-frame angles (steady flow assumed); ";
  if (in.shape && in.shape->curvature_deg() >= o.cascading_curvature_deg)
    return {"cascading", steady + "S shape: head " + fixed(in.shape->head_slope_deg) + " deg, toe " +
                             fixed(in.shape->toe_slope_deg) +
                             " deg, difference >= " + fixed(o.cascading_curvature_deg) + " deg"};
  return {"rolling",
          steady + (in.shape ? "no S shape: head " + fixed(in.shape->head_slope_deg) + " deg, toe " +
                                   fixed(in.shape->toe_slope_deg) + " deg, difference < " +
                                   fixed(o.cascading_curvature_deg) + " deg"
                             : std::string("no surface shape"))};
}

}  // namespace grainbridge::analysis
