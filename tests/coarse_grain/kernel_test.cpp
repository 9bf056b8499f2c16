#include "coarse_grain/kernels/kernel.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

using Eigen::Vector3d;
using grainbridge::coarse_grain::Kernel;
using grainbridge::coarse_grain::KernelType;

namespace {

constexpr double pi = std::numbers::pi;

// Integral of a radial kernel over its support by composite Simpson in r.
double radial_integral(const Kernel& k) {
  const int n = 20000;
  const double h = k.reach() / n;
  const double shell[] = {2.0, 2.0 * pi, 4.0 * pi};  // measure of the unit sphere in D = 1, 2, 3
  double sum = 0.0;
  for (int i = 0; i <= n; ++i) {
    const double r = i * h;
    const double weight = (i == 0 || i == n) ? 1.0 : (i % 2 ? 4.0 : 2.0);
    // Stay inside the support at the end point, where the Gaussian is cut off.
    sum += weight * k.value(Vector3d(std::min(r, k.reach() * (1 - 1e-15)), 0, 0)) *
           std::pow(r, k.dimension() - 1);
  }
  return sum * h / 3.0 * shell[k.dimension() - 1];
}

// Simpson quadrature of phi(r - s segment) over s in [0, 1], split where the line crosses the
// support boundary (sphere or box faces) and at the closest approach, so that each piece is smooth.
double line_quadrature(const Kernel& k, const Vector3d& r, const Vector3d& seg, int points = 1000) {
  const int D = k.dimension();
  double a2 = 0, a1 = 0, a0 = 0;
  for (int i = 0; i < D; ++i) a2 += seg[i] * seg[i], a1 += -2 * r[i] * seg[i], a0 += r[i] * r[i];
  std::vector<double> cuts{0.0, 1.0};
  if (a2 > 0) {
    cuts.push_back(-a1 / (2 * a2));
    const double disc = a1 * a1 - 4 * a2 * (a0 - k.reach() * k.reach());
    if (disc > 0)
      for (double sign : {-1.0, 1.0}) cuts.push_back((-a1 + sign * std::sqrt(disc)) / (2 * a2));
  }
  for (int i = 0; i < D; ++i)  // the faces of the Heaviside box
    if (seg[i] != 0)
      for (double sign : {-1.0, 1.0}) cuts.push_back((r[i] + sign * k.reach()) / seg[i]);
  std::erase_if(cuts, [](double s) { return s < 0 || s > 1; });
  std::sort(cuts.begin(), cuts.end());
  double total = 0;
  for (std::size_t c = 0; c + 1 < cuts.size(); ++c) {
    const double lo = cuts[c], hi = cuts[c + 1], h = (hi - lo) / points;
    if (hi <= lo) continue;
    double sum = 0;
    for (int i = 0; i <= points; ++i) {
      // Sample just inside each piece: the truncated kernel is discontinuous at its boundary.
      const double s = lo + h * std::clamp(double(i), 1e-9, points - 1e-9);
      const double weight = (i == 0 || i == points) ? 1.0 : (i % 2 ? 4.0 : 2.0);
      sum += weight * k.value(r - s * seg);
    }
    total += sum * h / 3.0;
  }
  return total;
}

}  // namespace

TEST(GaussianKernel, PrefactorsAreRenormalisedToTheThreeWidthCutoff) {
  const double w = 1e-3;
  EXPECT_NEAR(Kernel(KernelType::gauss, w, 1).prefactor() * std::sqrt(2 * pi) * w, 1.0 / 0.99730, 1e-5);
  EXPECT_NEAR(Kernel(KernelType::gauss, w, 2).prefactor() * 2 * pi * w * w, 1.0112, 1e-4);
  EXPECT_NEAR(Kernel(KernelType::gauss, w, 3).prefactor() * std::pow(2 * pi, 1.5) * w * w * w, 1.0302, 1e-4);
  EXPECT_DOUBLE_EQ(Kernel(KernelType::gauss, w, 2).reach(), 3 * w);
}

