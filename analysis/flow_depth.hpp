#pragma once
// The flow-solid interface, the plug / shear-band split and the flow depth h(x)
// (docs/analysis.md). The interface is the iso-line |eps_dot_s| = eps_crit = factor * omega of the
// shear strain rate, with omega in rad/s (the convention assumed there), found below the free
// surface column by column.
#include <limits>
#include <span>

#include "analysis/polyline.hpp"
#include "coarse_grain/grid.hpp"

namespace grainbridge::analysis {

// The frame of the shear strain rate eps_dot_s. `lab`: the paper's 1/2 (dv_x/dy + dv_y/dx) in the
// drum's (x, y) axes, which for shear parallel to a surface at angle theta is (gamma_dot / 2) cos 2 theta:
// it vanishes on a 45 degree slope and turns negative above it. `invariant`: the largest in-plane
// shear strain rate over all orientations, sqrt(((D_xx - D_yy) / 2)^2 + D_xy^2) = gamma_dot / 2, which
// is the paper's value when its x axis runs along the flow, whatever the slope.
enum class ShearFrame { lab, invariant };

const char* shear_frame_name(ShearFrame frame);

// eps_dot_s from a fields file's datasets: `shear_strain_rate_paper` (lab) or `shear_rate` / 2.
const char* shear_frame_dataset(ShearFrame frame);
double shear_frame_scale(ShearFrame frame);  // eps_dot_s = scale * dataset value

struct InterfaceOptions {
  double omega = 0.0;                // rad/s, drum rotation rate
  double critical_factor = 10.0;     // eps_crit = critical_factor * omega
  double shear_band_fraction = 0.5;  // shear band: |eps_dot_s| >= this share of the column maximum
  // The flowing layer must start within this depth (m) below the surface (a dilute skin above it
  // may shear less); deeper starts are noise at the drum wall, not a layer. Infinite: anywhere.
  // With a velocity field, a deeper start is still a layer when everything above it moves downhill:
  // a cohesive plug riding on its shear band (docs/analysis.md, "Plugs").
  double max_skin_depth = std::numeric_limits<double>::infinity();
};

struct FlowRegions {
  Polyline interface;          // flowing layer above, solid-body rotation below
  Polyline shear_band_top;     // plug zone above, shear band below (down to the interface)
  double critical_rate = 0.0;  // 1/s
  int surface_columns = 0;     // grid columns under the free surface, the interface's possible points
  int plug_columns = 0;        // interface points whose layer starts below the skin under a moving plug
};

// Columns without a flowing layer below the surface (|eps_dot_s| never reaches eps_crit) give no
// point. `velocity` ([j][i][3], m/s) is optional; without it a start below the skin is never a plug.
// InputError when omega is not positive or a field does not match the grid.
FlowRegions find_flow_regions(const coarse_grain::Grid& grid, const Polyline& surface,
                              std::span<const double> shear_strain_rate, const InterfaceOptions& options,
                              std::span<const double> velocity = {});

struct FlowDepthOptions {
  double segment_length_d = 10.0;  // local interface segment, in mean diameters
  // A step between neighbouring interface points steeper than this (|dy| / |dx|; 6 is 80.5 deg, the
  // free surface's bound, FreeSurfaceOptions::max_jump_cells) separates two pieces of the interface:
  // a segment fitted across it tilts the normal towards the horizontal, and the ray then runs far
  // along the layer (a wet medium drum read h = 63 d in a 48 d drum).
  double max_step_slope = 6.0;
};

struct FlowDepth {
  Polyline profile;    // (x of the interface station, h)
  double h_max = 0.0;  // m
  double x_at_h_max = 0.0;
};

// h at each interface station: distance from the interface to the free surface along the normal
// of the least-squares line through the interface points within +- segment/2 of the station, on
// the station's piece of the interface.
FlowDepth measure_flow_depth(const Polyline& interface, const Polyline& surface, double mean_diameter,
                             const FlowDepthOptions& options = {});

}  // namespace grainbridge::analysis
