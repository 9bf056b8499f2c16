#pragma once
// What calibration needs from one coarse-grained cell of a time-averaged steady state
// (docs/calibration.md, "Input: FIELDS.h5"). Stresses are compression-positive; an unknown distance is NaN
// and the selection criterion that needs it is then skipped (and reported as such).
#include <limits>
#include <vector>

namespace grainbridge::calibration {

inline constexpr double unknown = std::numeric_limits<double>::quiet_NaN();

// In-plane (x, y) components of a symmetric stress, compression-positive.
struct PlaneStress {
  double xx = 0.0, yy = 0.0, xy = 0.0;
  double pressure() const { return 0.5 * (xx + yy); }
};

struct CellSample {
  double x = 0.0, y = 0.0;
  double pressure = 0.0;           // P (Pa)
  double shear_stress = 0.0;       // tau (Pa)
  double inertial_number = 0.0;    // I
  double shear_rate = 0.0;         // gamma_dot = sqrt(2 D':D') (1/s)
  double shear_strain_rate = 0.0;  // eps_s (1/s) in the frame of the fields reading, signed in the lab frame
  double solid_fraction = 0.0;
  double pressure_error = unknown;  // block-averaging standard errors
  double shear_stress_error = unknown;
  PlaneStress stress;     // total, gives the shear direction for the projection
  PlaneStress capillary;  // capillary part sigma^cap
  bool has_capillary = false;
  double distance_to_surface = unknown;               // m
  double distance_to_interface = unknown;             // m
  double distance_to_wall = unknown;                  // m, drum mantle and bulges
  double velocity_x = unknown, velocity_y = unknown;  // m/s, mass-weighted
  double boundary_force_x = unknown,
         boundary_force_y = unknown;  // N/m^3, wall contacts (the end plates away from the mantle)
  bool flowing = false;               // |eps_s| above the interface threshold, in the dense region
  double mu() const { return shear_stress / pressure; }
  double reduced_pressure(double stress_scale) const { return pressure / stress_scale; }  // P* = P / sigma*
};

using Cells = std::vector<CellSample>;

}  // namespace grainbridge::calibration
