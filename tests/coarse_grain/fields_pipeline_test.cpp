#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <numbers>

#include "analysis/flow_depth.hpp"
#include "cg_frames.hpp"
#include "coarse_grain/fields/derived_fields.hpp"
#include "common/error.hpp"
#include "common/hdf5.hpp"
#include "common/toml_input.hpp"

namespace cg = grainbridge::coarse_grain;
using namespace cg::testing;
using grainbridge::Frame;
using grainbridge::Vec3;

namespace {

constexpr double d = 1e-3;

// Random packing with a contact between every pair closer than 1.1 d.
Frame packing_with_contacts(unsigned seed) {
  Frame f = random_frame(250, Vec3::Zero(), Vec3(12 * d, 12 * d, 4 * d), seed, d / 2);
  for (std::size_t i = 0; i < f.size(); ++i)
    for (std::size_t j = i + 1; j < f.size(); ++j) {
      const Vec3 b = f.position[i] - f.position[j];
      if (b.norm() < 1.1 * d)
        add_contact(f, i, j, b, 0.01 * b.normalized(), Vec3(0.001, -0.002, 0.0005), -0.002 * b.normalized());
    }
  return f;
}

std::filesystem::path temp_path(const std::string& name) {
  return std::filesystem::temp_directory_path() /
         ("grainbridge_cg_" + std::to_string(::getpid()) + "_" + name);
}

double mean_interior_error(const cg::Fields& fields, const std::string& name) {
  double sum = 0;
  int n = 0;
  for (std::size_t g = 0; g < fields.grid.size(); ++g) {
    const double e = fields.at(name + "_error").at(g, 0);
    if (fields.at("density").at(g) > 0 && std::isfinite(e)) sum += e, ++n;
  }
  return sum / n;
}

}  // namespace

TEST(CoarseGrainer, ComputesOnlyTheRequestedFields) {
  const Frame f = packing_with_contacts(1);
  cg::CoarseGrainSettings s;
  s.fields = {"velocity"};
  cg::CoarseGrainer velocity_only(config_for(f, s));
  velocity_only.add(f);
  const auto fields = velocity_only.finish();
  EXPECT_EQ(velocity_only.line_integrals(), 0u);  // contact stress was not paid for
  EXPECT_TRUE(fields.has("velocity"));
  EXPECT_FALSE(fields.has("stress_contact"));
  EXPECT_FALSE(fields.has("density"));
  s.fields = {"stress_contact"};
  cg::CoarseGrainer with_stress(config_for(f, s));
  with_stress.add(f);
  EXPECT_GT(with_stress.line_integrals(), 0u);
}

TEST(CoarseGrainer, ResultsDoNotDependOnTheThreadCount) {
  const Frame f = packing_with_contacts(2);
  cg::CoarseGrainSettings s;
  s.threads = 1;
  cg::CoarseGrainer one(config_for(f, s));
  s.threads = 2;
  cg::CoarseGrainer two(config_for(f, s));
  one.add(f), two.add(f);
  const auto a = one.finish(), b = two.finish();
  ASSERT_EQ(a.arrays.size(), b.arrays.size());
  for (const auto& [name, array] : a.arrays) {
    const auto& other = b.at(name).values;
    ASSERT_EQ(array.values.size(), other.size());
    for (std::size_t k = 0; k < other.size(); ++k)
      ASSERT_TRUE(array.values[k] == other[k] || (std::isnan(array.values[k]) && std::isnan(other[k])))
          << name;
  }
}

TEST(CoarseGrainer, AllFieldsByDefaultAndContactFieldsOnlyWithContacts) {
  const Frame with = packing_with_contacts(3);
  cg::CoarseGrainer grainer(config_for(with, {}));
  grainer.add(with);
  const auto fields = grainer.finish();
  for (const char* name :
       {"density", "solid_fraction", "velocity", "stress_kinetic", "stress_contact", "stress_capillary",
        "stress", "strain_rate", "shear_rate", "shear_strain_rate_paper", "pressure", "shear_stress",
        "stress_ratio", "inertial_number", "granular_temperature", "boundary_force"})
    EXPECT_TRUE(fields.has(name)) << name;
  EXPECT_FALSE(fields.has("reduced_pressure"));  // no surface tension given
  Frame without = with;
  without.contacts = {};
  cg::CoarseGrainer dry(config_for(without, {}));
  dry.add(without);
  const auto dry_fields = dry.finish();
  EXPECT_TRUE(dry_fields.has("stress_kinetic"));
  EXPECT_FALSE(dry_fields.has("stress_contact"));
  cg::CoarseGrainSettings asked;
  asked.fields = {"stress_contact"};
  cg::CoarseGrainer strict(config_for(without, asked));
  strict.add(without);
  EXPECT_THROW(strict.finish(), grainbridge::InputError);
}

