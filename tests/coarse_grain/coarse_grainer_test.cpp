#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <filesystem>
#include <numbers>
#include <numeric>

#include "cg_frames.hpp"
#include "coarse_grain/fields/derived_fields.hpp"
#include "common/error.hpp"

namespace cg = grainbridge::coarse_grain;
using namespace cg::testing;
using grainbridge::Frame;
using grainbridge::Vec3;

namespace {

constexpr double d = 1e-3;  // particle diameter (m)
constexpr double rho_p = 2500.0;

cg::Fields coarse_grain(const std::vector<Frame>& frames, const cg::CoarseGrainConfig& config) {
  cg::CoarseGrainer grainer(config);
  for (const auto& f : frames) grainer.add(f);
  return grainer.finish();
}

cg::CoarseGrainSettings settings(cg::KernelType kernel, std::vector<std::string> fields = {}) {
  cg::CoarseGrainSettings s;
  s.kernel = kernel;
  s.fields = std::move(fields);
  return s;
}

// Simple cubic lattice of touching spheres (diameter d), centres at (i + 1/2) d.
Frame cubic_lattice(int nx, int ny, int nz, const std::function<Vec3(const Vec3&)>& velocity = {}) {
  Frame f;
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) {
        const Vec3 x((i + 0.5) * d, (j + 0.5) * d, (k + 0.5) * d);
        add_particle(f, x, d / 2, rho_p, velocity ? velocity(x) : Vec3::Zero());
      }
  return f;
}

// A grid of spacing h with the point (i, j) at x0 + (i, j) h in the cross-section.
cg::Grid aligned_grid(const Vec3& x0, double h, int nx, int ny, double z0, double z1) {
  cg::Grid g;
  g.origin = Vec3(x0.x() - 0.5 * h, x0.y() - 0.5 * h, z0);
  g.spacing = Vec3(h, h, z1 - z0);
  g.n = {nx, ny, 1};
  return g;
}

double total_mass(const Frame& f) { return std::accumulate(f.mass.begin(), f.mass.end(), 0.0); }

}  // namespace

// CG-1: the grid integral of the density is the total mass. Bins (Heaviside) are exact; the smooth
// kernels are sampled at points, which integrates them to the accuracy of the grid.
TEST(CoarseGrainMass, GridIntegralOfDensityIsTheTotalMass) {
  const Frame f = random_frame(400, Vec3::Zero(), Vec3(20 * d, 20 * d, 10 * d), 11);
  const double m = total_mass(f);
  auto bins = settings(cg::KernelType::heaviside, {"density"});
  EXPECT_NEAR(grid_integral(coarse_grain({f}, config_for(f, bins)), "density"), m, 1e-12 * m);
  auto lucy = settings(cg::KernelType::lucy, {"density"});
  lucy.spacing_d = 0.125;
  EXPECT_NEAR(grid_integral(coarse_grain({f}, config_for(f, lucy)), "density"), m, 1e-6 * m);
  const auto gauss = settings(cg::KernelType::gauss, {"density"});
  EXPECT_NEAR(grid_integral(coarse_grain({f}, config_for(f, gauss)), "density"), m, 1e-3 * m);
}

TEST(CoarseGrainMomentum, GridIntegralOfMomentumDensityIsTheTotalMomentum) {
  const Frame f = random_frame(400, Vec3::Zero(), Vec3(20 * d, 20 * d, 10 * d), 12);
  Vec3 p = Vec3::Zero();
  for (std::size_t k = 0; k < f.size(); ++k) p += f.mass[k] * f.velocity[k];
  const auto fields =
      coarse_grain({f}, config_for(f, settings(cg::KernelType::heaviside, {"density", "velocity"})));
  const auto& rho = fields.at("density");
  const auto& v = fields.at("velocity");
  for (int a = 0; a < 3; ++a) {
    double sum = 0;
    for (std::size_t g = 0; g < fields.grid.size(); ++g)
      if (rho.at(g) > 0) sum += rho.at(g) * v.at(g, a);
    sum *= fields.grid.cell_volume();
    EXPECT_NEAR(sum, p[a], 1e-12 * total_mass(f)) << "component " << a;
  }
}

