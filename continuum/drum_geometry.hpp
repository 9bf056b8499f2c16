#pragma once
// Flat-surface geometry and rigid-bed kinematics of a partly filled drum (docs/continuum.md, "What is
// solved"). s runs along the free-surface chord from the upper end (s = -L) to the toe (s = +L); h is the
// layer thickness normal to the chord.
namespace grainbridge::continuum {

struct DrumGeometry {
  double radius = 0.0;
  double fill_fraction = 0.0;
  double chord_angle = 0.0;    // alpha, f = (alpha - sin alpha) / (2 pi)
  double centre_offset = 0.0;  // a = R cos(alpha/2), signed: > 0 when the centre is above the bed
  double half_length = 0.0;    // L = R sin(alpha/2)

  // InputError for f outside (0, 1/2]: above one half the layer equation has a critical point.
  static DrumGeometry from_fill(double radius, double fill_fraction);
};

// Volume fluxes per unit drum depth (m^2/s) of the rigidly rotating bed, omega in rad/s.
struct BedKinematics {
  DrumGeometry geometry;
  double omega = 0.0;
  double phi_layer = 0.55;
  double phi_bed = 0.60;

  // q(s, h) = phi_b omega (L^2 - s^2 - 2 a h - h^2) / (2 phi_l): the layer flux that balances the bed.
  double layer_flux(double s, double h) const;
  double layer_flux_dh(double s, double h) const;
  // E = (phi_b/phi_l) omega [-s - (a + h) dh/ds]: bed volume entering the layer per length and time.
  double exchange_rate(double s, double h, double dh_ds) const;
  // Thickness at which the layer flux vanishes at station s (end of the layer), 0 if none.
  double closing_thickness(double s) const;
};

}  // namespace grainbridge::continuum
