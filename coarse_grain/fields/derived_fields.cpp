#include "coarse_grain/fields/derived_fields.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <numbers>
#include <set>
#include <sstream>

#include "common/error.hpp"

namespace grainbridge::coarse_grain {

namespace {

using Matrix3 = Eigen::Matrix3d;
constexpr double nan = std::numeric_limits<double>::quiet_NaN();

struct FieldSpec {
  std::string name;
  unsigned sums = 0;
  std::vector<std::string> depends;
};

const std::vector<FieldSpec>& catalogue() {
  static const std::vector<FieldSpec> specs = {
      {"density", need::mass, {}},
      {"solid_fraction", need::volume, {}},
      {"velocity", need::mass | need::momentum, {"density"}},
      {"stress_kinetic", need::momentum_flux, {"velocity", "density"}},
      {"stress_contact", need::contact, {}},
      {"stress_capillary", need::capillary, {}},
      {"stress", 0, {"stress_kinetic", "stress_contact"}},
      {"strain_rate", 0, {"velocity"}},
      {"shear_rate", 0, {"strain_rate"}},
      {"shear_strain_rate_paper", 0, {"strain_rate"}},
      {"pressure", 0, {"stress"}},
      {"shear_stress", 0, {"stress", "pressure"}},
      {"stress_ratio", 0, {"pressure", "shear_stress"}},
      {"inertial_number", 0, {"shear_rate", "pressure"}},
      {"reduced_pressure", 0, {"pressure"}},
      {"granular_temperature", 0, {"stress_kinetic", "density"}},
      {"boundary_force", need::boundary, {}},
      {"boundary_force_mantle", need::boundary, {}},
      {"boundary_force_front", need::boundary, {}},
      {"boundary_force_back", need::boundary, {}},
      {"boundary_force_planes", need::boundary, {}},
      {"boundary_force_outside", need::boundary, {}},
  };
  return specs;
}

const FieldSpec& spec(const std::string& name) {
  for (const auto& s : catalogue())
    if (s.name == name) return s;
  std::string known;
  for (const auto& s : catalogue()) known += (known.empty() ? "" : ", ") + s.name;
  throw InputError("field '" + name + "': expected one of " + known);
}

std::set<std::string> closure(const std::vector<std::string>& names) {
  std::set<std::string> all;
  std::function<void(const std::string&)> visit = [&](const std::string& n) {
    if (!all.insert(n).second) return;
    for (const auto& d : spec(n).depends) visit(d);
  };
  for (const auto& n : names) visit(n);
  return all;
}

FieldArray make(std::size_t points, int components) {
  return {components, std::vector<double>(points * components, 0.0)};
}

Matrix3 tensor_at(const FieldArray& f, std::size_t g) {
  return Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(&f.values[9 * g]);
}
void set_tensor(FieldArray& f, std::size_t g, const Matrix3& t) {
  Eigen::Map<Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(&f.values[9 * g]) = t;
}
Vec3 vector_at(const FieldArray& f, std::size_t g) {
  return Vec3(f.values[3 * g], f.values[3 * g + 1], f.values[3 * g + 2]);
}

// Pressure and shear stress in the plane of the stress: (x, y) unless all three axes are resolved.
int stress_plane(const Coordinates& c) { return c.kind() == CoordinateKind::xyz ? 3 : 2; }

double mean_normal(const Matrix3& s, int plane) { return s.trace() - (plane == 2 ? s(2, 2) : 0.0); }

// sqrt(1/2 s':s') of the symmetric part, deviator taken in the stress plane.
double deviatoric_magnitude(const Matrix3& t, int plane) {
  const Matrix3 s = 0.5 * (t + t.transpose());
  if (plane == 2) return std::hypot(0.5 * (s(0, 0) - s(1, 1)), s(0, 1));
  const Matrix3 dev = s - s.trace() / 3.0 * Matrix3::Identity();
  return std::sqrt(0.5 * dev.squaredNorm());
}

// dV/du along grid axis `axis` at (i, j, k): central differences, one-sided at the grid edges.
Vec3 axis_derivative(const FieldArray& velocity, const Grid& grid, int axis, std::array<int, 3> at) {
  const int n = grid.n[axis];
  if (n < 2) return Vec3::Zero();
  std::array<int, 3> lo = at, hi = at;
  lo[axis] = std::max(0, at[axis] - 1);
  hi[axis] = std::min(n - 1, at[axis] + 1);
  const Vec3 v_lo = vector_at(velocity, grid.index(lo[0], lo[1], lo[2]));
  const Vec3 v_hi = vector_at(velocity, grid.index(hi[0], hi[1], hi[2]));
  return (v_hi - v_lo) / ((hi[axis] - lo[axis]) * grid.spacing[axis]);
}

class Derivation {
 public:
  Derivation(const Sums& mean, const DerivationContext& context) : sums_(mean), c_(context) {
    points_ = c_.grid.size();
    measure_ = c_.coordinates.averaged_measure();
    plane_ = stress_plane(c_.coordinates);
  }

