// The cluster pipeline (force threshold, aligned velocity fluctuations, DBSCAN) on a frame with
// planted clusters of known sizes, and the discrete power-law fit on samples of a known law.
#include "analysis/clusters.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include "analysis/power_law.hpp"
#include "common/error.hpp"

using namespace grainbridge::coarse_grain;
using namespace grainbridge::analysis;
using grainbridge::Frame;

namespace {

constexpr double gamma_liquid = 0.073, r_p = 1.0e-3;
constexpr double strong = 20 * gamma_liquid * r_p, weak = 5 * gamma_liquid * r_p;  // threshold: 10 gamma r_p
const Vec3 mean_flow(0.2, -0.05, 0.0);

Grid cells() {
  Grid g;
  g.origin = Vec3(0.0, 0.0, 0.0);
  g.spacing = Vec3(0.01, 0.01, 0.03);
  g.n = {4, 4, 1};
  return g;
}

Vec3 direction_deg(double angle) {
  const double a = angle * M_PI / 180.0;
  return Vec3(std::cos(a), std::sin(a), 0.0);
}

struct PlantedFrame {
  Frame frame;
  void add_particle(const Vec3& fluctuation) {
    const auto k = static_cast<std::int64_t>(frame.size());
    frame.id.push_back(100 + k);  // ids are not indices
    frame.position.push_back(Vec3(0.001 + 0.0009 * (k % 40), 0.001 + 0.0009 * (k / 40), 0.01));
    frame.velocity.push_back(mean_flow + fluctuation);
  }
  void add_contact(std::int64_t i, std::int64_t j, double force) {
    frame.contacts.pairs.push_back({100 + i, j < 0 ? j : 100 + j});
    frame.contacts.branch.push_back(Vec3::Zero());
    frame.contacts.force_normal.push_back(Vec3(0.0, force, 0.0));
    frame.contacts.force_tangential.push_back(Vec3::Zero());
    frame.contacts.bridge.push_back(1);
  }
  // A chain of `size` particles whose fluctuations scatter +-25 degrees around `angle`.
  std::int64_t add_chain(int size, double angle) {
    const auto first = static_cast<std::int64_t>(frame.size());
    for (int k = 0; k < size; ++k) add_particle(0.05 * direction_deg(angle + (k % 2 ? 25.0 : -25.0)));
    for (int k = 1; k < size; ++k) add_contact(first + k - 1, first + k, strong);
    return first;
  }
};

CellMeanVelocity steady_flow(const Frame& like, int frames) {
  Frame background = like;
  std::fill(background.velocity.begin(), background.velocity.end(), mean_flow);
  CellMeanVelocity mean(cells());
  for (int f = 0; f < frames; ++f) mean.accumulate(background);
  return mean;
}

std::vector<std::size_t> sizes(const std::vector<Cluster>& clusters) {
  std::vector<std::size_t> out;
  for (const auto& c : clusters) out.push_back(c.ids.size());
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace

TEST(Clusters, RecoversPlantedClustersOfKnownSizesExactly) {
  PlantedFrame planted;
  const auto a = planted.add_chain(3, 0.0);
  const auto b = planted.add_chain(5, 120.0);
  const auto c = planted.add_chain(8, 240.0);
  planted.add_contact(a, b, strong);  // strong but the fluctuations are 120 degrees apart
  planted.add_contact(b + 4, c, strong);
  const auto weak_left = static_cast<std::int64_t>(planted.frame.size());
  planted.add_particle(0.05 * direction_deg(0.0));
  planted.add_particle(0.05 * direction_deg(10.0));
  planted.add_contact(weak_left, weak_left + 1, weak);                    // aligned but below 10 gamma r_p
  planted.add_contact(c + 7, grainbridge::wall_id::drum_mantle, strong);  // walls never join
  const auto cut_off = static_cast<std::int64_t>(planted.frame.size());
  planted.add_particle(0.05 * direction_deg(-25.0 + 61.0));  // 61 degrees from a + 2 (at -25)
  planted.add_contact(a + 2, cut_off, strong);

  const ClusterOptions options{.surface_tension = gamma_liquid, .particle_radius = r_p};
  const auto clusters = find_clusters(planted.frame, steady_flow(planted.frame, 100), options);
  EXPECT_EQ(sizes(clusters), (std::vector<std::size_t>{3, 5, 8}));
  for (const auto& cluster : clusters)
    for (auto id : cluster.ids) EXPECT_GE(id, 100);
}

TEST(Clusters, NeedTheMeanVelocityOverAtLeastTheRequiredFrames) {
  PlantedFrame planted;
  planted.add_chain(3, 0.0);
  const ClusterOptions options{.surface_tension = gamma_liquid, .particle_radius = r_p};
  EXPECT_THROW(find_clusters(planted.frame, steady_flow(planted.frame, 99), options),
               grainbridge::InputError);
  EXPECT_NO_THROW(find_clusters(planted.frame, steady_flow(planted.frame, 100), options));
}

// A cell far below the fields' extent is refused as the coarse-grainer refuses a grid beyond 2e8
// points, naming the option and the counts: --velocity-cell-d 1e-6 had ended analyze in bad_alloc.
TEST(CellMeanVelocity, AGridOfMoreThan2e8CellsIsRefusedNamingTheOption) {
  grainbridge::coarse_grain::Grid area;
  area.n = {40, 20, 1};
  area.spacing = Vec3(1e-3, 1e-3, 5e-3);
  const auto coarse = mean_velocity_grid(area, 2e-3);
  EXPECT_EQ(coarse.n, (std::array<int, 3>{20, 10, 1}));
  try {
    mean_velocity_grid(area, 2e-9);
    ADD_FAILURE() << "a grid of 2e7 x 1e7 cells accepted";
  } catch (const grainbridge::InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("--velocity-cell-d: the local mean velocity grid would have more than 2e8 points: "
                        "20000000 x 10000000 cells"),
              std::string::npos)
        << what;
  }
}

TEST(Clusters, AreLocatedBelowTheSurfaceAndInTheShearBand) {
  std::vector<Cluster> clusters(2);
  clusters[0].centroid = Vec3(0.0, -0.004, 0.0);
  clusters[1].centroid = Vec3(0.0, -0.015, 0.0);
  const Polyline surface{{-1.0, 0.0}, {1.0, 0.0}}, band_top{{-1.0, -0.005}, {1.0, -0.005}}, interface {
    {-1.0, -0.02}, { 1.0, -0.02 }
  };
  locate_clusters(clusters, surface, band_top, interface);
  EXPECT_NEAR(clusters[0].depth_below_surface, 0.004, 1e-15);
  EXPECT_FALSE(clusters[0].in_shear_band);
  EXPECT_NEAR(clusters[1].depth_below_surface, 0.015, 1e-15);
  EXPECT_TRUE(clusters[1].in_shear_band);
}

// Ester et al. 1996: a border point joins the cluster of a core neighbour but does not expand it;
// points that are neither core nor border are noise.
TEST(Dbscan, JoinsBorderPointsAndLeavesNoiseOut) {
  // 0-1-2 chain (1 is core with min_points 3), 3-4 pair (no core), 5 alone.
  const auto clusters = dbscan_on_graph(6, {{0, 1}, {1, 2}, {3, 4}}, 3);
  ASSERT_EQ(clusters.size(), 1u);
  auto members = clusters[0];
  std::sort(members.begin(), members.end());
  EXPECT_EQ(members, (std::vector<std::size_t>{0, 1, 2}));
  EXPECT_EQ(dbscan_on_graph(6, {{0, 1}, {1, 2}, {3, 4}}, 2).size(), 2u);
}

TEST(HurwitzZeta, MatchesClosedForms) {
  const double pi = M_PI;
  EXPECT_NEAR(hurwitz_zeta(2.0, 1.0), pi * pi / 6, 1e-12);
  EXPECT_NEAR(hurwitz_zeta(4.0, 1.0), std::pow(pi, 4) / 90, 1e-12);
  EXPECT_NEAR(hurwitz_zeta(2.0, 3.0), pi * pi / 6 - 1.0 - 0.25, 1e-12);
  EXPECT_NEAR(hurwitz_zeta(2.0, 0.5), pi * pi / 2, 1e-11);  // (2^s - 1) zeta(s)
}

namespace {

// Inversion of P(N >= n) = zeta(alpha, n) / zeta(alpha, n_min), tabulated up to 10^5.
std::vector<std::int64_t> power_law_sample(double alpha, std::int64_t n_min, int count, std::uint64_t seed) {
  std::vector<double> survival;
  const double norm = hurwitz_zeta(alpha, static_cast<double>(n_min));
  for (std::int64_t n = n_min; n < 100000; ++n)
    survival.push_back(hurwitz_zeta(alpha, static_cast<double>(n)) / norm);
  std::mt19937_64 rng(seed);
  std::vector<std::int64_t> out;
  for (int k = 0; k < count; ++k) {
    const double u = static_cast<double>(rng() >> 11) * 0x1.0p-53;  // uniform on [0, 1)
    // the largest n with survival(n) > u
    const auto it = std::upper_bound(survival.begin(), survival.end(), u, std::greater<double>());
    out.push_back(n_min + (it - survival.begin()) - 1);
  }
  return out;
}

}  // namespace

TEST(PowerLaw, IntervalContainsTheAlphaOfTheSampledLaw) {
  const auto sample = power_law_sample(2.5, 1, 3000, 20250101);
  const auto fit = fit_power_law(sample);
  EXPECT_LT(fit.alpha_lo, 2.5);
  EXPECT_GT(fit.alpha_hi, 2.5);
  EXPECT_LT(fit.alpha_hi - fit.alpha_lo, 0.4);
  EXPECT_GE(fit.n_min, 1);
  EXPECT_EQ(fit.n_max, *std::max_element(sample.begin(), sample.end()));
  EXPECT_LT(fit.ks_distance, 0.05);
}

TEST(PowerLaw, FixedMinimumEstimateIsTheLikelihoodMaximum) {
  const auto sample = power_law_sample(2.0, 3, 2000, 7);
  const double alpha = power_law_alpha(sample, 3);
  EXPECT_NEAR(alpha, 2.0, 0.1);
  // d lnL / d alpha = -n zeta'(alpha, 3) / zeta(alpha, 3) - sum ln N vanishes at the estimate.
  double sum_log = 0.0;
  for (auto n : sample) sum_log += std::log(static_cast<double>(n));
  const double h = 1e-5;
  const double dlnz = (std::log(hurwitz_zeta(alpha + h, 3)) - std::log(hurwitz_zeta(alpha - h, 3))) / (2 * h);
  EXPECT_NEAR(-static_cast<double>(sample.size()) * dlnz - sum_log, 0.0, 1e-3 * sum_log);
}

TEST(PowerLaw, RejectsTooFewOrIdenticalSizes) {
  EXPECT_THROW(fit_power_law(std::vector<std::int64_t>{2, 3, 4}), grainbridge::InputError);
  EXPECT_THROW(fit_power_law(std::vector<std::int64_t>(20, 4)), grainbridge::InputError);
}

// The force threshold is force_factor gamma r_p with the radius: a contact of 9.9 gamma r_p is left
// out and one of 10.1 gamma r_p joins. Chains held at 20 gamma r_p alone had not told the radius
// from the diameter.
TEST(Clusters, TheForceThresholdIsTenGammaTimesTheRadius) {
  for (const double factor : {9.9, 10.1}) {
    PlantedFrame planted;
    planted.add_particle(0.05 * direction_deg(0.0));
    planted.add_particle(0.05 * direction_deg(10.0));
    planted.add_particle(0.05 * direction_deg(20.0));
    planted.add_contact(0, 1, factor * gamma_liquid * r_p);
    planted.add_contact(1, 2, factor * gamma_liquid * r_p);
    const ClusterOptions options{.surface_tension = gamma_liquid, .particle_radius = r_p};
    const auto clusters = find_clusters(planted.frame, steady_flow(planted.frame, 100), options);
    EXPECT_EQ(sizes(clusters), factor > 10.0 ? std::vector<std::size_t>{3} : std::vector<std::size_t>{})
        << factor << " gamma r_p";
  }
}

// The standard error of alpha is 1 / sqrt(n_tail I(alpha)), I = d^2 ln zeta(alpha, n_min) / d alpha^2
// the Fisher information of one size in the tail: the sizes below n_min carry none. An error over
// all the sizes had passed the test of the interval, whose fit kept them all.
TEST(PowerLaw, ErrorOfAlphaCountsTheTailAlone) {
  auto sample = power_law_sample(2.2, 6, 1500, 11);
  for (int k = 0; k < 600; ++k) sample.push_back(1 + k % 5);  // flat below n_min = 6: off the law
  const auto fit = fit_power_law(sample);
  ASSERT_LT(fit.tail_count, fit.sample_count);
  const double h = 1e-3, q = static_cast<double>(fit.n_min);
  const auto ln_zeta = [&](double s) { return std::log(hurwitz_zeta(s, q)); };
  const double fisher =
      (ln_zeta(fit.alpha + h) - 2.0 * ln_zeta(fit.alpha) + ln_zeta(fit.alpha - h)) / (h * h);
  EXPECT_NEAR(fit.alpha_error * std::sqrt(static_cast<double>(fit.tail_count) * fisher), 1.0, 1e-6);
}
