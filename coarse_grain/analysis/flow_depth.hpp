#pragma once
// The flow-solid interface, the plug / shear-band split and the flow depth h(x)
// (upscaling.md 1.4). The interface is the iso-line |eps_dot_s| = eps_crit = factor * omega of the
// paper's shear strain rate 1/2 (dv_x/dy + dv_y/dx), with omega in rad/s (the convention assumed
// there), found below the free surface column by column.
#include <limits>
#include <span>

#include "coarse_grain/analysis/polyline.hpp"
#include "coarse_grain/grid.hpp"

namespace grainbridge::coarse_grain::analysis {

struct InterfaceOptions {
  double omega = 0.0;                 // rad/s, drum rotation rate
  double critical_factor = 10.0;      // eps_crit = critical_factor * omega
  double shear_band_fraction = 0.5;   // shear band: |eps_dot_s| >= this share of the column maximum
  // The flowing layer must start within this depth (m) below the surface (a dilute skin above it
  // may shear less); deeper starts are noise at the drum wall, not a layer. Infinite: anywhere.
  double max_skin_depth = std::numeric_limits<double>::infinity();
};

struct FlowRegions {
  Polyline interface;       // flowing layer above, solid-body rotation below
  Polyline shear_band_top;  // plug zone above, shear band below (down to the interface)
  double critical_rate = 0.0;  // 1/s
};

// Columns without a flowing layer below the surface (|eps_dot_s| never reaches eps_crit) give no
// point. InputError when omega is not positive or a field does not match the grid.
FlowRegions find_flow_regions(const Grid& grid, const Polyline& surface, std::span<const double> shear_strain_rate_paper,
                              const InterfaceOptions& options);

struct FlowDepthOptions {
  double segment_length_d = 10.0;  // local interface segment, in mean diameters
};

struct FlowDepth {
  Polyline profile;   // (x of the interface station, h)
  double h_max = 0.0; // m
  double x_at_h_max = 0.0;
};

// h at each interface station: distance from the interface to the free surface along the normal
// of the least-squares line through the interface points within +- segment/2 of the station.
FlowDepth measure_flow_depth(const Polyline& interface, const Polyline& surface, double mean_diameter,
                             const FlowDepthOptions& options = {});

}  // namespace grainbridge::coarse_grain::analysis
