#include <gtest/gtest.h>

#include <cmath>
#include <numeric>

#include "cg_frames.hpp"

namespace cg = grainbridge::coarse_grain;
using namespace cg::testing;
using grainbridge::Frame;
using grainbridge::Vec3;
namespace wall_id = grainbridge::wall_id;

namespace {

constexpr double d = 1e-3;
constexpr double rho_p = 2500.0;
constexpr double g = 9.81;

// A static column: a simple cubic stack of touching spheres on a floor at y = 0, with the exact
// contact forces of force balance (each sphere carries the weight of those above it).
struct Column {
  Frame frame;
  double weight = 0.0;  // N
};

Column static_column(int nx, int ny, int nz) {
  Column c;
  Frame& f = c.frame;
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i)
        add_particle(f, Vec3((i + 0.5) * d, (j + 0.5) * d, (k + 0.5) * d), d / 2, rho_p);
  const double mg = f.mass[0] * g;
  const auto id = [&](int i, int j, int k) { return static_cast<std::int64_t>((k * ny + j) * nx + i); };
  for (int k = 0; k < nz; ++k)
    for (int i = 0; i < nx; ++i) {
      add_contact(f, id(i, 0, k), wall_id::first_plane, Vec3(0, d / 2, 0), Vec3(0, ny * mg, 0));
      for (int j = 1; j < ny; ++j)
        add_contact(f, id(i, j, k), id(i, j - 1, k), Vec3(0, d, 0), Vec3(0, (ny - j) * mg, 0));
    }
  c.weight = nx * ny * nz * mg;
  return c;
}

cg::Fields coarse_grain(const Frame& f, const cg::CoarseGrainConfig& config) {
  cg::CoarseGrainer grainer(config);
  grainer.add(f);
  return grainer.finish();
}

void expect_column_balance(cg::KernelType kernel, double spacing_d) {
  const int nx = 24, ny = 16, nz = 3;
  const Column column = static_column(nx, ny, nz);
  cg::CoarseGrainSettings s;
  s.kernel = kernel;
  s.spacing_d = spacing_d;
  s.depth = nz * d;
  s.fields = {"density", "stress_contact", "boundary_force", "boundary_force_planes"};
  const auto fields = coarse_grain(column.frame, config_for(column.frame, s));
  const cg::Grid& grid = fields.grid;
  const double h = grid.spacing.y();
  const double bottom_stress = column.weight / (nx * d * nz * d);  // weight per floor area
  const double reach = cg::Kernel(kernel, config_for(column.frame, s).width, 2).reach();
  int interior = 0;
  for (int i = 0; i < grid.n[0]; ++i) {
    const double x = grid.point(i, 0).x();
    if (x < 8 * d || x > (nx - 8) * d) continue;  // away from the open sides of the finite stack
    // d sigma_yy / dy = -rho g + t_y, integrated down from above the column (trapezoid rule).
    double integral = 0.0, previous = 0.0;
    for (int j = grid.n[1] - 1; j >= 0; --j) {
      const std::size_t p = grid.index(i, j);
      const double integrand = fields.at("density").at(p) * g - fields.at("boundary_force").at(p, 1);
      if (j < grid.n[1] - 1) integral += 0.5 * h * (integrand + previous);
      previous = integrand;
      const double sigma_yy = fields.at("stress_contact").at(p, 4);
      EXPECT_NEAR(sigma_yy, integral, 0.01 * bottom_stress) << "x " << x << " y " << grid.point(i, j).y();
      const double y = grid.point(i, j).y();
      if (y > 0.0 && y < ny * d - reach) {
        EXPECT_NEAR(sigma_yy / integral, 1.0, 0.01) << "y " << y;
        ++interior;
      }
    }
  }
  EXPECT_GT(interior, 500);
  EXPECT_NEAR(grid_integral(fields, "boundary_force", 1) / column.weight, 1.0, 1e-3);
  EXPECT_NEAR(grid_integral(fields, "boundary_force_planes", 1) / column.weight, 1.0, 1e-3);
}

}  // namespace

