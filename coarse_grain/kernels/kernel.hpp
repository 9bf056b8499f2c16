#pragma once
// Coarse-graining kernels phi of width w in D resolved dimensions (docs/coarse-graining.md, "Kernels"),
// normalised to integral 1 over their support, and the kernel averaged along a branch line. Arguments are
// vectors in resolved coordinates: only the first D components are read.
#include <Eigen/Core>
#include <string>

namespace grainbridge::coarse_grain {

enum class KernelType { gauss, lucy, heaviside };

KernelType parse_kernel_type(const std::string& name);  // "gauss" | "lucy" | "heaviside"
std::string kernel_name(KernelType type);

// A branch line prepared once for many CG points: its resolved direction and length.
struct LineSegment {
  Eigen::Vector3d segment = Eigen::Vector3d::Zero();
  Eigen::Vector3d unit = Eigen::Vector3d::Zero();
  double length = 0.0;
  bool degenerate = true;  // no resolved extent: psi is phi at the midpoint
  double scale = 0.0;      // Gauss: prefactor * sqrt(pi / 2) * w / length, hoisted per line
};

class Kernel {
 public:
  // width: Gaussian standard deviation w (cut off at 3w), Lucy support c, Heaviside box side.
  Kernel(KernelType type, double width, int dimension);

  KernelType type() const { return type_; }
  double width() const { return width_; }
  int dimension() const { return dimension_; }
  double prefactor() const { return prefactor_; }
  // Half-extent of the support along each resolved axis.
  double reach() const { return reach_; }
  // Standard deviation along one resolved axis, to compare kernels of different shape.
  double equivalent_gauss_width() const;

  double value(const Eigen::Vector3d& r) const;
  // psi = integral_0^1 phi(r - s * segment) ds: the kernel averaged along the line from the
  // origin of r to `segment` (r is the CG point relative to the line start).
  double line_integral(const Eigen::Vector3d& r, const Eigen::Vector3d& segment) const {
    return line_integral(r, prepare(segment));
  }
  LineSegment prepare(const Eigen::Vector3d& segment) const;
  double line_integral(const Eigen::Vector3d& r, const LineSegment& line) const;

 private:
  double dot(const Eigen::Vector3d& a, const Eigen::Vector3d& b) const {
    double sum = 0.0;
    for (int k = 0; k < dimension_; ++k) sum += a[k] * b[k];
    return sum;
  }
  double squared_norm(const Eigen::Vector3d& v) const { return dot(v, v); }
  double gauss_line(const Eigen::Vector3d& r, const LineSegment& line) const;
  double lucy_line(const Eigen::Vector3d& r, const LineSegment& line) const;
  double heaviside_line(const Eigen::Vector3d& r, const Eigen::Vector3d& segment) const;

  KernelType type_;
  double width_;
  int dimension_;
  double prefactor_;
  double reach_;
  double inv_s_ = 0.0;       // 1 / (sqrt(2) w)
  double inv_two_w2_ = 0.0;  // 1 / (2 w^2)
};

}  // namespace grainbridge::coarse_grain
