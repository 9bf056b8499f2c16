// C-5: the bridge state lives in the pair history and must survive
// neighbour-list rebuilds. A wet, moving cluster run with a skin that forces a rebuild almost every
// step must follow the same trajectory as with a skin that rebuilds rarely.
#include <random>
#include <sstream>

#include "tests/stability/stability_run.hpp"

namespace grainbridge::stability {
namespace {

std::string wet_cluster(double skin) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  std::ostringstream s;
  s.precision(17);
  s << "[material]\nyoungs_modulus = 1e7\n[particles]\n";
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      for (int k = 0; k < 3; ++k)
        s << "[[particles.list]]\nposition = [" << i * 2.12e-3 << ", " << j * 2.12e-3 << ", " << k * 2.12e-3
          << "]\nradius = " << 1e-3 * (1.0 + 0.05 * unit(rng)) << "\nvelocity = [" << 0.1 * unit(rng) << ", "
          << 0.1 * unit(rng) << ", " << 0.1 * unit(rng) << "]\n";
  s << "[liquid]\nsurface_tension = 0.073\nviscosity = 8.9e-4\n[neighbour]\nskin = " << skin << "\n";
  return s.str();
}

TEST(BridgeHistory, SurvivesNeighbourRebuildsBitForBit) {
  const auto often = load_scene("rebuild-often", wet_cluster(1e-9));
  const auto rarely = load_scene("rebuild-rarely", wet_cluster(0.4e-3));
  Simulation a(often, dem::scene_particles(often));
  Simulation b(rarely, dem::scene_particles(rarely));
  ASSERT_EQ(a.time_step(), b.time_step());
  const RunReport ra = run(a, 3000), rb = run(b, 3000);
  print("rebuild often", ra);
  print("rebuild rarely", rb);
  std::cout << "[stability] neighbour builds: " << a.neighbours().builds() << " vs "
            << b.neighbours().builds() << "\n";
  ASSERT_TRUE(ra.completed && rb.completed);
  EXPECT_GT(a.neighbours().builds(), 1000);
  EXPECT_LT(b.neighbours().builds(), 100);
  int bridges = 0;
  for (std::size_t k = 0; k < b.neighbours().pairs(); ++k) bridges += b.neighbours().history(k).bridged;
  EXPECT_GT(bridges, 0);
  for (std::size_t i = 0; i < a.particles().owned; ++i) {
    EXPECT_EQ(a.particles().position[i], b.particles().position[i]) << "particle " << i;
    EXPECT_EQ(a.particles().velocity[i], b.particles().velocity[i]) << "particle " << i;
  }
}

}  // namespace
}  // namespace grainbridge::stability