  void compute(const std::string& name) { out_[name] = field(name); }
  std::map<std::string, FieldArray>& results() { return out_; }

 private:
  FieldArray field(const std::string& name) {
    if (name == "density") return scaled(sums_.mass, 1);
    if (name == "solid_fraction") return scaled(sums_.volume, 1);
    if (name == "velocity") return velocity();
    if (name == "stress_kinetic") return kinetic_stress();
    if (name == "stress_contact") return scaled(sums_.contact, 9);
    if (name == "stress_capillary") return scaled(sums_.capillary, 9);
    if (name == "stress") return sum_of(out_.at("stress_kinetic"), out_.at("stress_contact"));
    if (name == "strain_rate") return strain_rate();
    if (name == "shear_rate")
      return per_point(
          1, [&](std::size_t g) { return shear_rate_of(&out_.at("strain_rate").values[9 * g], plane_); });
    if (name == "shear_strain_rate_paper") return paper_shear_rate();
    if (name == "pressure")
      return per_point(
          1, [&](std::size_t g) { return mean_normal(tensor_at(out_.at("stress"), g), plane_) / plane_; });
    if (name == "shear_stress")
      return per_point(
          1, [&](std::size_t g) { return deviatoric_magnitude(tensor_at(out_.at("stress"), g), plane_); });
    if (name == "stress_ratio")
      return per_point(1, [&](std::size_t g) {
        return positive_ratio(out_.at("shear_stress").at(g), out_.at("pressure").at(g));
      });
    if (name == "inertial_number") return inertial_number();
    if (name == "reduced_pressure") return reduced_pressure();
    if (name == "granular_temperature") return granular_temperature();
    if (name == "boundary_force") return total_boundary_force();
    for (int b = 0; b < boundary_count; ++b)
      if (name == boundary_names[b]) return scaled(sums_.boundary[b], 3);
    throw InputError("field '" + name + "': no rule computes it");
  }

  static constexpr const char* boundary_names[boundary_count] = {
      "boundary_force_mantle", "boundary_force_front", "boundary_force_back", "boundary_force_planes",
      "boundary_force_outside"};

  template <class F>
  FieldArray per_point(int components, F&& value) {
    FieldArray f = make(points_, components);
    for (std::size_t g = 0; g < points_; ++g) f.values[g] = value(g);
    return f;
  }

  FieldArray scaled(const std::vector<double>& sum, int components) {
    FieldArray f = make(points_, components);
    for (std::size_t k = 0; k < f.values.size(); ++k) f.values[k] = sum[k] / measure_;
    return f;
  }

  static FieldArray sum_of(const FieldArray& a, const FieldArray& b) {
    FieldArray f = a;
    for (std::size_t k = 0; k < f.values.size(); ++k) f.values[k] += b.values[k];
    return f;
  }

  static double positive_ratio(double num, double den) { return den > 0.0 ? num / den : nan; }

  FieldArray velocity() {
    FieldArray f = make(points_, 3);
    const FieldArray& rho = out_.at("density");
    for (std::size_t g = 0; g < points_; ++g)
      for (int a = 0; a < 3; ++a)
        f.values[3 * g + a] = rho.at(g) > 0.0 ? sums_.momentum[3 * g + a] / measure_ / rho.at(g) : nan;
    return f;
  }

  // sigma_k = <sum m v v phi> - rho V V; zero where no particle reaches.
  FieldArray kinetic_stress() {
    FieldArray f = scaled(sums_.momentum_flux, 9);
    const FieldArray& rho = out_.at("density");
    const FieldArray& v = out_.at("velocity");
    for (std::size_t g = 0; g < points_; ++g) {
      if (!(rho.at(g) > 0.0)) continue;
      const Vec3 V = vector_at(v, g);
      set_tensor(f, g, tensor_at(f, g) - rho.at(g) * V * V.transpose());
    }
    return f;
  }

