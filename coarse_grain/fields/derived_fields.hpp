#pragma once
// From time-averaged primitive sums to the named fields of docs/coarse-graining.md ("Fields"): ratios,
// kinetic stress, strain rate by central differences, pressure, shear stress, stress ratio, inertial number,
// reduced pressure, granular temperature, boundary forces. Stresses are compression-positive. Where the
// density is zero the ratios are NaN.
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "coarse_grain/accumulation/sums.hpp"
#include "coarse_grain/coordinates/coordinates.hpp"
#include "coarse_grain/fields/fields.hpp"
#include "common/scales.hpp"

namespace grainbridge::coarse_grain {

struct DerivationContext {
  Grid grid;
  Coordinates coordinates;
  double mean_diameter = 0.0;             // m
  double particle_density = 0.0;          // kg/m^3
  std::optional<double> surface_tension;  // N/m
  double contact_angle = 0.0;             // rad
};

// Every field name, in the order they are computed.
const std::vector<std::string>& field_names();
// Throws InputError naming an unknown field and the known ones.
void check_field_names(const std::vector<std::string>& names);
// The primitive sums (need:: flags) the named fields need.
unsigned sums_needed(const std::vector<std::string>& names);
// Fields needing contact data (stress_contact, ...) or capillary forces.
bool needs_contacts(const std::string& name);
bool needs_capillary(const std::string& name);
// reduced_pressure = P d^2 / F0 needs the capillary force scale F0, which only a surface tension
// above 0 gives (0 is recorded for a dry run); the second throws the InputError that says so.
bool has_capillary_scale(const std::optional<double>& surface_tension);
void require_capillary_scale(const std::optional<double>& surface_tension);
// A surface tension given (by `given_by`, an option) for fields that record the one they were
// coarse-grained with must be that one: InputError naming `file` when they differ by more than 1e-6
// relative. Fields that record none take the one given.
void check_recorded_surface_tension(const std::string& file, const std::optional<double>& recorded,
                                    double given, const std::string& given_by);

// gamma_dot = 2 sqrt(1/2 d':d') of a strain-rate tensor (9 values, row-major), the deviator taken in
// the stress plane (plane = 2: the xy plane of a drum's cross-section; 3: all three axes). The one
// definition of the shear rate, for the `shear_rate` field and for readers of `strain_rate`.
double shear_rate_of(const double* strain_rate, int plane);

// `mean` holds the sums divided by the number of frames (not yet by the averaged measure).
std::map<std::string, FieldArray> derive_fields(const Sums& mean, const DerivationContext& context,
                                                const std::vector<std::string>& wanted);

}  // namespace grainbridge::coarse_grain