// A dry run's surface tension 0 is recorded, but gives no capillary force scale to reduce by.
TEST(CoarseGrainer, ADrySurfaceTensionIsRecordedWithoutReducedPressure) {
  const Frame frame = packing_with_contacts(3);
  cg::CoarseGrainSettings dry;
  dry.surface_tension = 0.0;
  cg::CoarseGrainer grainer(config_for(frame, dry));
  grainer.add(frame);
  const auto fields = grainer.finish();
  EXPECT_FALSE(fields.has("reduced_pressure"));
  EXPECT_EQ(fields.parameters.at("surface_tension"), 0.0);
  EXPECT_EQ(fields.parameters.at("capillary_force_scale"), 0.0);
  dry.fields = {"reduced_pressure"};
  try {
    cg::CoarseGrainer asked(config_for(frame, dry));
    FAIL() << "reduced_pressure at surface tension 0 was accepted";
  } catch (const grainbridge::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("needs a surface tension above 0"), std::string::npos) << e.what();
  }
}

TEST(CoarseGrainer, UnknownFieldNamesAreInputErrors) {
  const Frame f = packing_with_contacts(4);
  cg::CoarseGrainSettings s;
  s.fields = {"velocity", "presure"};
  try {
    cg::CoarseGrainer grainer(config_for(f, s));
    FAIL() << "accepted an unknown field";
  } catch (const grainbridge::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("presure"), std::string::npos);
  }
}

namespace {

// The fields of a 20 x 20 x 2 lattice of beads moving with velocity(x), kernel width 0.97 d (no
// lattice site at exactly the cut-off), and the grid points at least 5 d inside the lattice.
cg::Fields sheared_lattice_fields(const std::function<Vec3(const Vec3&)>& velocity,
                                  std::vector<std::string> names) {
  Frame f;
  for (int k = 0; k < 2; ++k)
    for (int j = 0; j < 20; ++j)
      for (int i = 0; i < 20; ++i) {
        const Vec3 x((i + 0.5) * d, (j + 0.5) * d, (k + 0.5) * d);
        add_particle(f, x, d / 2, 2500, velocity(x));
      }
  cg::CoarseGrainSettings s;
  s.width_d = 0.97;
  s.spacing_d = 0.5;
  s.fields = std::move(names);
  return coarse_grain_frames({f}, config_for(f, s));
}

std::vector<std::size_t> interior_points(const cg::Fields& fields) {
  std::vector<std::size_t> points;
  for (int j = 0; j < fields.grid.n[1]; ++j)
    for (int i = 0; i < fields.grid.n[0]; ++i) {
      const Vec3 x = fields.grid.point(i, j);
      if (x.x() >= 5 * d && x.x() <= 15 * d && x.y() >= 5 * d && x.y() <= 15 * d)
        points.push_back(fields.grid.index(i, j));
    }
  return points;
}

}  // namespace

// Linear shear V = (gamma y, 0, 0): D_xy = gamma / 2, gamma_dot = sqrt(2 D':D') = gamma.
TEST(DerivedFields, SimpleShearGivesTheShearRate) {
  const double rate = 40.0;
  const auto fields = sheared_lattice_fields([&](const Vec3& x) { return Vec3(rate * x.y(), 0, 0); },
                                             {"strain_rate", "shear_rate", "shear_strain_rate_paper"});
  const auto points = interior_points(fields);
  for (const std::size_t g : points) {
    EXPECT_NEAR(fields.at("shear_strain_rate_paper").at(g), rate / 2, 1e-6 * rate);
    EXPECT_NEAR(fields.at("strain_rate").at(g, 1), rate / 2, 1e-6 * rate);
    EXPECT_NEAR(fields.at("strain_rate").at(g, 0), 0.0, 1e-6 * rate);
    EXPECT_NEAR(fields.at("shear_rate").at(g), rate, 1e-6 * rate);
  }
  EXPECT_GT(points.size(), 100u);
}