// CG-2: one particle integrates to its mass and peaks at A_2 m / T_avg.
TEST(CoarseGrainSingleParticle, IntegratesToOneAndPeaksAtThePrefactor) {
  Frame f;
  add_particle(f, Vec3(3.3e-3, 4.1e-3, 1.5e-3), d / 2, rho_p);
  for (cg::KernelType type : {cg::KernelType::gauss, cg::KernelType::lucy}) {
    cg::CoarseGrainConfig c;
    c.kernel = type;
    c.width = type == cg::KernelType::gauss ? 0.5 * d : 1.7 * d;
    c.coordinates = cg::Coordinates(cg::CoordinateKind::xy, 0.0, 3e-3);
    const double h = type == cg::KernelType::gauss ? c.width / 2 : c.width / 16;
    const int m = static_cast<int>(std::ceil(3.5 * d / h));
    c.grid = aligned_grid(f.position[0] - Vec3(m * h, m * h, 0), h, 2 * m + 1, 2 * m + 1, 0.0, 3e-3);
    c.fields = {"density"};
    const auto fields = coarse_grain({f}, c);
    const cg::Kernel kernel(type, c.width, 2);
    EXPECT_NEAR(fields.at("density").at(fields.grid.index(m, m)), kernel.prefactor() * f.mass[0] / 3e-3,
                1e-12 * kernel.prefactor() * f.mass[0] / 3e-3);
    const double tolerance = type == cg::KernelType::gauss ? 2e-3 : 1e-6;
    EXPECT_NEAR(grid_integral(fields, "density") / f.mass[0], 1.0, tolerance) << cg::kernel_name(type);
  }
}

TEST(CoarseGrainSolidFraction, FaceCentredCubicLatticeGivesItsPackingFraction) {
  const double a = std::sqrt(2.0) * d;  // cubic cell of touching spheres
  const Vec3 basis[] = {{0, 0, 0.25}, {0.5, 0.5, 0.25}, {0.5, 0, 0.75}, {0, 0.5, 0.75}};
  Frame f;
  const int cells = 14, layers = 3;
  for (int k = 0; k < layers; ++k)
    for (int j = 0; j < cells; ++j)
      for (int i = 0; i < cells; ++i)
        for (const Vec3& b : basis) add_particle(f, a * (Vec3(i, j, k) + b), d / 2, rho_p);
  // A wide smooth kernel keeps the lattice ripple small: about 3e-4 for Lucy with c = 3 d, where
  // the 3w cut-off of a Gaussian of w = d leaves about 2e-3.
  auto s = settings(cg::KernelType::lucy, {"solid_fraction"});
  s.width_d = 3.0;
  s.z_min = 0.0, s.z_max = layers * a;  // whole periods along the averaged axis
  const auto fields = coarse_grain({f}, config_for(f, s));
  const double expected = std::numbers::pi / (3.0 * std::sqrt(2.0));
  int checked = 0;
  for (int j = 0; j < fields.grid.n[1]; ++j)
    for (int i = 0; i < fields.grid.n[0]; ++i) {
      const Vec3 x = fields.grid.point(i, j);
      if (x.x() < 4 * d || x.x() > cells * a - 4 * d || x.y() < 4 * d || x.y() > cells * a - 4 * d) continue;
      EXPECT_NEAR(fields.at("solid_fraction").at(fields.grid.index(i, j)), expected,
                  5e-4);  // the residual is the lattice ripple of the kernel
      ++checked;
    }
  EXPECT_GT(checked, 100);
}

// CG-4: a rigid rotation v = omega x r is recovered exactly where the packing is symmetric
// about the CG point (grid points on lattice sites and half sites).
TEST(CoarseGrainVelocity, RigidRotationGivesOmegaCrossR) {
  const Vec3 omega(0, 0, 5.0), centre(10 * d, 10 * d, 0);
  const Frame f = cubic_lattice(20, 20, 3, [&](const Vec3& x) { return Vec3(omega.cross(x - centre)); });
  cg::CoarseGrainConfig c;
  c.width = 0.97 * d;  // no lattice site at exactly the cut-off distance
  c.coordinates = cg::Coordinates(cg::CoordinateKind::xy, 0.0, 3 * d);
  c.grid = aligned_grid(Vec3(0.5 * d, 0.5 * d, 0), d / 2, 39, 39, 0.0, 3 * d);
  c.fields = {"velocity"};
  const auto fields = coarse_grain({f}, c);
  for (int j = 0; j < 39; ++j)
    for (int i = 0; i < 39; ++i) {
      const Vec3 x = fields.grid.point(i, j);
      if ((x - centre).head<2>().lpNorm<Eigen::Infinity>() > 5.5 * d)
        continue;  // symmetric to beyond the reach 3 d
      const Vec3 expected = omega.cross(Vec3(x.x(), x.y(), 0) - centre);
      for (int a = 0; a < 3; ++a)
        EXPECT_NEAR(fields.at("velocity").at(fields.grid.index(i, j), a), expected[a], 1e-6 * 5.0 * 5.5 * d);
    }
}

