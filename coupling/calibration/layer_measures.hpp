#pragma once
// What the drum layer model takes besides the rheology, measured on one case's coarse-grained
// fields (docs/calibration.md, "Layer quantities"):
// * chi = <u^2> / <u>^2 across the flowing layer, u the velocity along the mean flow direction,
//   per grid column in the central part of the layer (a column is a uniformly stretched normal,
//   so the ratio is that along the normal);
// * mu_w, the end plates' friction in the form the model uses (Jop et al. 2005): the wall traction
//   along the flow per unit volume of the xy slab is 2 mu_w P / W, so mu_w = W sum(-b.e) / (2 sum P)
//   over flowing cells away from the mantle, b the coarse-grained wall force density and e the
//   direction of the grains' slip over the plates, which turn with the drum (v - omega x r; the
//   sense of rotation is that of the bed's rigid motion).
#include <optional>

#include "coupling/calibration/cell_sample.hpp"
#include "coupling/calibration/mu_i_fit.hpp"

namespace grainbridge::calibration {

struct LayerMeasureOptions {
  double drum_depth = 0.0;              // W (m)
  double omega = 0.0;                   // rad/s, the plates' rotation rate
  double wall_distance = 0.0;           // m: cells at least this far from the mantle and bulges
  double particle_diameter = 2e-3;      // m
  double central_fraction = 1.0 / 3.0;  // of the layer's x extent, about its middle
};

struct LayerMeasures {
  std::optional<Estimate> chi;   // mean over columns, 95 % interval from their spread
  std::optional<Estimate> mu_w;  // block interval from the spread over x-bands
  int chi_columns = 0;
  int mu_w_cells = 0;
  std::vector<std::string> notes;  // why a quantity could not be measured
};

// Mean of independent samples with its 95 % interval (Student t over their spread; zero width for
// one sample); nullopt for none.
std::optional<Estimate> sample_mean(const std::vector<double>& samples);

LayerMeasures measure_layer(const Cells& cells, const LayerMeasureOptions& options);

}  // namespace grainbridge::calibration