// Shear parallel to a line at angle theta, V = rate (n . x) t with t = (cos, sin), n = (-sin, cos):
// the paper's lab-frame eps_s is (rate / 2) cos 2 theta, the invariant frame's shear_rate / 2 is rate / 2.
TEST(DerivedFields, LabFrameShearRateIsHalfTheRateTimesCosTwoTheta) {
  namespace ca = grainbridge::analysis;
  const double rate = 40.0;
  for (const double theta_deg : {30.0, 45.0}) {
    const double th = theta_deg * std::numbers::pi / 180.0;
    const Vec3 t(std::cos(th), std::sin(th), 0), n(-std::sin(th), std::cos(th), 0);
    const auto fields = sheared_lattice_fields([&](const Vec3& x) { return Vec3(rate * n.dot(x) * t); },
                                               {"shear_rate", "shear_strain_rate_paper"});
    const auto eps = [&](ca::ShearFrame frame, std::size_t g) {
      return ca::shear_frame_scale(frame) * fields.at(ca::shear_frame_dataset(frame)).at(g);
    };
    const auto points = interior_points(fields);
    for (const std::size_t g : points) {
      EXPECT_NEAR(eps(ca::ShearFrame::lab, g), rate / 2 * std::cos(2 * th), 1e-6 * rate) << theta_deg;
      EXPECT_NEAR(eps(ca::ShearFrame::invariant, g), rate / 2, 1e-6 * rate) << theta_deg;
    }
    EXPECT_GT(points.size(), 100u);
  }
}

// Block averages: the standard error falls as 1 / sqrt(frames) for independent frames.
TEST(TimeAveraging, BlockErrorsShrinkWithMoreFrames) {
  const auto run = [](int frames) {
    std::vector<Frame> series;
    for (int n = 0; n < frames; ++n)
      series.push_back(random_frame(300, Vec3::Zero(), Vec3(10 * d, 10 * d, 4 * d), 100 + n));
    cg::CoarseGrainSettings s;
    s.fields = {"density", "velocity"};
    s.width_d = 1.0;
    cg::FrameSummary summary;
    summary.add(series[0]);
    summary.lo = Vec3::Zero(), summary.hi = Vec3(10 * d, 10 * d, 4 * d);
    summary.extent_lo = summary.lo, summary.extent_hi = summary.hi;
    auto config = resolve(s, summary);
    config.expected_frames = frames;  // 8 blocks
    return coarse_grain_frames(series, config);
  };
  const auto few = run(16), many = run(64);
  EXPECT_EQ(few.parameters.at("blocks"), 8);
  EXPECT_EQ(few.parameters.at("block_frames"), 2);
  EXPECT_EQ(many.parameters.at("blocks"), 8);
  EXPECT_EQ(many.parameters.at("block_frames"), 8);
  EXPECT_EQ(many.parameters.at("frames"), 64);
  const double ratio = mean_interior_error(many, "velocity") / mean_interior_error(few, "velocity");
  EXPECT_NEAR(ratio, 0.5, 0.15);
}

// The primitive sums are averaged, not the ratios: V = <j> / <rho> (2.5).
TEST(TimeAveraging, VelocityIsTheRatioOfAveragedSums) {
  Frame a, b;
  add_particle(a, Vec3(0, 0, 0.5e-3), d / 2, 2500, Vec3(1, 0, 0));
  add_particle(b, Vec3(0.2e-3, 0, 0.5e-3), d, 2500, Vec3(3, 0, 0));  // 8 times the mass
  cg::CoarseGrainConfig c;
  c.width = d;
  c.coordinates = cg::Coordinates(cg::CoordinateKind::xy, 0, 1e-3);
  c.grid.origin = Vec3(-0.5e-3, -0.5e-3, 0), c.grid.spacing = Vec3(1e-3, 1e-3, 1e-3), c.grid.n = {1, 1, 1};
  c.fields = {"velocity"};
  const auto fields = coarse_grain_frames({a, b}, c);
  const cg::Kernel k(cg::KernelType::gauss, d, 2);
  const double wa = a.mass[0] * k.value(Vec3::Zero()), wb = b.mass[0] * k.value(Vec3(-0.2e-3, 0, 0));
  EXPECT_NEAR(fields.at("velocity").at(0, 0), (wa * 1 + wb * 3) / (wa + wb), 1e-12);
}

