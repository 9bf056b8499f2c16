// CG-5 for a static packing: a few hundred dry beads settled by the real
// DEM in a box of [[walls]] planes (floor, two side walls, front and back plates), coarse-grained
// in xy over the box depth with its particle and wall contacts. Inside the packing, away from the
// walls and the free surface, the static momentum balance div(sigma) = rho g + t (sigma
// compression-positive, t the boundary force density) closes to within 5 % of |rho g| with the
// fields' central differences (Gauss w = 1 d, spacing w/4), and the boundary force integrates to
// the total weight within 1 %. Softened beads (E = 1e7 Pa; 1e6 Pa overlaps past the guard when the
// lattice collapses) with strong damping (e = 0.1) settle in under 0.5 s simulated.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <iostream>
#include <limits>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "coarse_grain/coarse_grainer.hpp"
#include "coarse_grain/settings.hpp"
#include "tests/coarse_grain/cg_frames.hpp"
#include "tests/stability/stability_run.hpp"

namespace grainbridge {
namespace {

namespace cg = coarse_grain;

constexpr double d = 2e-3;        // mean diameter (m)
constexpr double box_x = 12 * d;  // side walls at x = 0 and box_x
constexpr double box_z = 4 * d;   // front and back plates at z = 0 and box_z
constexpr double g = 9.81;
constexpr int nx = 10, ny = 24, nz = 3;  // 720 beads dropped from a loose lattice

std::string plane(const Vec3& point, const Vec3& normal) {
  std::ostringstream s;
  s.precision(17);
  s << "[[walls]]\ntype = \"plane\"\npoint = [" << point.x() << ", " << point.y() << ", " << point.z()
    << "]\nnormal = [" << normal.x() << ", " << normal.y() << ", " << normal.z() << "]\n";
  return s.str();
}

std::string scene_toml() {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  std::ostringstream s;
  s.precision(17);
  s << "[material]\nyoungs_modulus = 1e7\nrestitution = 0.1\n";
  s << "[gravity]\n";
  s << "[particles]\n";
  const double spacing = 1.1 * d;
  for (int j = 0; j < ny; ++j)
    for (int k = 0; k < nz; ++k)
      for (int i = 0; i < nx; ++i) {
        const double jitter = 0.04 * d;
        s << "[[particles.list]]\nposition = [" << 0.6 * d + i * spacing + jitter * unit(rng) << ", "
          << 0.6 * d + j * spacing << ", " << 0.6 * d + k * spacing + jitter * unit(rng)
          << "]\nradius = " << 0.5 * d * (1.0 + 0.05 * unit(rng)) << "\n";
      }
  s << plane(Vec3::Zero(), Vec3(0, 1, 0)) << plane(Vec3::Zero(), Vec3(1, 0, 0))
    << plane(Vec3(box_x, 0, 0), Vec3(-1, 0, 0)) << plane(Vec3::Zero(), Vec3(0, 0, 1))
    << plane(Vec3(0, 0, box_z), Vec3(0, 0, -1));
  return s.str();
}

TEST(MomentumBalance, SettledPackingClosesStaticBalanceWithBoundaryForces) {
  const auto start = std::chrono::steady_clock::now();
  const dem::Scene scene = stability::load_scene("momentum-balance-box", scene_toml());
  dem::Simulation sim(scene, dem::scene_particles(scene));

  // Settle until the translational kinetic energy is a tiny fraction of the energy scale N m g d
  // (the static balance needs the accelerations, not the spins: a bead can keep spinning about its
  // contact normal, which no torque of the contact model resists).
  const auto& p = sim.particles();
  double weight = 0.0;
  for (std::size_t i = 0; i < p.owned; ++i) weight += p.mass[i] * g;
  const double energy_scale = weight * d;
  const auto chunk = static_cast<std::int64_t>(std::ceil(0.05 / sim.time_step()));
  double translational = 1.0, rotational = 1.0;
  for (int chunks = 1; chunks <= 30; ++chunks) {  // at most 1.5 s simulated
    ASSERT_EQ(sim.advance(chunk), chunk) << sim.instability()->reason;
    const auto e = sim.energy();
    translational = e.kinetic_translational / energy_scale;
    rotational = e.kinetic_rotational / energy_scale;
    if (chunks >= 6 && translational < 1e-10) break;
  }
  const double settle_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::cout << "[momentum balance] settled " << sim.time() << " s simulated (" << sim.steps() << " steps of "
            << sim.time_step() << " s) in " << settle_seconds << " s; kinetic / (N m g d): translational "
            << translational << ", rotational " << rotational << "; max overlap ratio "
            << sim.clock().max_overlap_ratio << "\n";
  ASSERT_LT(translational, 1e-10);

  const Frame frame = sim.frame();
  std::size_t wall_contacts = 0;
  for (const auto& pair : frame.contacts.pairs) wall_contacts += wall_id::is_wall(pair[1]) ? 1 : 0;
  ASSERT_GT(wall_contacts, 50u);

  cg::CoarseGrainSettings s;
  s.kernel = cg::KernelType::gauss;
  s.width_d = 1.0;
  s.spacing_d = 0.25;  // w/4: central differences at w/2 alone leave up to ~5 % (measured 4.8 %)
  s.coordinates = cg::CoordinateKind::xy;
  s.depth = box_z;
  s.fields = {"density", "stress_contact", "boundary_force"};
  const cg::CoarseGrainConfig config = cg::testing::config_for(frame, s);
  const double w = config.width;
  const cg::Fields fields = cg::testing::coarse_grain_frames({frame}, config);
  const cg::Grid& grid = fields.grid;
  const auto& rho = fields.at("density");
  const auto& sigma = fields.at("stress_contact");
  const auto& t = fields.at("boundary_force");

  // The free surface: the lowest of the column tops (highest bead top in each 2 d wide column).
  double surface = std::numeric_limits<double>::infinity();
  for (double x0 = 0.0; x0 < box_x - 1e-12; x0 += 2 * d) {
    double top = 0.0;
    for (std::size_t i = 0; i < frame.size(); ++i)
      if (frame.position[i].x() >= x0 && frame.position[i].x() < x0 + 2 * d)
        top = std::max(top, frame.position[i].y() + frame.radius[i]);
    surface = std::min(surface, top);
  }
  const double margin = 3 * w;  // the kernel's cut-off: fields there feel no wall or surface
  const double hx = grid.spacing.x(), hy = grid.spacing.y();
  double max_residual = 0.0, sum_squares = 0.0, bulk_rho = 0.0;
  int interior = 0;
  for (int j = 1; j + 1 < grid.n[1]; ++j)
    for (int i = 1; i + 1 < grid.n[0]; ++i) {
      const Vec3 x = grid.point(i, j);
      if (x.x() < margin || x.x() > box_x - margin || x.y() < margin || x.y() > surface - margin - d)
        continue;
      const std::size_t c = grid.index(i, j);
      const std::size_t e = grid.index(i + 1, j), wst = grid.index(i - 1, j);
      const std::size_t n = grid.index(i, j + 1), so = grid.index(i, j - 1);
      auto ddx = [&](int comp) { return (sigma.at(e, comp) - sigma.at(wst, comp)) / (2 * hx); };
      auto ddy = [&](int comp) { return (sigma.at(n, comp) - sigma.at(so, comp)) / (2 * hy); };
      // div_a sigma = d sigma_ab / dx_b (b: the branch index); gravity (0, -g, 0).
      const double rx = ddx(0) + ddy(1) - t.at(c, 0);
      const double ry = ddx(3) + ddy(4) - (-rho.at(c) * g + t.at(c, 1));
      const double residual = std::hypot(rx, ry) / (rho.at(c) * g);
      EXPECT_LT(residual, 0.05) << "at (" << x.x() / d << " d, " << x.y() / d << " d): residual (" << rx
                                << ", " << ry << ") Pa/m, rho g = " << rho.at(c) * g;
      max_residual = std::max(max_residual, residual);
      sum_squares += residual * residual;
      bulk_rho += rho.at(c);
      ++interior;
    }
  ASSERT_GT(interior, 50) << "surface at " << surface / d << " d";
  const double weight_from_boundary = cg::testing::grid_integral(fields, "boundary_force", 1);
  const double sideways = cg::testing::grid_integral(fields, "boundary_force", 0);
  const double total_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::cout << "[momentum balance] " << frame.size() << " beads, " << frame.contacts.size() << " contacts ("
            << wall_contacts << " with walls), surface at " << surface / d << " d; w = " << w / d
            << " d, spacing " << hx / d << " d; " << interior << " interior points, mean solid fraction "
            << bulk_rho / interior / 2460.0 << "; |div sigma - rho g - t| / (rho g): max " << max_residual
            << ", rms " << std::sqrt(sum_squares / interior) << "; boundary force y / weight "
            << weight_from_boundary / weight << ", x / weight " << sideways / weight << "; " << total_seconds
            << " s in all\n";
  EXPECT_NEAR(weight_from_boundary / weight, 1.0, 0.01);
  EXPECT_NEAR(sideways / weight, 0.0, 0.01);
}

}  // namespace
}  // namespace grainbridge
