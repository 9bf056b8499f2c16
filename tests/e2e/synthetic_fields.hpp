#pragma once
// A synthetic FIELDS.h5 for calibration tests (layout of docs/coarse-graining.md, "FIELDS.h5 layout"): a 40 x
// 40 grid of 2 mm cells, empty above y = 20 mm, flowing between 0 and 20 mm, a bed below; the flowing cells
// obey tau = mu(I) P + c exactly with the paper's mu(I).
#include <cmath>
#include <filesystem>
#include <vector>

#include "common/hdf5.hpp"
#include "coupling/calibration/mu_i_fit.hpp"

namespace synthetic {

namespace fs = std::filesystem;
using grainbridge::calibration::MuI;
namespace h5 = grainbridge::h5;

inline const MuI paper_law{0.38, 0.64, 0.279};
inline constexpr int n = 40;               // 40 x 40 cells of 2 mm, centres at -39 mm ... 39 mm
inline constexpr double d = 1.9e-3;        // so that the 2 d distances fall between cell centres
inline constexpr double surface_y = 0.02;  // empty above
// Rows 0 < y < 20 mm flow, rows below are the bed. With d = 1.9 mm the rows 3 ... 17 mm are
// more than 2 d from both the surface (first empty centre 21 mm) and the interface (first bed
// centre -1 mm): 8 rows of 40 cells.
inline constexpr int expected_cells = 8 * n;

inline double centre(int k) { return -0.039 + 0.002 * k; }

struct Layout {
  double cohesion = 0.0;            // Pa, built in through the capillary stress
  double capillary_pressure = 0.0;  // Pa, tensile < 0
  bool with_inertial_number = true;
  bool flowing = true;  // false: a resting pile, nothing passes the selection
};

// A synthetic FIELDS.h5 whose flowing cells obey tau = mu(I) P + c exactly, the contact stress
// following the dry law and the capillary stress carrying c (effective stress, Badetti 2018).
inline fs::path write_fields(const fs::path& path, const Layout& layout) {
  std::vector<double> p(n * n), tau(n * n), inertial(n * n), eps(n * n), phi(n * n), p_err(n * n),
      tau_err(n * n);
  std::vector<double> stress(9 * n * n, 0.0), cap(9 * n * n, 0.0);
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const int k = j * n + i;
      const double y = centre(j);
      const double I = std::exp(std::log(0.01) + (std::log(2.0) - std::log(0.01)) * i / (n - 1));
      const bool dense = y < surface_y;
      const double p_cont = 1000.0 + 50.0 * j;
      const double mu = paper_law(I);
      const double p_cap = layout.capillary_pressure;
      const double tau_cap = layout.cohesion + mu * p_cap;
      cap[9 * k + 0] = p_cap + tau_cap;
      cap[9 * k + 4] = p_cap - tau_cap;
      stress[9 * k + 0] = p_cont + mu * p_cont + cap[9 * k + 0];
      stress[9 * k + 4] = p_cont - mu * p_cont + cap[9 * k + 4];
      p[k] = dense ? p_cont + p_cap : std::nan("");
      tau[k] = dense ? mu * p_cont + tau_cap : std::nan("");
      inertial[k] = dense ? I : std::nan("");
      eps[k] = layout.flowing && dense && y > 0.0 ? 100.0 : 0.0;
      phi[k] = !dense ? 0.0 : (y > 0.0 ? 0.55 : 0.60);
      p_err[k] = 0.005 * std::abs(p[k]);
      tau_err[k] = 0.01 * std::abs(tau[k]);
    }
  const auto file = h5::File::create(path);
  const auto root = file.create_group("fields");
  std::vector<double> axis(n);
  for (int k = 0; k < n; ++k) axis[k] = centre(k);
  root.write("grid/x", axis);
  root.write("grid/y", axis);
  root.set_attribute("mean_diameter", d);
  root.set_attribute("particle_density", 2460.0);
  root.set_attribute("width", 1.0e-3);
  const h5::Dims scalar{n, n}, tensor{n, n, 3, 3};
  root.write("pressure", p.data(), scalar);
  root.write("shear_stress", tau.data(), scalar);
  if (layout.with_inertial_number) root.write("inertial_number", inertial.data(), scalar);
  root.write("shear_strain_rate_paper", eps.data(), scalar);  // simple shear along x: gamma_dot = 2 eps_s
  std::vector<double> gamma_dot(eps);
  for (double& g : gamma_dot) g *= 2.0;
  root.write("shear_rate", gamma_dot.data(), scalar);
  root.write("solid_fraction", phi.data(), scalar);
  root.write("pressure_error", p_err.data(), scalar);
  root.write("shear_stress_error", tau_err.data(), scalar);
  root.write("stress", stress.data(), tensor);
  root.write("stress_capillary", cap.data(), tensor);
  return path;
}

}  // namespace synthetic