TEST(FieldsFile, RoundTripKeepsGridFieldsAndParameters) {
  const Frame f = packing_with_contacts(5);
  cg::CoarseGrainSettings s;
  s.surface_tension = 0.0365;
  const auto fields = coarse_grain_frames({f, f}, config_for(f, s));
  const auto path = temp_path("fields.h5");
  cg::write_fields(fields, path);
  const auto back = cg::read_fields(path);
  EXPECT_EQ(back.grid.n, fields.grid.n);
  EXPECT_EQ(back.grid.origin, fields.grid.origin);
  EXPECT_EQ(back.grid.spacing, fields.grid.spacing);
  EXPECT_EQ(back.grid.resolved_dimensions, 2);
  ASSERT_EQ(back.arrays.size(), fields.arrays.size());
  for (const auto& [name, array] : fields.arrays) {
    ASSERT_TRUE(back.has(name)) << name;
    EXPECT_EQ(back.at(name).components, array.components) << name;
    for (std::size_t k = 0; k < array.values.size(); ++k)
      ASSERT_TRUE(back.at(name).values[k] == array.values[k] || std::isnan(array.values[k])) << name;
  }
  EXPECT_EQ(back.parameters.at("surface_tension"), 0.0365);
  EXPECT_EQ(cg::read_fields_parameters(path), back.parameters);  // the attributes alone, arrays unread
  EXPECT_EQ(back.labels.at("kernel"), "gauss");
  EXPECT_EQ(back.labels.at("pressure_definition"), "(sxx+syy)/2");
  const auto vti = temp_path("fields.vti");
  cg::write_fields_vti(fields, vti);
  EXPECT_GT(std::filesystem::file_size(vti), 1000u);
  std::filesystem::remove(path), std::filesystem::remove(vti);
}

namespace {

// What `read` says of `fields` written to a file `name`: its InputError, or "read without an error".
std::string read_back(const cg::Fields& fields, const std::string& name,
                      const std::function<void(const std::filesystem::path&)>& read) {
  const auto path = temp_path(name);
  cg::write_fields(fields, path);
  std::string outcome = "read without an error";
  try {
    read(path);
  } catch (const grainbridge::InputError& e) {
    outcome = e.what();
  }
  std::filesystem::remove(path);
  return outcome;
}

}  // namespace

// A file written by another tool (h5py) holds only the cell-centre coordinates: the grid comes
// from them, and coordinates that are not evenly spaced are refused with the dataset named.
// An attribute that is there but not a number it can be (a zero or nan diameter, a negative
// width) is an error naming it; it had read as absent, or been used as it was.
TEST(FieldsFile, AttributesOutOfTheirRangeAreRefusedNamingThem) {
  const Frame f = packing_with_contacts(6);
  const auto good = coarse_grain_frames({f}, config_for(f, cg::CoarseGrainSettings{}));
  const auto refusal = [&](const std::string& name, double value) {
    auto fields = good;
    fields.parameters[name] = value;
    return read_back(fields, "spoilt_" + name + ".h5", [](const auto& path) { cg::read_fields(path); });
  };
  EXPECT_NE(
      refusal("mean_diameter", 0.0).find("attribute 'mean_diameter' = 0: expected a finite positive number"),
      std::string::npos);
  EXPECT_NE(refusal("mean_diameter", std::nan("")).find("'mean_diameter' = nan"), std::string::npos);
  EXPECT_NE(refusal("width", -1e-3).find("'width' = -0.001"), std::string::npos);
  EXPECT_NE(refusal("surface_tension", -1.0).find("finite non-negative number"), std::string::npos);
  EXPECT_NE(refusal("z_min", INFINITY).find("'z_min' = inf: expected a finite number"), std::string::npos);
  EXPECT_EQ(refusal("z_min", -1.0), "read without an error");
}

