#include "analysis/clusters.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <sstream>
#include <string>
#include <unordered_map>

#include "coarse_grain/settings.hpp"
#include "common/error.hpp"

namespace grainbridge::analysis {

coarse_grain::Grid mean_velocity_grid(const coarse_grain::Grid& area, double cell) {
  if (!(cell > 0.0)) throw InputError("mean velocity grid: expected a cell size > 0 m");
  std::array<double, 2> count{};
  for (int a = 0; a < 2; ++a) count[a] = std::max(1.0, std::round(area.spacing[a] * area.n[a] / cell));
  std::ostringstream then;
  then << " of " << cell << " m over the fields' " << area.spacing[0] * area.n[0] << " x "
       << area.spacing[1] * area.n[1] << " m; expected a larger --velocity-cell-d";
  coarse_grain::check_grid_points(count, "--velocity-cell-d: the local mean velocity grid ", then.str());
  coarse_grain::Grid g = area;
  for (int a = 0; a < 2; ++a) {
    g.n[a] = static_cast<int>(count[a]);
    g.spacing[a] = area.spacing[a] * area.n[a] / g.n[a];
  }
  return g;
}

CellMeanVelocity::CellMeanVelocity(const coarse_grain::Grid& grid)
    : grid_(grid), sum_(grid.size(), Vec3::Zero()), count_(grid.size(), 0) {}

std::optional<std::size_t> CellMeanVelocity::cell_of(const Vec3& position) const {
  const double fi = std::floor((position.x() - grid_.origin.x()) / grid_.spacing.x());
  const double fj = std::floor((position.y() - grid_.origin.y()) / grid_.spacing.y());
  if (!(fi >= 0 && fi < grid_.n[0] && fj >= 0 && fj < grid_.n[1])) return std::nullopt;
  return grid_.index(static_cast<int>(fi), static_cast<int>(fj));
}

void CellMeanVelocity::accumulate(const Frame& frame) {
  for (std::size_t p = 0; p < frame.size(); ++p) {
    if (const auto c = cell_of(frame.position[p])) sum_[*c] += frame.velocity[p], ++count_[*c];
  }
  ++frames_;
}

std::optional<Vec3> CellMeanVelocity::at(const Vec3& position) const {
  const auto c = cell_of(position);
  if (!c || count_[*c] == 0) return std::nullopt;
  return sum_[*c] / static_cast<double>(count_[*c]);
}

std::vector<std::vector<std::size_t>> dbscan_on_graph(std::size_t n,
                                                      const std::vector<std::array<std::size_t, 2>>& edges,
                                                      int min_points) {
  std::vector<std::vector<std::size_t>> neighbours(n);
  for (const auto& [a, b] : edges) neighbours[a].push_back(b), neighbours[b].push_back(a);
  const auto is_core = [&](std::size_t p) {
    return static_cast<int>(neighbours[p].size()) + 1 >= min_points;
  };
  constexpr std::size_t unassigned = static_cast<std::size_t>(-1);
  std::vector<std::size_t> label(n, unassigned);
  std::vector<std::vector<std::size_t>> clusters;
  for (std::size_t seed = 0; seed < n; ++seed) {
    if (label[seed] != unassigned || !is_core(seed)) continue;
    const std::size_t c = clusters.size();
    clusters.emplace_back();
    std::vector<std::size_t> frontier{seed};
    label[seed] = c;
    while (!frontier.empty()) {
      const std::size_t p = frontier.back();
      frontier.pop_back();
      clusters[c].push_back(p);
      if (!is_core(p)) continue;  // a border particle joins but does not expand the cluster
      for (std::size_t q : neighbours[p])
        if (label[q] == unassigned) label[q] = c, frontier.push_back(q);
    }
  }
  return clusters;
}

namespace {

bool fluctuations_aligned(const Vec3& a, const Vec3& b, double min_cos) {
  const double norms = a.norm() * b.norm();
  return norms > 0.0 && a.dot(b) >= min_cos * norms;
}

double force_threshold(const ClusterOptions& o) {
  return o.surface_tension > 0.0 ? o.force_factor * o.surface_tension * o.particle_radius
                                 : o.dry_force_threshold;
}

}  // namespace

std::vector<Cluster> find_clusters(const Frame& frame, const CellMeanVelocity& mean_velocity,
                                   const ClusterOptions& options) {
  if (mean_velocity.frames() < options.min_frames)
    throw InputError("clusters: the local mean velocity needs at least " +
                     std::to_string(options.min_frames) + " frames, got " +
                     std::to_string(mean_velocity.frames()));
  if (frame.contacts.size() == 0 || frame.contacts.force_normal.size() != frame.contacts.size())
    throw InputError("clusters: expected contacts with normal forces in frame " + std::to_string(frame.step));
  std::unordered_map<std::int64_t, std::size_t> index_of;
  for (std::size_t p = 0; p < frame.size(); ++p) index_of[frame.id[p]] = p;
  std::vector<std::optional<Vec3>> fluctuation(frame.size());
  for (std::size_t p = 0; p < frame.size(); ++p)
    if (const auto vm = mean_velocity.at(frame.position[p])) fluctuation[p] = frame.velocity[p] - *vm;

  const double min_force = force_threshold(options);
  const double min_cos = std::cos(options.max_angle_deg * std::numbers::pi / 180.0);
  std::vector<std::array<std::size_t, 2>> kept;
  for (std::size_t c = 0; c < frame.contacts.size(); ++c) {
    const auto [i, j] = frame.contacts.pairs[c];
    if (wall_id::is_wall(j) || frame.contacts.force_normal[c].norm() < min_force) continue;
    const auto a = index_of.find(i), b = index_of.find(j);
    if (a == index_of.end() || b == index_of.end()) continue;
    const auto& fa = fluctuation[a->second];
    const auto& fb = fluctuation[b->second];
    if (fa && fb && fluctuations_aligned(*fa, *fb, min_cos)) kept.push_back({a->second, b->second});
  }
  std::vector<Cluster> clusters;
  for (const auto& members : dbscan_on_graph(frame.size(), kept, options.min_points)) {
    Cluster cluster;
    for (std::size_t p : members) cluster.ids.push_back(frame.id[p]), cluster.centroid += frame.position[p];
    cluster.centroid /= static_cast<double>(members.size());
    clusters.push_back(std::move(cluster));
  }
  return clusters;
}

void locate_clusters(std::vector<Cluster>& clusters, const Polyline& surface, const Polyline& shear_band_top,
                     const Polyline& interface) {
  for (auto& c : clusters) {
    const double x = c.centroid.x(), y = c.centroid.y();
    if (const auto ys = height_at(surface, x)) c.depth_below_surface = *ys - y;
    const auto top = height_at(shear_band_top, x);
    const auto bottom = height_at(interface, x);
    c.in_shear_band = top && bottom && y <= *top && y >= *bottom;
  }
}

}  // namespace grainbridge::analysis
