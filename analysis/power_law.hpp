#pragma once
// Discrete power law P(N) = N^-alpha / zeta(alpha, N_min) for N >= N_min, fitted by maximum
// likelihood with N_min chosen by the Kolmogorov-Smirnov distance (Clauset, Shalizi, Newman 2009,
// SIAM Review 51, 661, eqs. 3.5 and 3.9), never by a line fit in log-log axes.
#include <cstdint>
#include <span>

namespace grainbridge::analysis {

// Hurwitz zeta function zeta(s, q) = sum_{k>=0} (k + q)^-s for s > 1, q > 0 (Euler-Maclaurin).
double hurwitz_zeta(double s, double q);

struct PowerLawOptions {
  int min_tail = 10;         // N_min candidates keep at least this many sizes in the tail
  double confidence = 0.95;  // two-sided, normal approximation with the Fisher information
  double alpha_lo = 1.0 + 1e-6, alpha_hi = 10.0;  // search bracket
};

struct PowerLawFit {
  double alpha = 0.0;
  double alpha_error = 0.0;               // standard error from the Fisher information at the estimate
  double alpha_lo = 0.0, alpha_hi = 0.0;  // confidence interval
  std::int64_t n_min = 0, n_max = 0;      // fitted range of sizes
  std::size_t tail_count = 0, sample_count = 0;
  double ks_distance = 0.0;
};

// Maximum-likelihood alpha for the sizes >= n_min (exposed for tests and a fixed N_min).
double power_law_alpha(std::span<const std::int64_t> tail, std::int64_t n_min,
                       const PowerLawOptions& options = {});

// InputError when fewer than min_tail sizes are >= 1.
PowerLawFit fit_power_law(std::span<const std::int64_t> sizes, const PowerLawOptions& options = {});

}  // namespace grainbridge::analysis