// The grid attributes: a spacing of zero or below or an origin that is not finite is refused
// naming the attribute, as are counts that are not ones a grid can have. A negative spacing_x had
// crashed the analysis, which fitted its slopes over a surface running backwards.
TEST(FieldsFile, GridAttributesOutOfTheirRangeAreRefusedNamingThem) {
  const Frame f = packing_with_contacts(6);
  const auto good = coarse_grain_frames({f}, config_for(f, cg::CoarseGrainSettings{}));
  const auto refusal = [&](const std::function<void(cg::Grid&)>& spoil) {
    auto fields = good;
    spoil(fields.grid);
    return read_back(fields, "spoilt_grid.h5", [](const auto& path) { cg::read_fields(path); });
  };
  EXPECT_EQ(refusal([](cg::Grid&) {}), "read without an error");
  const std::string negative = refusal([](cg::Grid& g) { g.spacing.x() = -g.spacing.x(); });
  EXPECT_NE(negative.find("spoilt_grid.h5: /fields: attribute 'spacing_x' = -"), std::string::npos)
      << negative;
  EXPECT_NE(negative.find("expected a finite number > 0"), std::string::npos) << negative;
  EXPECT_NE(refusal([](cg::Grid& g) { g.spacing.y() = 0.0; }).find("attribute 'spacing_y' = 0: expected"),
            std::string::npos);
  EXPECT_NE(refusal([](cg::Grid& g) { g.spacing.z() = std::nan(""); }).find("'spacing_z' = nan"),
            std::string::npos);
  EXPECT_NE(refusal([](cg::Grid& g) { g.origin.x() = INFINITY; }).find("'origin_x' = inf: expected a finite"),
            std::string::npos);
  EXPECT_NE(refusal([](cg::Grid& g) { g.n[2] = 0; }).find("attribute 'n_z' = 0: expected a count from 1"),
            std::string::npos);
}

// The contact_angle attribute (rad) takes the range of every contact angle, [0, 90) degrees: a
// file edited or written elsewhere with 90 degrees or more had been read as it was.
TEST(FieldsFile, AContactAngleOutsideZeroToNinetyDegreesIsRefusedOnRead) {
  const Frame f = packing_with_contacts(6);
  const auto good = coarse_grain_frames({f}, config_for(f, cg::CoarseGrainSettings{}));
  const auto read_with = [&](double contact_angle) {
    auto fields = good;
    fields.parameters["contact_angle"] = contact_angle;
    const auto outcome =
        read_back(fields, "contact_angle.h5", [](const auto& path) { cg::read_fields(path); });
    EXPECT_EQ(
        read_back(fields, "contact_angle.h5", [](const auto& path) { cg::read_fields_parameters(path); }),
        outcome);
    return outcome;
  };
  EXPECT_EQ(read_with(0.0), "read without an error");
  EXPECT_EQ(read_with(89.0 * std::numbers::pi / 180.0), "read without an error");
  const std::string right = read_with(std::numbers::pi / 2.0);
  EXPECT_NE(right.find("contact_angle.h5: /fields: attribute 'contact_angle' = 1.5708 rad (90 degrees): "
                       "expected a number in [0, 90) degrees"),
            std::string::npos)
      << right;
  EXPECT_NE(read_with(2.0).find("attribute 'contact_angle' = 2 rad (114.592 degrees)"), std::string::npos);
  EXPECT_NE(read_with(-0.1).find("expected a number in [0, 90) degrees"), std::string::npos);
}

TEST(FieldsFile, GridFromCoordinatesAloneWhenTheGridAttributesAreAbsent) {
  const auto path = temp_path("coordinates_only.h5");
  const std::vector<double> x{0.5e-3, 1.5e-3, 2.5e-3}, y{-1.0e-3, 1.0e-3};
  {
    const auto file = grainbridge::h5::File::create(path);
    const auto root = file.create_group("fields");
    root.create_group("grid").write("x", x);
    root.group("grid").write("y", y);
    const std::vector<double> phi{0.1, 0.2, 0.3, 0.4, 0.5, 0.6};
    root.write("solid_fraction", phi.data(), grainbridge::h5::Dims{2, 3});
  }
  const auto fields = cg::read_fields(path);
  EXPECT_EQ(fields.grid.resolved_dimensions, 2);
  EXPECT_EQ(fields.grid.n, (std::array<int, 3>{3, 2, 1}));
  EXPECT_NEAR(fields.grid.point(2, 1).x(), 2.5e-3, 1e-15);
  EXPECT_NEAR(fields.grid.point(2, 1).y(), 1.0e-3, 1e-15);
  EXPECT_EQ(fields.at("solid_fraction").at(fields.grid.index(2, 1)), 0.6);
  {
    const auto file = grainbridge::h5::File::create(path);
    const auto root = file.create_group("fields");
    root.create_group("grid").write("x", std::vector<double>{0.0, 1.0e-3, 3.0e-3});
  }
  try {
    cg::read_fields(path);
    ADD_FAILURE() << "uneven coordinates accepted";
  } catch (const grainbridge::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("'x': expected evenly spaced"), std::string::npos) << e.what();
  }
  std::filesystem::remove(path);
}