// CG-3: sigma_yy(y) = integral_y^top (rho g - t_y) dy' at every depth, down to and below the floor
// where the wall contacts enter along their half branch, and the floor force density integrates
// to the weight.
TEST(ContactStress, StaticColumnCarriesItsWeightDownToTheFloorWithGauss) {
  expect_column_balance(cg::KernelType::gauss, 0.125);
}

TEST(ContactStress, StaticColumnCarriesItsWeightDownToTheFloorWithLucy) {
  expect_column_balance(cg::KernelType::lucy, 0.1);
}

TEST(ContactStress, ColumnStressIsUniaxialSoTheStressRatioIsOne) {
  const Column column = static_column(20, 10, 2);
  cg::CoarseGrainSettings s;
  s.depth = 2 * d;
  s.surface_tension = 0.073;
  s.fields = {"stress", "pressure", "shear_stress", "stress_ratio", "reduced_pressure"};
  const auto fields = coarse_grain(column.frame, config_for(column.frame, s));
  const double F0 = 2 * std::numbers::pi * 0.073 * d / 2;
  int checked = 0;
  for (std::size_t p = 0; p < fields.grid.size(); ++p) {
    const double syy = fields.at("stress").at(p, 4);
    if (syy < 1e-3) continue;
    // sigma_xx = sigma_xy = 0: P = tau = sigma_yy / 2.
    EXPECT_NEAR(fields.at("pressure").at(p), syy / 2, 1e-12 * syy);
    EXPECT_NEAR(fields.at("stress_ratio").at(p), 1.0, 1e-12);
    EXPECT_NEAR(fields.at("reduced_pressure").at(p), syy / 2 * d * d / F0, 1e-12 * syy * d * d / F0);
    ++checked;
  }
  EXPECT_GT(checked, 50);
}

// At theta_C = 60 deg the force scale F0 = 2 pi gamma r_p cos(theta_C) halves, so the reduced
// pressure doubles; the file records the angle and the F0 it used, for calibration to reuse.
TEST(ContactStress, ReducedPressureTakesTheContactAngleOfTheForceScale) {
  const Column column = static_column(20, 10, 2);
  cg::CoarseGrainSettings s;
  s.depth = 2 * d;
  s.surface_tension = 0.073;
  s.fields = {"pressure", "reduced_pressure"};
  const auto wetting = coarse_grain(column.frame, config_for(column.frame, s));
  s.contact_angle = std::numbers::pi / 3;
  const auto partial = coarse_grain(column.frame, config_for(column.frame, s));
  const double F0 = 2 * std::numbers::pi * 0.073 * d / 2 * 0.5;
  EXPECT_NEAR(partial.parameters.at("capillary_force_scale"), F0, 1e-15);
  EXPECT_DOUBLE_EQ(partial.parameters.at("contact_angle"), std::numbers::pi / 3);
  int checked = 0;
  for (std::size_t p = 0; p < partial.grid.size(); ++p) {
    const double P = partial.at("pressure").at(p);
    if (!(P > 1e-3)) continue;
    EXPECT_NEAR(partial.at("reduced_pressure").at(p), P * d * d / F0, 1e-12 * P * d * d / F0);
    EXPECT_NEAR(partial.at("reduced_pressure").at(p), 2.0 * wetting.at("reduced_pressure").at(p),
                1e-9 * P * d * d / F0);
    ++checked;
  }
  EXPECT_GT(checked, 50);
}

