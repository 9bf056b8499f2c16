#include <gtest/gtest.h>

#include <algorithm>

#include "coupling/calibration/cell_selection.hpp"

using namespace grainbridge::calibration;

namespace {

SelectionCriteria drum_criteria() {
  SelectionCriteria s;
  s.omega = 1.5708;  // 15 rpm
  s.particle_diameter = 2e-3;
  s.phi_bed = 0.6;
  s.wall_distance = 3 * 1e-3;
  return s;
}

// A cell that passes every criterion of drum_criteria().
CellSample good_cell() {
  CellSample c;
  c.pressure = 100.0;
  c.shear_stress = 45.0;
  c.pressure_error = 1.0;
  c.shear_stress_error = 1.0;
  c.inertial_number = 0.05;
  c.shear_rate = 50.0;
  c.shear_strain_rate = -25.0;  // the sign of eps_s does not matter
  c.solid_fraction = 0.55;
  c.distance_to_surface = 5e-3;
  c.distance_to_interface = 5e-3;
  c.distance_to_wall = 20e-3;
  return c;
}

int rejected(const SelectionReport& r, const std::string& name) {
  auto it = std::find_if(r.rejected_by.begin(), r.rejected_by.end(),
                         [&](const auto& p) { return p.first == name; });
  return it == r.rejected_by.end() ? 0 : it->second;
}

}  // namespace

TEST(CellSelection, CountsEachCriterionOnAHandBuiltGrid) {
  Cells cells(10, good_cell());
  cells[0].shear_strain_rate = 10.0;      // below 10 omega = 15.7 1/s: not flowing (paper)
  cells[1].shear_rate = 30.0;             // below 20 omega = 31.4 1/s
  cells[2].distance_to_surface = 3e-3;    // within 2 d of the free surface
  cells[3].solid_fraction = 0.47;         // below 0.8 phi_bed = 0.48
  cells[4].distance_to_interface = 1e-3;  // within 2 d of the interface
  cells[5].inertial_number = 5e-4;        // creeping
  cells[6].distance_to_wall = 2e-3;       // within 3 w of the mantle
  cells[7].shear_stress_error = 12.0;     // mu error above 10 %
  const auto selection = select_cells(cells, drum_criteria());
  EXPECT_EQ(selection.report.cells, 10);
  EXPECT_EQ(selection.report.selected, 2);
  EXPECT_EQ(selection.cells.size(), 2u);
  for (const char* name : {"flowing_eps_s", "flowing_shear_rate", "surface_distance", "bed_solid_fraction",
                           "interface_distance", "inertial_number", "wall_distance", "mu_error"}) {
    EXPECT_EQ(rejected(selection.report, name), 1) << name;
  }
  ASSERT_EQ(selection.report.warnings.size(), 1u);  // 2 < 50 cells
}

TEST(CellSelection, SkipsCriteriaWhoseInputIsUnknownAndSaysSo) {
  Cells cells(60, good_cell());
  for (auto& c : cells) {
    c.distance_to_wall = unknown;
    c.pressure_error = unknown;
  }
  const auto selection = select_cells(cells, drum_criteria());
  EXPECT_EQ(selection.report.selected, 60);
  EXPECT_TRUE(selection.report.warnings.empty());
  ASSERT_EQ(selection.report.not_applied.size(), 2u);
  EXPECT_EQ(selection.report.not_applied[0], std::make_pair(std::string("wall_distance"), 60));
  EXPECT_EQ(selection.report.not_applied[1], std::make_pair(std::string("mu_error"), 60));
}

TEST(CellSelection, MuErrorAddsTheRelativeErrorsInQuadrature) {
  CellSample c = good_cell();
  c.shear_stress = 30.0;
  c.shear_stress_error = 1.8;  // 6 %
  c.pressure_error = 8.0;      // 8 %
  EXPECT_NEAR(mu_relative_error(c), 0.10, 1e-12);
}