TEST(CoarseGrainer, RefusesAGridTooLargeForMemory) {
  const Frame f = random_frame(10, Vec3::Zero(), Vec3(2.0, 2.0, 4 * d), 8, d / 2);  // a 2 m wide gas
  EXPECT_THROW(cg::CoarseGrainer(config_for(f, {})), grainbridge::InputError);
}

TEST(FieldsFile, ReadingSomethingElseIsAnInputError) {
  const auto path = temp_path("not_fields.h5");
  { std::ofstream(path) << "not hdf5"; }
  EXPECT_THROW(cg::read_fields(path), grainbridge::InputError);
  std::filesystem::remove(path);
}

TEST(Coordinates, ThreeDimensionalFieldsGiveTheLatticePackingFraction) {
  Frame f;
  for (int k = 0; k < 10; ++k)
    for (int j = 0; j < 10; ++j)
      for (int i = 0; i < 10; ++i)
        add_particle(f, Vec3((i + 0.5) * d, (j + 0.5) * d, (k + 0.5) * d), d / 2, 2500);
  cg::CoarseGrainSettings s;
  s.coordinates = cg::CoordinateKind::xyz;
  s.kernel = cg::KernelType::lucy;
  s.width_d = 2.5;
  s.spacing_d = 1.0;
  s.fields = {"solid_fraction"};
  const auto fields = coarse_grain_frames({f}, config_for(f, s));
  const std::size_t centre =
      fields.grid.index(fields.grid.n[0] / 2, fields.grid.n[1] / 2, fields.grid.n[2] / 2);
  EXPECT_EQ(fields.grid.resolved_dimensions, 3);
  EXPECT_NEAR(fields.at("solid_fraction").at(centre), std::numbers::pi / 6, 2e-3);
}

TEST(Coordinates, LineProfileAveragesAStripAcrossTheLine) {
  Frame f;
  for (int k = 0; k < 4; ++k)
    for (int j = 0; j < 30; ++j)
      for (int i = 0; i < 30; ++i)
        add_particle(f, Vec3((i + 0.5) * d, (j + 0.5) * d, (k + 0.5) * d), d / 2, 2500);
  cg::CoarseGrainSettings s;
  s.coordinates = cg::CoordinateKind::line;
  s.kernel = cg::KernelType::heaviside;
  s.width_d = 1.0;
  s.line.origin = Vec3(15 * d, 0, 0), s.line.direction = Vec3(0, 1, 0), s.line.strip_width = 6 * d;
  s.fields = {"solid_fraction", "density"};
  const auto fields = coarse_grain_frames({f}, config_for(f, s));
  EXPECT_EQ(fields.grid.resolved_dimensions, 1);
  EXPECT_EQ(fields.grid.n[1], 1);
  // 6 columns x 4 layers of spheres per d of line, in a strip of 6 d x 4 d: pi / 6 everywhere.
  for (int i = 0; i < fields.grid.n[0]; ++i) {
    const double u = fields.grid.point(i, 0).x();
    if (u > 2 * d && u < 28 * d) {
      EXPECT_NEAR(fields.at("solid_fraction").at(i), std::numbers::pi / 6, 1e-12) << u;
    }
  }
  EXPECT_NEAR(grid_integral(fields, "density"), 6 * 30 * 4 * f.mass[0], 1e-12 * f.mass[0]);
}

