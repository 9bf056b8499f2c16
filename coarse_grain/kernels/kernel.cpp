#include "coarse_grain/kernels/kernel.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>

#include "common/error.hpp"

namespace grainbridge::coarse_grain {

namespace {

constexpr double pi = std::numbers::pi;

// A_D of the Gaussian cut off at 3w and renormalised to the truncated support.
double gauss_prefactor(double w, int dimension) {
  const double e = std::exp(-4.5);
  const double erf3 = std::erf(3.0 / std::sqrt(2.0));
  switch (dimension) {
    case 1:
      return 1.0 / (std::sqrt(2.0 * pi) * w * erf3);
    case 2:
      return 1.0 / (2.0 * pi * w * w * (1.0 - e));
    default:
      return 1.0 / (std::pow(2.0 * pi, 1.5) * w * w * w * (erf3 - std::sqrt(2.0 / pi) * 3.0 * e));
  }
}

double lucy_prefactor(double c, int dimension) {
  switch (dimension) {
    case 1:
      return 5.0 / (4.0 * c);
    case 2:
      return 5.0 / (pi * c * c);
    default:
      return 105.0 / (16.0 * pi * c * c * c);
  }
}

double prefactor_for(KernelType type, double width, int dimension) {
  switch (type) {
    case KernelType::gauss:
      return gauss_prefactor(width, dimension);
    case KernelType::lucy:
      return lucy_prefactor(width, dimension);
    case KernelType::heaviside:
      return 1.0 / std::pow(width, dimension);
  }
  return 0.0;
}

// Antiderivative in v of the Lucy polynomial at rho = sqrt(t^2 + v^2) / c.
double lucy_antiderivative(double v, double t, double c) {
  const double t2 = t * t, v2 = v * v;
  const double root = std::sqrt(t2 + v2);
  double cubic = v * (2.0 * v2 + 5.0 * t2) * root / 8.0;  // integral of (t^2 + v^2)^(3/2)
  if (t > 0.0) cubic += 3.0 * t2 * t2 / 8.0 * std::asinh(v / t);
  const double c2 = c * c;
  return v - 6.0 * (t2 * v + v2 * v / 3.0) / c2 + 8.0 * cubic / (c2 * c) -
         3.0 * (t2 * t2 * v + 2.0 * t2 * v2 * v / 3.0 + v2 * v2 * v / 5.0) / (c2 * c2);
}

// erf on the range the clipped Gaussian line integral needs (|x| <= 3/sqrt(2)), by cubic Hermite
// interpolation of a table of erf and its derivative 2/sqrt(pi) exp(-x^2): error below 1e-14,
// a few times faster than std::erf in the contact-stress loop.
class ErfTable {
 public:
  ErfTable() {
    for (int k = 0; k <= n; ++k) {
      const double x = k * h;
      value_[k] = std::erf(x);
      slope_[k] = h * 2.0 / std::sqrt(pi) * std::exp(-x * x);
    }
  }
  double operator()(double x) const {
    const double ax = std::abs(x);
    if (ax >= range) return std::erf(x);
    const double u = ax / h;
    const int k = static_cast<int>(u);
    const double t = u - k, t2 = t * t, t3 = t2 * t;
    const double y = (2 * t3 - 3 * t2 + 1) * value_[k] + (t3 - 2 * t2 + t) * slope_[k] +
                     (-2 * t3 + 3 * t2) * value_[k + 1] + (t3 - t2) * slope_[k + 1];
    return x < 0 ? -y : y;
  }