  // D = (L + L^T) / 2 with L_ab = dV_a/dx_b from the resolved axes.
  FieldArray strain_rate() {
    FieldArray f = make(points_, 9);
    const FieldArray& v = out_.at("velocity");
    const int dim = c_.coordinates.dimension();
    for (int k = 0; k < c_.grid.n[2]; ++k)
      for (int j = 0; j < c_.grid.n[1]; ++j)
        for (int i = 0; i < c_.grid.n[0]; ++i) {
          Matrix3 L = Matrix3::Zero();
          for (int axis = 0; axis < dim; ++axis)
            L += axis_derivative(v, c_.grid, axis, {i, j, k}) *
                 c_.coordinates.axis_direction(axis).transpose();
          set_tensor(f, c_.grid.index(i, j, k), 0.5 * (L + L.transpose()));
        }
    return f;
  }

  // The paper's shear strain rate 1/2 (dVx/dy + dVy/dx), i.e. D_xy.
  FieldArray paper_shear_rate() {
    return per_point(1, [&](std::size_t g) { return tensor_at(out_.at("strain_rate"), g)(0, 1); });
  }

  FieldArray inertial_number() {
    const double d = c_.mean_diameter, rho_p = c_.particle_density;
    return per_point(1, [&](std::size_t g) {
      const double P = out_.at("pressure").at(g);
      return P > 0.0 ? out_.at("shear_rate").at(g) * d / std::sqrt(P / rho_p) : nan;
    });
  }

  FieldArray reduced_pressure() {
    require_capillary_scale(c_.surface_tension);
    const double scale = c_.mean_diameter * c_.mean_diameter /
                         capillary_force_scale(*c_.surface_tension, c_.mean_diameter, c_.contact_angle);
    return per_point(1, [&](std::size_t g) { return out_.at("pressure").at(g) * scale; });
  }

  // T = tr(sigma_k) / (3 rho): the mean velocity fluctuation squared per direction.
  FieldArray granular_temperature() {
    return per_point(1, [&](std::size_t g) {
      const double rho = out_.at("density").at(g);
      return rho > 0.0 ? tensor_at(out_.at("stress_kinetic"), g).trace() / (3.0 * rho) : nan;
    });
  }

  FieldArray total_boundary_force() {
    FieldArray f = make(points_, 3);
    for (const auto& b : sums_.boundary)
      for (std::size_t k = 0; k < f.values.size(); ++k) f.values[k] += b[k] / measure_;
    return f;
  }

  const Sums& sums_;
  const DerivationContext& c_;
  std::size_t points_;
  double measure_;
  int plane_;
  std::map<std::string, FieldArray> out_;
};

}  // namespace

const std::vector<std::string>& field_names() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> n;
    for (const auto& s : catalogue()) n.push_back(s.name);
    return n;
  }();
  return names;
}

void check_field_names(const std::vector<std::string>& names) {
  for (const auto& n : names) spec(n);
}

unsigned sums_needed(const std::vector<std::string>& names) {
  unsigned needs = 0;
  for (const auto& n : closure(names)) needs |= spec(n).sums;
  return needs;
}

bool needs_contacts(const std::string& name) {
  return sums_needed({name}) & (need::contact | need::capillary | need::boundary);
}

bool needs_capillary(const std::string& name) { return sums_needed({name}) & need::capillary; }

bool has_capillary_scale(const std::optional<double>& surface_tension) {
  return surface_tension && *surface_tension > 0.0;
}

void require_capillary_scale(const std::optional<double>& surface_tension) {
  if (!surface_tension)
    throw InputError("field 'reduced_pressure': needs the surface tension (--surface-tension)");
  if (!has_capillary_scale(surface_tension))
    throw InputError("field 'reduced_pressure': needs a surface tension above 0, and the fields' is 0 (dry)");
}

void check_recorded_surface_tension(const std::string& file, const std::optional<double>& recorded,
                                    double given, const std::string& given_by) {
  if (!recorded || std::abs(*recorded - given) <= 1e-6 * std::max(std::abs(*recorded), std::abs(given)))
    return;
  std::ostringstream what;
  what << file << ": coarse-grained with surface tension " << *recorded << " N/m, " << given_by << " gives "
       << given << " N/m; expected the fields' own value";
  throw InputError(what.str());
}

double shear_rate_of(const double* strain_rate, int plane) {
  return 2.0 * deviatoric_magnitude(
                   Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(strain_rate), plane);
}

std::map<std::string, FieldArray> derive_fields(const Sums& mean, const DerivationContext& context,
                                                const std::vector<std::string>& wanted) {
  const std::set<std::string> all = closure(wanted);
  Derivation derivation(mean, context);
  for (const auto& s : catalogue())
    if (all.count(s.name)) derivation.compute(s.name);
  std::map<std::string, FieldArray> out;
  for (const auto& n : wanted) out[n] = std::move(derivation.results().at(n));
  return out;
}

}  // namespace grainbridge::coarse_grain