TEST(Settings, DefaultsFollowTheMeanDiameter) {
  const Frame f = random_frame(50, Vec3::Zero(), Vec3(10 * d, 8 * d, 4 * d), 9, d / 2);
  const auto config = config_for(f, {});
  cg::FrameSummary summary;
  summary.add(f);
  const double mean_d = summary.mean_diameter();
  EXPECT_DOUBLE_EQ(config.width, 0.5 * mean_d);
  EXPECT_DOUBLE_EQ(config.grid.spacing.x(), 0.25 * mean_d);
  EXPECT_LE(config.grid.origin.x(), summary.lo.x() - 1.5 * mean_d);  // bounding box plus the cut-off
  EXPECT_GE(config.grid.origin.x() + config.grid.n[0] * config.grid.spacing.x(),
            summary.hi.x() + 1.5 * mean_d);
  EXPECT_DOUBLE_EQ(config.coordinates.averaged_measure(), summary.extent_hi.z() - summary.extent_lo.z());
  cg::CoarseGrainSettings core;
  core.depth = 15 * d, core.slab = "core";
  const auto c2 = config_for(f, core);
  EXPECT_DOUBLE_EQ(c2.coordinates.z_min(), 2 * mean_d);
  EXPECT_DOUBLE_EQ(c2.coordinates.z_max(), 15 * d - 2 * mean_d);
}

