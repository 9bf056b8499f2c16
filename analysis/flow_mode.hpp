#pragma once
// The flow mode of a rotating drum (docs/analysis.md, "Flow mode"): slipping, slumping, rolling,
// cascading, cataracting or centrifuging, from the rotational Froude number, the per-frame angle
// series (avalanches), the shape of the mean surface and how far the bed turns with the drum.
#include <optional>
#include <span>
#include <string>

#include "analysis/repose_angle.hpp"
#include "coarse_grain/grid.hpp"

namespace grainbridge::analysis {

struct AngleSeriesStatistics {
  int frames = 0;
  double mean_deg = 0.0, standard_deviation_deg = 0.0;
  double p05_deg = 0.0, p95_deg = 0.0;  // the spread p95 - p05 is the avalanche amplitude
  std::optional<double> period;         // s, mean time between upward crossings of the mean
  // Of the steps of the 3-frame running mean: the share that rise, and the mean rates (deg/s) of
  // the rising and the falling ones. A slumping bed rises with the drum for most of the time and
  // falls in short avalanches; waves on a rolling surface rise and fall alike.
  double rising_share = 0.0, rise_rate = 0.0, fall_rate = 0.0;
  double spread_deg() const { return p95_deg - p05_deg; }
};

// InputError for fewer than 2 values or sizes that differ; times increasing.
AngleSeriesStatistics summarise_angle_series(std::span<const double> times,
                                             std::span<const double> angles_deg);

// The surface's ends are read clear of the drum wall, where the iso-line bends into the mantle:
// the toe band runs from 10 % to 35 % of the surface's x extent from its lower end, the head band
// from 65 % to 90 %.
struct SurfaceShape {
  double toe_slope_deg = 0.0;   // mean local slope over the toe band
  double head_slope_deg = 0.0;  // idem, head band
  double curvature_deg() const { return head_slope_deg - toe_slope_deg; }  // > 0: steeper above
};

// InputError when a band holds no station.
SurfaceShape surface_shape(const Polyline& surface, const ReposeAngle& angles);

// How fast the bed below the flowing layer turns, as a share of the drum's solid-body speed
// omega r about the axis (x = y = 0): sum |v_theta| / sum omega r over the cells with
// phi >= 0.8 phi_bed lying deeper than depth_below_surface under the free surface.
// std::nullopt without velocity or without such cells.
std::optional<double> solid_body_ratio(const coarse_grain::Grid& grid, std::span<const double> solid_fraction,
                                       std::span<const double> velocity, const Polyline& surface,
                                       double bed_solid_fraction, double depth_below_surface, double omega);

struct FlowModeInputs {
  double rotational_froude = 0.0;                     // omega^2 R / g
  std::optional<AngleSeriesStatistics> slope_series;  // per-frame central slope
  std::optional<SurfaceShape> shape;                  // of the mean surface
  std::optional<double> solid_body_ratio;             // bed speed / (omega r) below the layer
};

struct FlowModeOptions {
  double centrifuging_froude = 1.0;       // the bed's outer layer is held to the wall
  double cataracting_froude = 0.3;        // grains are thrown clear of the bed
  double slipping_ratio = 0.5;            // the bed turns at less than half the drum's speed
  double slumping_spread_deg = 4.0;       // avalanches: the per-frame slope swings this much
  double slumping_rising_share = 0.65;    // ... rising for at least this share of the time
  double cascading_curvature_deg = 10.0;  // S shape: the head this much steeper than the toe
};

struct FlowMode {
  std::string mode;    // slipping | slumping | rolling | cascading | cataracting | centrifuging
  std::string reason;  // the criterion that decided, with its numbers
};

FlowMode classify_flow_mode(const FlowModeInputs& inputs, const FlowModeOptions& options = {});

}  // namespace grainbridge::analysis
