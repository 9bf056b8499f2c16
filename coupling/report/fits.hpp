#pragma once
// Fits across runs (docs/analysis.md, "grainbridge report"): theta against C_E as a line with R^2, the lambda
// in C_E = Bo^(1/2) + lambda Fr that makes that line collapse the runs best, and Pearson's r.
#include <optional>
#include <span>

namespace grainbridge::coupling::report {

struct LineWithR2 {
  double slope = 0.0;
  double intercept = 0.0;
  double r_squared = 0.0;
  std::size_t points = 0;
};

// Least-squares y = slope x + intercept; std::nullopt for fewer than two distinct x.
std::optional<LineWithR2> fit_line_r2(std::span<const double> x, std::span<const double> y);

// Pearson correlation coefficient; std::nullopt for fewer than two points or a constant series.
std::optional<double> pearson(std::span<const double> x, std::span<const double> y);

struct LambdaFit {
  double lambda = 0.0;
  LineWithR2 line;  // theta against C_E = Bo^(1/2) + lambda Fr
};

// The lambda minimising the residual of the line theta = a + b (Bo^(1/2) + lambda Fr). The
// residual is that of the linear model theta = a + b Bo^(1/2) + c Fr with lambda = c / b, so the
// minimum is found exactly by that least-squares problem. std::nullopt when the runs cannot
// separate the two terms (fewer than four runs, Bo or Fr constant, or b = 0).
std::optional<LambdaFit> fit_lambda(std::span<const double> theta, std::span<const double> bond,
                                    std::span<const double> froude);

}  // namespace grainbridge::coupling::report