 private:
  static constexpr int n = 4096;
  static constexpr double range = 2.2;
  static constexpr double h = range / n;
  std::array<double, n + 1> value_{}, slope_{};
};

const ErfTable& erf_table() {
  static const ErfTable table;
  return table;
}

// Below this projected branch length (in widths) psi is the kernel at the branch midpoint: the
// erf difference would lose digits, and the midpoint rule is exact to (length/width)^2 / 24.
constexpr double degenerate_branch = 1e-5;

}  // namespace

KernelType parse_kernel_type(const std::string& name) {
  if (name == "gauss") return KernelType::gauss;
  if (name == "lucy") return KernelType::lucy;
  if (name == "heaviside") return KernelType::heaviside;
  throw InputError("kernel '" + name + "': expected gauss, lucy or heaviside");
}

std::string kernel_name(KernelType type) {
  switch (type) {
    case KernelType::gauss:
      return "gauss";
    case KernelType::lucy:
      return "lucy";
    case KernelType::heaviside:
      return "heaviside";
  }
  return "?";
}

Kernel::Kernel(KernelType type, double width, int dimension)
    : type_(type), width_(width), dimension_(dimension) {
  if (!(width > 0.0) || !std::isfinite(width))
    throw InputError("kernel width: expected a positive length in m");
  if (dimension < 1 || dimension > 3) throw InputError("kernel dimension: expected 1, 2 or 3");
  prefactor_ = prefactor_for(type, width, dimension);
  reach_ = type == KernelType::gauss ? 3.0 * width : type == KernelType::lucy ? width : 0.5 * width;
  inv_s_ = 1.0 / (std::sqrt(2.0) * width);
  inv_two_w2_ = 1.0 / (2.0 * width * width);
}

double Kernel::equivalent_gauss_width() const {
  switch (type_) {
    case KernelType::gauss:
      return width_;
    case KernelType::lucy: {
      const double per_width[] = {3.24, 3.35, 2.0 * std::sqrt(3.0)};  // c / w, section 2.1
      return width_ / per_width[dimension_ - 1];
    }
    case KernelType::heaviside:
      return width_ / std::sqrt(12.0);
  }
  return width_;
}

double Kernel::value(const Eigen::Vector3d& r) const {
  switch (type_) {
    case KernelType::gauss: {
      const double r2 = squared_norm(r);
      return r2 <= reach_ * reach_ ? prefactor_ * std::exp(-r2 / (2.0 * width_ * width_)) : 0.0;
    }
    case KernelType::lucy: {
      const double rho = std::sqrt(squared_norm(r)) / width_;
      return rho < 1.0 ? prefactor_ * (1.0 + 3.0 * rho) * std::pow(1.0 - rho, 3) : 0.0;
    }
    case KernelType::heaviside:
      // Half-open box, so that a particle on a bin face belongs to exactly one bin.
      for (int k = 0; k < dimension_; ++k)
        if (!(r[k] >= -reach_ && r[k] < reach_)) return 0.0;
      return prefactor_;
  }
  return 0.0;
}

LineSegment Kernel::prepare(const Eigen::Vector3d& segment) const {
  LineSegment line;
  line.segment = segment;
  for (int k = dimension_; k < 3; ++k) line.segment[k] = 0.0;
  line.length = std::sqrt(squared_norm(line.segment));
  line.degenerate = line.length < degenerate_branch * width_;
  if (!line.degenerate) {
    line.unit = line.segment / line.length;
    line.scale = prefactor_ * std::sqrt(pi / 2.0) * width_ / line.length;
  }
  return line;
}

double Kernel::line_integral(const Eigen::Vector3d& r, const LineSegment& line) const {
  if (line.degenerate) return value(r - 0.5 * line.segment);
  switch (type_) {
    case KernelType::gauss:
      return gauss_line(r, line);
    case KernelType::lucy:
      return lucy_line(r, line);
    case KernelType::heaviside:
      return heaviside_line(r, line.segment);
  }
  return 0.0;
}

// Along the line, |r - s segment|^2 = t^2 + (v)^2 with v = s * length - a; the cut-off sphere
// clips v to |v| <= sqrt(reach^2 - t^2), so the truncated kernel is integrated exactly.
double Kernel::gauss_line(const Eigen::Vector3d& r, const LineSegment& line) const {
  const double a = dot(r, line.unit), length = line.length;
  const double t2 = std::max(0.0, squared_norm(r) - a * a);
  const double chord2 = reach_ * reach_ - t2;
  if (chord2 <= 0.0) return 0.0;
  // The chord clips an end only when that end lies outside the cut-off sphere: compare squares
  // first, so that the square root is taken only when it is needed.
  const double b = length - a;
  if (b <= -reach_ || a <= -reach_) return 0.0;  // the line ends before the sphere on one side
  double v0 = -a, v1 = b;
  if (a > 0.0 && a * a > chord2) v0 = -std::sqrt(chord2);
  if (b > 0.0 && b * b > chord2) v1 = std::sqrt(chord2);
  if (v1 <= v0) return 0.0;
  const ErfTable& erf = erf_table();
  return line.scale * std::exp(-t2 * inv_two_w2_) * (erf(v1 * inv_s_) - erf(v0 * inv_s_));
}

double Kernel::lucy_line(const Eigen::Vector3d& r, const LineSegment& line) const {
  const double a = dot(r, line.unit), length = line.length;
  const double t2 = std::max(0.0, squared_norm(r) - a * a);
  const double chord2 = width_ * width_ - t2;
  if (chord2 <= 0.0) return 0.0;
  const double half_chord = std::sqrt(chord2);
  const double v0 = std::max(-a, -half_chord), v1 = std::min(length - a, half_chord);
  if (v1 <= v0) return 0.0;
  const double t = std::sqrt(t2);
  return prefactor_ * (lucy_antiderivative(v1, t, width_) - lucy_antiderivative(v0, t, width_)) / length;
}

// The share of s in [0, 1] for which r - s segment lies inside the box, axis by axis.
double Kernel::heaviside_line(const Eigen::Vector3d& r, const Eigen::Vector3d& segment) const {
  double lo = 0.0, hi = 1.0;
  for (int k = 0; k < dimension_; ++k) {
    if (segment[k] == 0.0) {
      if (!(r[k] >= -reach_ && r[k] < reach_)) return 0.0;
      continue;
    }
    const double s0 = (r[k] - reach_) / segment[k], s1 = (r[k] + reach_) / segment[k];
    lo = std::max(lo, std::min(s0, s1));
    hi = std::min(hi, std::max(s0, s1));
  }
  return hi > lo ? prefactor_ * (hi - lo) : 0.0;
}

}  // namespace grainbridge::coarse_grain