TEST(CoarseGrainKineticStress, RigidTranslationHasNoKineticStress) {
  const Vec3 U(0.3, -1.2, 0.7);
  const Frame f = random_frame(300, Vec3::Zero(), Vec3(15 * d, 15 * d, 5 * d), 3);
  Frame moving = f;
  for (auto& v : moving.velocity) v = U;
  const auto fields = coarse_grain(
      {moving}, config_for(moving, settings(cg::KernelType::gauss, {"density", "stress_kinetic"})));
  const auto& rho = fields.at("density");
  for (std::size_t g = 0; g < fields.grid.size(); ++g)
    for (int c = 0; c < 9; ++c)
      ASSERT_NEAR(fields.at("stress_kinetic").at(g, c), 0.0, 1e-13 * rho.at(g) * U.squaredNorm());
}

// sum m v v phi - rho V V equals the fluctuation form sum m (v - V(r)) (v - V(r)) phi (2.2).
TEST(CoarseGrainKineticStress, EqualsTheSumOfVelocityFluctuationsAboutTheLocalMean) {
  const Frame f = random_frame(300, Vec3::Zero(), Vec3(15 * d, 15 * d, 5 * d), 4);
  const auto config = config_for(f, settings(cg::KernelType::gauss, {"velocity", "stress_kinetic"}));
  const auto fields = coarse_grain({f}, config);
  const cg::Kernel kernel(config.kernel, config.width, 2);
  const double T = config.coordinates.averaged_measure();
  for (std::size_t g = 0; g < fields.grid.size(); g += 97) {
    const Vec3 r =
        fields.grid.point(static_cast<int>(g % fields.grid.n[0]), static_cast<int>(g / fields.grid.n[0]));
    const Vec3 V(fields.at("velocity").at(g, 0), fields.at("velocity").at(g, 1),
                 fields.at("velocity").at(g, 2));
    if (!std::isfinite(V.x())) continue;
    Eigen::Matrix3d expected = Eigen::Matrix3d::Zero();
    double scale = 0;  // sum m v^2 phi, the size of the terms that cancel
    for (std::size_t p = 0; p < f.size(); ++p) {
      const Vec3 dx(r.x() - f.position[p].x(), r.y() - f.position[p].y(), 0);
      const Vec3 dv = f.velocity[p] - V;
      expected += f.mass[p] * kernel.value(dx) / T * dv * dv.transpose();
      scale += f.mass[p] * kernel.value(dx) / T * f.velocity[p].squaredNorm();
    }
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b)
        EXPECT_NEAR(fields.at("stress_kinetic").at(g, 3 * a + b), expected(a, b), 1e-12 * scale);
  }
}

// Finite inputs that overflow the sums (1e300 m/s squares to inf in the momentum flux) are refused
// naming the inputs and the grid point, not written as inf and nan among the nan of empty points.
TEST(CoarseGrainOverflow, SumsThatAreNotFiniteAreRefusedNamingTheInputs) {
  Frame f = random_frame(50, Vec3::Zero(), Vec3(10 * d, 10 * d, 5 * d), 13);
  const auto config = config_for(f, settings(cg::KernelType::heaviside));
  EXPECT_NO_THROW(coarse_grain({f}, config));
  f.velocity[7] = Vec3(1e300, 0, 0);
  try {
    coarse_grain({f}, config);
    FAIL() << "coarse-grained a velocity of 1e300 m/s";
  } catch (const grainbridge::InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("mass and velocity are not finite at grid point"), std::string::npos) << what;
  }
}

TEST(CoarseGrainThreads, MoreThreadsThanTheLimitAreRefused) {
  const Frame f = random_frame(10, Vec3::Zero(), Vec3(10 * d, 10 * d, 5 * d), 14);
  auto config = config_for(f, settings(cg::KernelType::heaviside));
  config.threads = 5000;
  EXPECT_THROW(cg::CoarseGrainer{config}, grainbridge::InputError);
  config.threads = 2;
  EXPECT_NO_THROW(coarse_grain({f}, config));
}