// With bins, the grid integral of the contact stress is the virial sum f (x) branch exactly, the
// capillary part is kept apart, and boundary forces are split by wall.
TEST(ContactStress, BinnedStressIntegratesToTheVirialAndWallsAreSplit) {
  Frame f;
  add_particle(f, Vec3(1e-3, 1e-3, 1e-3), d / 2, rho_p);
  add_particle(f, Vec3(1.6e-3, 1.8e-3, 1.4e-3), d / 2, rho_p);
  const Vec3 branch = f.position[0] - f.position[1];
  const Vec3 fn = -0.3 * branch.normalized(), ft(0.01, 0.02, -0.005), fcap = -0.1 * branch.normalized();
  add_contact(f, 0, 1, branch, fn, ft, fcap);
  add_contact(f, 0, wall_id::drum_mantle, Vec3(0, d / 2, 0), Vec3(0, 0.2, 0));
  add_contact(f, 1, wall_id::lifter, Vec3(d / 2, 0, 0), Vec3(0.1, 0, 0));
  add_contact(f, 0, wall_id::end_plate_front, Vec3(0, 0, d / 2), Vec3(0.01, 0, 0.05));
  add_contact(f, 1, wall_id::end_plate_back, Vec3(0, 0, -d / 2), Vec3(0, 0.02, -0.05));
  cg::CoarseGrainSettings s;
  s.kernel = cg::KernelType::heaviside;
  s.width_d = 0.5;
  s.fields = {"stress_contact",      "stress_capillary",      "boundary_force_mantle", "boundary_force_front",
              "boundary_force_back", "boundary_force_planes", "boundary_force_outside"};
  const auto fields = coarse_grain(f, config_for(f, s));
  Eigen::Matrix3d virial = (fn + ft) * branch.transpose();
  const auto& c = f.contacts;
  for (std::size_t k = 1; k < c.size(); ++k) virial += c.force_normal[k] * c.branch[k].transpose();
  const Eigen::Matrix3d capillary = fcap * branch.transpose();
  for (int a = 0; a < 9; ++a) {
    EXPECT_NEAR(grid_integral(fields, "stress_contact", a), virial(a / 3, a % 3), 1e-15) << a;
    EXPECT_NEAR(grid_integral(fields, "stress_capillary", a), capillary(a / 3, a % 3), 1e-15) << a;
  }
  const auto total = [&](const char* name) {
    return Vec3(grid_integral(fields, name, 0), grid_integral(fields, name, 1),
                grid_integral(fields, name, 2));
  };
  EXPECT_NEAR((total("boundary_force_mantle") - Vec3(0.1, 0.2, 0)).norm(), 0.0, 1e-15);
  EXPECT_NEAR((total("boundary_force_front") - Vec3(0.01, 0, 0.05)).norm(), 0.0, 1e-15);
  EXPECT_NEAR((total("boundary_force_back") - Vec3(0, 0.02, -0.05)).norm(), 0.0, 1e-15);
  EXPECT_EQ(total("boundary_force_planes").norm(), 0.0);
  EXPECT_EQ(total("boundary_force_outside").norm(), 0.0);
}

// A core slab leaves the particles outside it out; their contact forces on selected particles
// enter along the half branch and as boundary force at the contact point.
TEST(ContactStress, ForcesFromOutsideTheSlabBecomeBoundaryTerms) {
  Frame f;
  add_particle(f, Vec3(2e-3, 2e-3, 3.0e-3), d / 2, rho_p);      // inside the slab
  add_particle(f, Vec3(2.1e-3, 2.2e-3, 0.5e-3), d / 2, rho_p);  // near the front plate, outside
  const Vec3 branch = f.position[0] - f.position[1];
  const Vec3 force = 0.4 * branch.normalized();
  add_contact(f, 1, 0, -branch, -force);  // listed from the outside particle: force on it
  cg::CoarseGrainSettings s;
  s.kernel = cg::KernelType::heaviside;
  s.width_d = 0.5;
  s.depth = 6e-3;
  s.slab = "core";  // 2 d < z < T - 2 d
  s.fields = {"density", "stress_contact", "boundary_force_outside"};
  const auto fields = coarse_grain(f, config_for(f, s));
  EXPECT_NEAR(grid_integral(fields, "density"), f.mass[0], 1e-15);
  const Eigen::Matrix3d half = force * (0.5 * branch).transpose();
  for (int a = 0; a < 9; ++a)
    EXPECT_NEAR(grid_integral(fields, "stress_contact", a), half(a / 3, a % 3), 1e-15);
  for (int a = 0; a < 3; ++a)
    EXPECT_NEAR(grid_integral(fields, "boundary_force_outside", a), force[a], 1e-15);
}

