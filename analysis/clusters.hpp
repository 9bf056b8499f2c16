#pragma once
// Force-and-velocity clusters of the paper (docs/analysis.md): a contact is a candidate when its
// normal force reaches 10 gamma r_p; it is kept when the velocity fluctuations v_f = v - v_m of its
// two particles point within 60 degrees of each other (v_m: mean velocity of the particle's grid
// cell over >= 100 frames); clusters are DBSCAN (Ester et al. 1996) on the graph of kept contacts.
// The contacts are the neighbourhood, so DBSCAN needs no spatial search here.
#include <cstdint>
#include <vector>

#include "analysis/polyline.hpp"
#include "coarse_grain/grid.hpp"
#include "common/frame.hpp"

namespace grainbridge::analysis {

// Mean particle velocity per cell of a 2D (x, y) grid, accumulated over frames.
class CellMeanVelocity {
 public:
  explicit CellMeanVelocity(const coarse_grain::Grid& grid);
  void accumulate(const Frame& frame);
  int frames() const { return frames_; }
  // The cell's mean; std::nullopt outside the grid or in a cell no particle visited.
  std::optional<Vec3> at(const Vec3& position) const;
  std::optional<std::size_t> cell_of(const Vec3& position) const;
  const coarse_grain::Grid& grid() const { return grid_; }

 private:
  coarse_grain::Grid grid_;
  std::vector<Vec3> sum_;
  std::vector<std::int64_t> count_;
  int frames_ = 0;
};

// A grid over the same (x, y) area with square cells of about `cell` (m): the paper's 2 d mesh
// for the local mean velocity.
coarse_grain::Grid mean_velocity_grid(const coarse_grain::Grid& area, double cell);

struct ClusterOptions {
  double surface_tension = 0.0;  // N/m
  double particle_radius = 0.0;  // m, r_p of the force threshold
  double force_factor = 10.0;    // candidate when |F_n| >= force_factor * gamma * r_p
  double max_angle_deg = 60.0;   // kept when angle(v_f,i, v_f,j) <= this
  int min_points = 2;            // DBSCAN: a core particle has >= min_points - 1 kept contacts
  int min_frames = 100;          // v_m must be averaged over at least this many frames
  // Without cohesion (gamma = 0) the paper's threshold is zero; then this force (N) is used.
  double dry_force_threshold = 0.0;
};

struct Cluster {
  std::vector<std::int64_t> ids;     // particle ids
  Vec3 centroid = Vec3::Zero();      // m
  double depth_below_surface = 0.0;  // m, vertical, from the centroid to the free surface
  bool in_shear_band = false;        // centroid between the shear-band top and the interface
};

// InputError when the mean velocity holds fewer than min_frames frames or the frame has no contacts.
std::vector<Cluster> find_clusters(const Frame& frame, const CellMeanVelocity& mean_velocity,
                                   const ClusterOptions& options);

// Fills depth_below_surface and in_shear_band from the surface, shear-band top and interface lines.
void locate_clusters(std::vector<Cluster>& clusters, const Polyline& surface, const Polyline& shear_band_top,
                     const Polyline& interface);

// DBSCAN on a graph of n nodes with the given undirected edges; returns the clusters as node
// lists (noise is left out). Exposed for testing.
std::vector<std::vector<std::size_t>> dbscan_on_graph(std::size_t n,
                                                      const std::vector<std::array<std::size_t, 2>>& edges,
                                                      int min_points);

}  // namespace grainbridge::analysis