TEST(Kernels, IntegrateToOneOverTheirSupportInEveryDimension) {
  for (int D = 1; D <= 3; ++D) {
    EXPECT_NEAR(radial_integral(Kernel(KernelType::gauss, 0.7e-3, D)), 1.0, 1e-10) << "gauss D=" << D;
    EXPECT_NEAR(radial_integral(Kernel(KernelType::lucy, 2.1e-3, D)), 1.0, 1e-10) << "lucy D=" << D;
  }
  // The Heaviside box of side w holds 1/w^D on a volume w^D.
  const Kernel box(KernelType::heaviside, 2e-3, 2);
  EXPECT_DOUBLE_EQ(box.value(Vector3d(0.999e-3, -1e-3, 0)) * 4e-6, 1.0);
  EXPECT_EQ(box.value(Vector3d(1e-3, 0, 0)), 0.0);  // half-open: a bin face belongs to one bin
}

TEST(LucyKernel, HasTheGaussianVarianceAtTheDocumentedSupport) {
  // Second moment along one axis of Lucy with c = 3.35 w equals w^2 in 2D.
  const Kernel k(KernelType::lucy, 3.35, 2);
  const int n = 800;
  const double h = 2 * k.reach() / n;
  double m2 = 0;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      const Vector3d r(-k.reach() + (i + 0.5) * h, -k.reach() + (j + 0.5) * h, 0);
      m2 += r.x() * r.x() * k.value(r) * h * h;
    }
  EXPECT_NEAR(std::sqrt(m2), 1.0, 2e-3);
  EXPECT_NEAR(k.equivalent_gauss_width(), 1.0, 1e-12);
}

// CG-7: the closed-form line integral equals 1000-point quadrature for random geometries.
TEST(LineIntegral, ClosedFormEqualsQuadratureForRandomBranches) {
  std::mt19937 gen(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (KernelType type : {KernelType::gauss, KernelType::lucy, KernelType::heaviside})
    for (int D = 1; D <= 3; ++D) {
      const double width = type == KernelType::gauss ? 0.5 : type == KernelType::lucy ? 1.7 : 2.0;
      const Kernel k(type, width, D);
      for (int trial = 0; trial < 200; ++trial) {
        const Vector3d r = 2.0 * Vector3d(u(gen), u(gen), u(gen));
        const Vector3d seg = 1.2 * Vector3d(u(gen), u(gen), u(gen));
        const double expected = line_quadrature(k, r, seg);
        EXPECT_NEAR(k.line_integral(r, seg), expected, 1e-8 * k.prefactor())
            << grainbridge::coarse_grain::kernel_name(type) << " D=" << D << " trial " << trial;
      }
    }
}

TEST(LineIntegral, BranchNearlyParallelToTheAveragedAxis) {
  // In the (x, y) cross-section a branch along z projects to (almost) a point.
  const Kernel k(KernelType::gauss, 0.5e-3, 2);
  const Vector3d r(0.3e-3, -0.4e-3, 0);
  for (double tilt : {0.0, 1e-12, 1e-9, 1e-7, 1e-4, 1e-2}) {
    const Vector3d seg(2e-3 * tilt, -1e-3 * tilt, 0);  // projection of a 2 mm branch tilted off z
    const double expected = tilt == 0.0 ? k.value(r) : line_quadrature(k, r, seg);
    EXPECT_NEAR(k.line_integral(r, seg), expected, 1e-8 * k.prefactor()) << "tilt " << tilt;
  }
}

TEST(LineIntegral, IntegratesToOneOverTheResolvedSpace) {
  // integral of psi over the plane = 1 for any branch: the contact stress keeps f (x) r exactly.
  const Kernel k(KernelType::gauss, 0.5, 2);
  const Vector3d seg(0.8, 0.6, 0);
  const double h = 0.02;
  double sum = 0;
  for (double x = -3; x < 4; x += h)
    for (double y = -3; y < 4; y += h) sum += k.line_integral(Vector3d(x + h / 2, y + h / 2, 0), seg) * h * h;
  EXPECT_NEAR(sum, 1.0, 2e-4);  // limited by the sampling of the cut-off edge
}