// A slab that misses every particle centre is refused naming the options and the centres' z
// range (it had written a fields file of empty cells); an inverted slab names its options too.
TEST(Settings, ASlabWithoutParticlesOrInvertedIsRefusedNamingItsOptions) {
  const Frame f = random_frame(50, Vec3::Zero(), Vec3(10 * d, 8 * d, 4 * d), 9, d / 2);
  const auto refusal = [&](const cg::CoarseGrainSettings& s) {
    try {
      config_for(f, s);
    } catch (const grainbridge::InputError& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  cg::CoarseGrainSettings above;
  above.z_min = 1.0, above.z_max = 2.0;
  const std::string empty = refusal(above);
  EXPECT_NE(empty.find("--z-min/--z-max (z_min/z_max in a --config file): the averaging slab z = 1 .. 2 m "
                       "holds no particle centre, which lie at z = "),
            std::string::npos)
      << empty;
  cg::CoarseGrainSettings inverted;
  inverted.z_min = 0.01, inverted.z_max = 0.0;
  EXPECT_NE(refusal(inverted).find("--z-min/--z-max (z_min/z_max in a --config file): the averaging slab "
                                   "z = 0.01 .. 0 m: expected z_max above z_min"),
            std::string::npos)
      << refusal(inverted);
  cg::CoarseGrainSettings shallow;
  shallow.depth = 3 * d, shallow.slab = "core";
  EXPECT_NE(refusal(shallow).find("--slab core: the averaging slab"), std::string::npos) << refusal(shallow);
  cg::CoarseGrainSettings below;
  below.z_max = 2 * d;  // part of the packing
  EXPECT_EQ(refusal(below), "accepted");
  cg::CoarseGrainSettings everywhere = above;
  everywhere.coordinates = cg::CoordinateKind::xyz;  // no slab selection in 3D
  EXPECT_EQ(refusal(everywhere), "accepted");
}

// A grid too fine for the extent, or an extent of 1e300 m, has a point count far beyond int:
// both are refused as too many points, not wrapped into a one-cell grid of garbage.
TEST(Settings, GridCountsBeyondIntAreRefusedNotWrapped) {
  const Frame f = random_frame(50, Vec3::Zero(), Vec3(40 * d, 40 * d, 10 * d), 9, d / 2);
  const auto refused = [](const Frame& frame, const cg::CoarseGrainSettings& s) {
    try {
      const auto config = config_for(frame, s);
      ADD_FAILURE() << "no error; grid " << config.grid.n[0] << " x " << config.grid.n[1];
    } catch (const grainbridge::InputError& e) {
      EXPECT_NE(std::string(e.what()).find("more than 2e8 points"), std::string::npos) << e.what();
    }
  };
  for (double width_d : {1e-6, 1e-9, 1e-15}) {
    cg::CoarseGrainSettings s;
    s.width_d = width_d;
    refused(f, s);
  }
  Frame far = f;
  far.position[3].x() = 1e300;
  refused(far, {});
  far.position[3].x() = 1e3;  // far, but the count fits an int: refused all along
  refused(far, {});
  cg::CoarseGrainSettings xyz;
  xyz.coordinates = cg::CoordinateKind::xyz;
  xyz.width_d = 2e-6;  // 4e7 cells a side, each an int, whose cube is bounded too
  refused(f, xyz);
}

TEST(Settings, TomlTableIsCheckedKeyByKey) {
  const auto doc = grainbridge::TomlDocument::parse(
      "[coarse_grain]\nkernel = \"lucy\"\nwidth_d = 1.7\nspacing = 2.5e-4\nfields = \"density,velocity\"\n"
      "coordinates = \"xy\"\nslab = \"core\"\ndepth = 0.03\n",
      "cg.toml");
  cg::CoarseGrainSettings s;
  const auto table = doc.root().table("coarse_grain");
  ASSERT_TRUE(table);
  cg::read_settings(*table, s);
  table->finish();
  EXPECT_EQ(s.kernel, cg::KernelType::lucy);
  EXPECT_EQ(*s.width_d, 1.7);
  EXPECT_EQ(*s.spacing, 2.5e-4);
  EXPECT_EQ(s.fields, (std::vector<std::string>{"density", "velocity"}));
  EXPECT_EQ(s.slab, "core");
  const auto bad = grainbridge::TomlDocument::parse("[coarse_grain]\nkernel = \"gaus\"\n", "bad.toml");
  cg::CoarseGrainSettings t;
  EXPECT_THROW(cg::read_settings(*bad.root().table("coarse_grain"), t), grainbridge::InputError);
  const auto typo = grainbridge::TomlDocument::parse("[coarse_grain]\nwidht = 1e-3\n", "typo.toml");
  const auto typo_table = typo.root().table("coarse_grain");
  cg::read_settings(*typo_table, t);
  EXPECT_THROW(typo_table->finish(), grainbridge::InputError);
  // 90 degrees as the scenes and options refuse it: cos(pi / 2) = 6e-17 scales F0 to nothing
  const auto right_angle =
      grainbridge::TomlDocument::parse("[coarse_grain]\ncontact_angle_deg = 90.0\n", "a.toml");
  EXPECT_THROW(cg::read_settings(*right_angle.root().table("coarse_grain"), t), grainbridge::InputError);
}

// The inertial number I = gamma_dot d / sqrt(P / rho_p) and the granular temperature
// T = tr(sigma_k) / (3 rho) at every point of a random packing, with d the frame's mean diameter
// and rho_p its grains' density (2500 kg/m^3): the calibration reads mu(I) from these fields, and
// an I with sqrt(P rho_p), or a T per two directions, had passed every other test.
TEST(DerivedFields, InertialNumberAndGranularTemperatureFollowTheirDefinitions) {
  const Frame f = packing_with_contacts(5);
  double diameter_sum = 0.0;
  for (const double r : f.radius) diameter_sum += 2.0 * r;
  const double mean_d = diameter_sum / static_cast<double>(f.size()), rho_p = 2500.0;
  cg::CoarseGrainSettings s;
  s.fields = {"density",  "stress_kinetic",  "shear_rate",
              "pressure", "inertial_number", "granular_temperature"};
  const auto fields = coarse_grain_frames({f}, config_for(f, s));
  int inertial = 0, temperature = 0;
  for (std::size_t g = 0; g < fields.grid.size(); ++g) {
    const double P = fields.at("pressure").at(g), rate = fields.at("shear_rate").at(g);
    if (P > 0.0 && std::isfinite(rate)) {
      const double I = rate * mean_d / std::sqrt(P / rho_p);
      EXPECT_NEAR(fields.at("inertial_number").at(g), I, 1e-9 * I + 1e-300) << g;
      ++inertial;
    }
    const double rho = fields.at("density").at(g);
    if (rho > 1e-6 * rho_p) {
      const auto& k = fields.at("stress_kinetic");
      const double T = (k.at(g, 0) + k.at(g, 4) + k.at(g, 8)) / (3.0 * rho);
      EXPECT_NEAR(fields.at("granular_temperature").at(g), T, 1e-9 * std::abs(T) + 1e-15) << g;
      temperature += T > 1e-3;  // velocities uniform in [-1, 1]^3 m/s: T ~ 1/3 m^2/s^2 where several reach
    }
  }
  EXPECT_GT(inertial, 100);
  EXPECT_GT(temperature, 100);
}