// A frame whose contacts were not recorded enters the particle fields but not the contact ones:
// the contact stress (and its block error) over three frames, the middle one unrecorded, is that
// of the two recorded frames alone, and the density that of all three.
TEST(ContactStress, FramesWithoutRecordedContactsLeaveTheContactMeansToTheOthers) {
  const Column column = static_column(12, 8, 2);
  Frame a = column.frame, b = column.frame, c = column.frame;
  for (Vec3& f : c.contacts.force_normal) f *= 2.0;
  for (Vec3& x : b.position) x.y() += 0.3 * d;  // a different density
  b.contacts = grainbridge::FrameContacts{};
  b.contacts_recorded = false;
  cg::CoarseGrainSettings s;
  s.depth = 2 * d;
  s.fields = {"density", "stress_contact"};
  cg::CoarseGrainConfig config = config_for(column.frame, s);
  config.block_frames = 1;
  const cg::Fields all = coarse_grain_frames({a, b, c}, config);
  const cg::Fields recorded = coarse_grain_frames({a, c}, config);
  Frame b_with_contacts = b;
  b_with_contacts.contacts = a.contacts;
  b_with_contacts.contacts_recorded = true;
  const cg::Fields every = coarse_grain_frames({a, b_with_contacts, c}, config);
  EXPECT_EQ(all.at("stress_contact").values, recorded.at("stress_contact").values);
  EXPECT_EQ(all.at("stress_contact_error").values, recorded.at("stress_contact_error").values);
  EXPECT_EQ(all.at("density").values, every.at("density").values);
  EXPECT_NE(all.at("density").values, recorded.at("density").values);
  EXPECT_EQ(all.parameters.at("frames"), 3.0);
  EXPECT_EQ(all.parameters.at("contact_frames"), 2.0);
  EXPECT_EQ(all.parameters.at("blocks"), 3.0);  // one frame per block
  EXPECT_EQ(all.parameters.at("contact_blocks"), 2.0);
}

// The contact point divides the branch in the ratio of the radii, so for unequal grains the share
// of a cut contact that stays in the slab is r_i / (r_i + r_j) of the branch, not a half: a small
// grain inside touching a large one outside keeps f (x) 0.3 branch for radii 0.3 d and 0.7 d,
// whichever of the two the contact is listed from. A split at the midpoint, or with the radii
// exchanged, had passed the equal-radii test above.
TEST(ContactStress, ACutContactBetweenUnequalGrainsKeepsTheInsideGrainsShareOfTheBranch) {
  const double r_in = 0.3 * d, r_out = 0.7 * d;
  const Vec3 x_in(2e-3, 2e-3, 3.0e-3), x_out(2.1e-3, 2.2e-3, 0.5e-3);  // only x_in in the core slab
  const Vec3 force = 0.4 * (x_in - x_out).normalized();                // on the inside grain
  const Eigen::Matrix3d expected = force * (r_in / (r_in + r_out) * (x_in - x_out)).transpose();
  for (const bool listed_from_inside : {true, false}) {
    Frame f;
    add_particle(f, x_in, r_in, rho_p);
    add_particle(f, x_out, r_out, rho_p);
    if (listed_from_inside)
      add_contact(f, 0, 1, x_in - x_out, force);
    else
      add_contact(f, 1, 0, x_out - x_in, -force);
    cg::CoarseGrainSettings s;
    s.kernel = cg::KernelType::heaviside;
    s.width_d = 0.5;
    s.depth = 6e-3;
    s.slab = "core";
    s.fields = {"stress_contact", "boundary_force_outside"};
    const auto fields = coarse_grain(f, config_for(f, s));
    for (int a = 0; a < 9; ++a)
      EXPECT_NEAR(grid_integral(fields, "stress_contact", a), expected(a / 3, a % 3), 1e-15)
          << "component " << a << (listed_from_inside ? ", listed from inside" : ", listed from outside");
    for (int a = 0; a < 3; ++a)
      EXPECT_NEAR(grid_integral(fields, "boundary_force_outside", a), force[a], 1e-15) << a;
  }
}
