// The halo of the domain decomposition at rank counts this machine cannot run (docs/parallel.md,
// "Scaling model"): the settled paper-drum bed (the benchmark's cached checkpoint, see dem_drum)
// and a 1e6-bead bed built from it (each bead replaced by 27 on a 3x larger drum) are cut into
// P boxes exactly as a run cuts them, and each box's owned particles, ghosts and sent ghosts are
// counted. Prints one row per P; bench/results/halo_model.csv holds a run.
//
//   halo_model CHECKPOINT   (its scene is the one the checkpoint was written with)
#include <algorithm>
#include <cstdio>
#include <vector>

#include "common/hdf5.hpp"
#include "dem/io/checkpoint.hpp"
#include "dem/parallel/domain.hpp"
#include "dem/scene/scene.hpp"

using namespace grainbridge;
using namespace grainbridge::dem;

namespace {

struct Halo {
  double mean_owned = 0, most_owned = 0, mean_ghosts = 0, most_ghosts = 0, most_sent = 0, most_peers = 0;
};

Halo halo(const std::vector<Vec3>& x, int ranks, double width) {
  const std::vector<Box> boxes = bisect(x, ranks);
  const auto p = static_cast<std::size_t>(ranks);
  std::vector<double> owned(p, 0), ghosts(p, 0), sent(p, 0);
  std::vector<std::vector<char>> peer(p, std::vector<char>(p, 0));
  for (const Vec3& xi : x) {
    std::size_t own = 0;
    while (own + 1 < p && !boxes[own].contains(xi)) ++own;
    owned[own] += 1;
    for (std::size_t r = 0; r < p; ++r)
      if (r != own && boxes[r].distance(xi) < width) ghosts[r] += 1, sent[own] += 1, peer[own][r] = 1;
  }
  Halo h;
  for (std::size_t r = 0; r < p; ++r) {
    h.mean_owned += owned[r] / ranks, h.mean_ghosts += ghosts[r] / ranks;
    h.most_owned = std::max(h.most_owned, owned[r]), h.most_ghosts = std::max(h.most_ghosts, ghosts[r]);
    h.most_sent = std::max(h.most_sent, sent[r]);
    double peers = 0;
    for (std::size_t q = 0; q < p; ++q) peers += peer[r][q];
    h.most_peers = std::max(h.most_peers, peers);
  }
  return h;
}

// Each bead becomes 27 on a drum 3 times as large (same fill, same grain): a 1e6-bead bed.
std::vector<Vec3> scaled_up(const std::vector<Vec3>& x, double spacing) {
  std::vector<Vec3> out;
  out.reserve(27 * x.size());
  for (const Vec3& xi : x)
    for (int i = -1; i <= 1; ++i)
      for (int j = -1; j <= 1; ++j)
        for (int k = -1; k <= 1; ++k) out.push_back(3.0 * xi + spacing * Vec3(i, j, k));
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: halo_model CHECKPOINT\n");
    return 2;
  }
  try {
    const Scene scene = parse_scene_text(h5::File::open(argv[1]).string_attribute("scene"), argv[1]);
    const Simulation sim = read_checkpoint(argv[1], scene);
    const double width = sim.sort_cell();
    const double d = 2.0 * sim.particles().min_radius();
    const std::vector<Vec3> paper = sim.particles().position;
    const std::vector<Vec3> big = scaled_up(paper, d);
    std::printf(
        "bed,particles,ranks,mean_owned,most_owned,mean_ghosts,most_ghosts,most_sent,most_peers,ghost_width_"
        "m\n");
    for (const auto& [name, x] : {std::pair{"paper", &paper}, std::pair{"1e6", &big}})
      for (int ranks : {2, 3, 4, 8, 16, 32, 64, 128, 256, 512, 1024}) {
        const Halo h = halo(*x, ranks, width);
        std::printf("%s,%zu,%d,%.1f,%.0f,%.1f,%.0f,%.0f,%.0f,%.4g\n", name, x->size(), ranks, h.mean_owned,
                    h.most_owned, h.mean_ghosts, h.most_ghosts, h.most_sent, h.most_peers, width);
      }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "halo_model: %s\n", e.what());
    return 1;
  }
  return 0;
}
