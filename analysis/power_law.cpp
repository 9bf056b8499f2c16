#include "analysis/power_law.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <string>
#include <vector>

#include "common/error.hpp"

namespace grainbridge::analysis {

double hurwitz_zeta(double s, double q) {
  constexpr int direct_terms = 12;
  // B_2j / (2j)! for j = 1..6
  constexpr std::array<double, 6> bernoulli_over_factorial{
      1.0 / 12, -1.0 / 720, 1.0 / 30240, -1.0 / 1209600, 1.0 / 47900160, -691.0 / 1307674368000.0};
  double sum = 0.0;
  for (int k = 0; k < direct_terms; ++k) sum += std::pow(q + k, -s);
  const double N = q + direct_terms;
  sum += std::pow(N, 1.0 - s) / (s - 1.0) + 0.5 * std::pow(N, -s);
  double rising = s;  // s (s+1) ... (s+2j-2)
  double power = std::pow(N, -s - 1.0);
  for (std::size_t j = 0; j < bernoulli_over_factorial.size(); ++j) {
    sum += bernoulli_over_factorial[j] * rising * power;
    rising *= (s + 2.0 * j + 1.0) * (s + 2.0 * j + 2.0);
    power /= N * N;
  }
  return sum;
}

namespace {

double log_likelihood(double alpha, double n, double sum_log, std::int64_t n_min) {
  return -n * std::log(hurwitz_zeta(alpha, static_cast<double>(n_min))) - alpha * sum_log;
}

// Golden-section search of a concave function on [lo, hi].
template <class F>
double maximise(F f, double lo, double hi) {
  const double ratio = 0.5 * (std::sqrt(5.0) - 1.0);
  double a = hi - ratio * (hi - lo), b = lo + ratio * (hi - lo);
  double fa = f(a), fb = f(b);
  for (int iteration = 0; iteration < 200 && hi - lo > 1e-10; ++iteration) {
    if (fa < fb)
      lo = a, a = b, fa = fb, b = lo + ratio * (hi - lo), fb = f(b);
    else
      hi = b, b = a, fb = fa, a = hi - ratio * (hi - lo), fa = f(a);
  }
  return 0.5 * (lo + hi);
}

// Second derivative in alpha of ln zeta(alpha, n_min): the Fisher information per sample.
double fisher_information(double alpha, std::int64_t n_min) {
  const double h = 1e-3, q = static_cast<double>(n_min);
  const auto ln_zeta = [&](double s) { return std::log(hurwitz_zeta(s, q)); };
  return (ln_zeta(alpha + h) - 2.0 * ln_zeta(alpha) + ln_zeta(alpha - h)) / (h * h);
}

// Largest distance between the empirical and the fitted CDF of the sorted tail.
double ks_distance(std::span<const std::int64_t> sorted_tail, double alpha, std::int64_t n_min) {
  const double norm = hurwitz_zeta(alpha, static_cast<double>(n_min));
  const double n = static_cast<double>(sorted_tail.size());
  double distance = 0.0;
  for (std::size_t k = 0; k < sorted_tail.size(); ++k) {
    if (k + 1 < sorted_tail.size() && sorted_tail[k + 1] == sorted_tail[k]) continue;
    const double empirical = static_cast<double>(k + 1) / n;
    const double model = 1.0 - hurwitz_zeta(alpha, static_cast<double>(sorted_tail[k] + 1)) / norm;
    distance = std::max(distance, std::abs(empirical - model));
  }
  return distance;
}

// z with P(|Z| < z) = confidence for a standard normal Z, by bisection on erf.
double normal_quantile(double confidence) {
  double lo = 0.0, hi = 10.0;
  for (int k = 0; k < 100; ++k) {
    const double mid = 0.5 * (lo + hi);
    (std::erf(mid / std::sqrt(2.0)) < confidence ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

}  // namespace

double power_law_alpha(std::span<const std::int64_t> tail, std::int64_t n_min,
                       const PowerLawOptions& options) {
  double sum_log = 0.0;
  for (auto size : tail) sum_log += std::log(static_cast<double>(size));
  const double n = static_cast<double>(tail.size());
  return maximise([&](double a) { return log_likelihood(a, n, sum_log, n_min); }, options.alpha_lo,
                  options.alpha_hi);
}

PowerLawFit fit_power_law(std::span<const std::int64_t> sizes, const PowerLawOptions& options) {
  std::vector<std::int64_t> sorted;
  for (auto s : sizes)
    if (s >= 1) sorted.push_back(s);
  std::sort(sorted.begin(), sorted.end());
  const auto min_tail = static_cast<std::size_t>(std::max(options.min_tail, 2));
  if (sorted.size() < min_tail)
    throw InputError("power law: expected at least " + std::to_string(min_tail) + " cluster sizes, got " +
                     std::to_string(sorted.size()));
  PowerLawFit best;
  best.ks_distance = 2.0;
  for (std::size_t first = 0; sorted.size() - first >= min_tail; ++first) {
    if (first > 0 && sorted[first] == sorted[first - 1]) continue;
    const std::span<const std::int64_t> tail(sorted.data() + first, sorted.size() - first);
    if (tail.front() == tail.back()) break;  // a single size carries no slope
    const double alpha = power_law_alpha(tail, tail.front(), options);
    const double distance = ks_distance(tail, alpha, tail.front());
    if (distance >= best.ks_distance) continue;
    best.alpha = alpha;
    best.ks_distance = distance;
    best.n_min = tail.front();
    best.tail_count = tail.size();
  }
  if (best.tail_count == 0) throw InputError("power law: every cluster has the same size, no slope to fit");
  best.n_max = sorted.back();
  best.sample_count = sorted.size();
  best.alpha_error =
      1.0 / std::sqrt(static_cast<double>(best.tail_count) * fisher_information(best.alpha, best.n_min));
  const double z = normal_quantile(options.confidence);
  best.alpha_lo = best.alpha - z * best.alpha_error;
  best.alpha_hi = best.alpha + z * best.alpha_error;
  return best;
}

}  // namespace grainbridge::analysis
