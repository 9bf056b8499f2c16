// Scene parsing: defaults, resolved.toml round trip, and malformed scenes (table-driven).
#include "dem/scene/scene.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <numbers>
#include <regex>
#include <string>

#include "common/error.hpp"
#include "dem/scene/overlap_guard.hpp"
#include "dem/scene/packing.hpp"

namespace grainbridge::dem {
namespace {

const std::string base = R"(name = "base"

[material]
youngs_modulus = 1.0e7
poisson_ratio = 0.25
density = 2460.0
restitution = 0.9
rolling_model = "epsd2"

[particles]
count = 100
diameter = 2.0e-3

[gravity]
acceleration = [0.0, -9.81, 0.0]

[drum]
radius = 0.02
depth = 0.006
lifters = 4

[time]
step = "auto"
settle = 0.1
duration = 0.1

[output]
snapshot_interval = 0.01
)";

struct Malformed {
  const char* what;
  const char* find;
  const char* replace;
  const char* expected;  // part of the message
};

const Malformed malformed[] = {
    {"unknown top-level key", "name = \"base\"", "nmae = \"base\"", "unknown key 'nmae'"},
    {"a name that leaves out/", "name = \"base\"", "name = \"../../base\"", "key 'name'"},
    {"an empty name", "name = \"base\"", "name = \"\"", "key 'name'"},
    {"misspelt material key", "youngs_modulus = 1.0e7", "youngs_modulu = 1.0e7",
     "unknown key 'material.youngs_modulu'"},
    {"zero restitution", "restitution = 0.9", "restitution = 0.0", "key 'material.restitution'"},
    {"restitution above one", "restitution = 0.9", "restitution = 1.5", "key 'material.restitution'"},
    {"Poisson ratio 0.5", "poisson_ratio = 0.25", "poisson_ratio = 0.5", "key 'material.poisson_ratio'"},
    {"negative density", "density = 2460.0", "density = -1.0", "key 'material.density'"},
    {"modulus as a word", "youngs_modulus = 1.0e7", "youngs_modulus = \"hard\"",
     "key 'material.youngs_modulus'"},
    {"unknown rolling model", "rolling_model = \"epsd2\"", "rolling_model = \"epsd3\"", "one of"},
    {"negative diameter", "diameter = 2.0e-3", "diameter = -2.0e-3", "key 'particles.diameter'"},
    {"count and list", "diameter = 2.0e-3",
     "diameter = 2.0e-3\n[[particles.list]]\nposition = [0.0, 0.0, 0.0]\nradius = 1e-3", "not both"},
    {"negative radius in a list", "count = 100\ndiameter = 2.0e-3",
     "[[particles.list]]\nposition = [0.0, 0.0, 0.003]\nradius = -1e-3", "key 'particles.list[0].radius'"},
    {"packing that cannot fit", "count = 100", "count = 100000", "at most"},
    // Not one particle fits: the message names what prevents it, not the count.
    {"particles wider than the drum is deep", "diameter = 2.0e-3", "diameter = 0.01",
     "key 'particles.diameter': expected a diameter whose largest particle, d (1 + size_spread) = 0.0105 m, "
     "fits in the drum; the drum's depth 0.006 m between the end plates is below the 0.01092 m that one "
     "particle needs"},
    {"drum shallower than a particle", "depth = 0.006", "depth = 0.0015",
     "fits in the drum; the drum's depth 0.0015 m between the end plates is below the 0.002184 m"},
    {"drum narrower than a particle with its lifters", "radius = 0.02", "radius = 0.0025",
     "key 'particles.diameter': expected a diameter whose largest particle, d (1 + size_spread) = 0.0021 m, "
     "fits in the drum; the drum's radius 0.0025 m less its lifters' diameter 0.002 m is not above the "
     "0.001092 m that one particle needs"},
    {"packing without a drum", "[drum]\nradius = 0.02\ndepth = 0.006\nlifters = 4", "", "needs one"},
    {"drum without radius", "radius = 0.02\n", "", "key 'drum.radius'"},
    {"negative lifter count", "lifters = 4", "lifters = -1", "key 'drum.lifters'"},
    {"step above 0.3 Rayleigh times", "step = \"auto\"", "step = 1.0e-3", "Rayleigh times"},
    {"step as a word", "step = \"auto\"", "step = \"fast\"", "\"auto\""},
    {"rayleigh fraction too large", "step = \"auto\"", "rayleigh_fraction = 0.5",
     "key 'time.rayleigh_fraction'"},
    {"zero snapshot interval", "snapshot_interval = 0.01", "snapshot_interval = 0.0",
     "key 'output.snapshot_interval'"},
    {"gravity with two components", "acceleration = [0.0, -9.81, 0.0]", "acceleration = [0.0, -9.81]",
     "key 'gravity.acceleration'"},
    {"contact angle above 90 degrees", "[gravity]", "[liquid]\ncontact_angle_deg = 120.0\n[gravity]",
     "key 'liquid.contact_angle_deg'"},
    {"contact angle of 90 degrees", "[gravity]", "[liquid]\ncontact_angle_deg = 90.0\n[gravity]",
     "key 'liquid.contact_angle_deg': expected a number in [0, 90), got 90"},
    // Soulie's log V_b and Willett's sqrt(R / V_b) made the first step non-finite.
    {"surface tension without liquid", "[gravity]", "[liquid]\nvolume_fraction = 0.0\n[gravity]",
     "key 'liquid.volume_fraction': expected a number >= 1e-09 while surface_tension > 0"},
    {"surface tension with bridges of no liquid", "[gravity]", "[liquid]\nbridge_share = 0.0\n[gravity]",
     "key 'liquid.bridge_share': expected a number in [1e-06, 1] while surface_tension > 0"},
    {"unknown friction normal force", "[gravity]", "[liquid]\nfriction_normal_force = \"both\"\n[gravity]",
     "one of"},
    {"zero wall normal", "[time]", "[[walls]]\nnormal = [0.0, 0.0, 0.0]\n[time]", "key 'walls[0].normal'"},
    {"unknown wall type", "[time]", "[[walls]]\ntype = \"sphere\"\nnormal = [0.0, 1.0, 0.0]\n[time]",
     "key 'walls[0].type'"},
    {"negative skin", "[time]", "[neighbour]\nskin = -1e-4\n[time]", "key 'neighbour.skin'"},
    {"zero overlap guard", "[time]", "[guard]\nmax_overlap_ratio = 0.0\n[time]",
     "key 'guard.max_overlap_ratio'"},
    {"particle outside the drum", "count = 100\ndiameter = 2.0e-3",
     "[[particles.list]]\nposition = [0.5, 0.0, 0.003]\nradius = 1e-3", "inside the drum"},
    {"no particles", "[particles]\ncount = 100\ndiameter = 2.0e-3", "", "key 'particles'"},
    {"a particles table without particles", "count = 100\ndiameter = 2.0e-3", "diameter = 2.0e-3",
     "the scene has no particles"},
    {"not TOML", "[material]", "[material", "not valid TOML"},
    {"unknown normal model", "[time]", "[contact]\nnormal = \"dmt\"\n[time]", "key 'contact.normal'"},
    {"Hooke without a stiffness", "[time]", "[contact]\nnormal = \"hooke\"\n[time]",
     "exactly one of stiffness"},
    {"Hooke with two stiffnesses", "[time]",
     "[contact]\nnormal = \"hooke\"\nstiffness = 100.0\ncharacteristic_velocity = 1.0\n[time]",
     "key 'contact.characteristic_velocity'"},
    {"a Hooke key with Hertz", "[time]", "[contact]\nstiffness = 100.0\n[time]", "key 'contact.stiffness'"},
    {"negative Hooke stiffness", "[time]", "[contact]\nnormal = \"hooke\"\nstiffness = -1.0\n[time]",
     "key 'contact.stiffness'"},
    {"unknown cohesion law", "[time]", "[contact]\ncohesion = \"rabinovich\"\n[time]",
     "key 'contact.cohesion'"},
    {"a step too small for any run", "step = \"auto\"", "step = 1e-300",
     "key 'time.duration': expected settle + duration"},
    {"a duration beyond any run", "duration = 0.1", "duration = 1e20", "key 'time.duration'"},
    {"Hooke step above 0.3 sqrt(m/k)", "[time]\nstep = \"auto\"",
     "[contact]\nnormal = \"hooke\"\nstiffness = 1.0e6\n[time]\nstep = 1.0e-5",
     "sqrt(m*/k_n) of the Hooke spring"},
};

std::string variant(const Malformed& m) {
  std::string text = base;
  const auto at = text.find(m.find);
  EXPECT_NE(at, std::string::npos) << m.what;
  return text.replace(at, std::string(m.find).size(), m.replace);
}

static_assert(std::size(malformed) >= 15, "the issue asks for at least 15 malformed scenes");

TEST(SceneParsing, MalformedScenesNameFileLineKeyAndExpectation) {
  for (const Malformed& m : malformed) {
    SCOPED_TRACE(m.what);
    try {
      parse_scene_text(variant(m), "scene.toml");
      ADD_FAILURE() << "accepted";
    } catch (const InputError& e) {
      const std::string msg = e.what();
      EXPECT_NE(msg.find(m.expected), std::string::npos) << msg;
      EXPECT_TRUE(std::regex_search(msg, std::regex("^scene\\.toml:[0-9]+: "))) << msg;
    }
  }
}

TEST(SceneParsing, BaseSceneIsValidWithDocumentedDefaults) {
  const Scene s = parse_scene_text(base, "scene.toml");
  EXPECT_EQ(s.name, "base");
  EXPECT_EQ(s.material.rolling_model, RollingModel::epsd2);
  EXPECT_DOUBLE_EQ(s.material.sliding_friction, 0.5);
  EXPECT_DOUBLE_EQ(s.packing->size_spread, 0.05);
  EXPECT_EQ(s.packing->seed, 1u);
  EXPECT_TRUE(s.drum->walls.end_plates);
  EXPECT_DOUBLE_EQ(s.drum->speed_rpm, 15.0);
  EXPECT_DOUBLE_EQ(s.time_step(), 0.1 * s.rayleigh_time());
  EXPECT_DOUBLE_EQ(s.rayleigh_time(), rayleigh_time(0.95e-3, s.material));
  EXPECT_DOUBLE_EQ(s.neighbour_skin(), 0.2e-3);
  EXPECT_FALSE(s.max_overlap_ratio_given);
  EXPECT_DOUBLE_EQ(s.max_overlap_ratio, expected_overlap(s).limit);
  EXPECT_EQ(s.output.directory, "out/base");
  EXPECT_FALSE(s.wet());
}

// The default guard from the scene's physics. The base scene: E = 1e7 Pa, nu = 0.25, smallest
// grain r = 0.95 mm, drum R = 20 mm at 15 rpm, g = 9.81: the fastest landing is a fall over the
// diameter plus the wall speed, v = sqrt(2 g 2R) + omega R, and the largest Hertz overlap that of
// a grain on the wall (R* = r, m* = m): delta = (15 m v^2 / (16 Y* sqrt(r)))^(2/5), Y* = E / (2 (1 - nu^2)).
// A bridge adds the static overlap under F0 = 2 pi gamma r: delta = (3 F0 / (4 Y* sqrt(r / 2)))^(2/3).
TEST(OverlapGuard, IsTwiceTheHertzOverlapOfTheFastestLandingPlusABridgesPull) {
  const double r = 0.95e-3, m = 2460.0 * 4.0 / 3.0 * std::numbers::pi * r * r * r;
  const double y = 1e7 / (2.0 * (1.0 - 0.25 * 0.25));
  const double v = std::sqrt(2.0 * 9.81 * 0.04) + 15.0 * 2.0 * std::numbers::pi / 60.0 * 0.02;
  const double impact = std::pow(15.0 * m * v * v / (16.0 * y * std::sqrt(r)), 0.4) / r;
  const auto dry = expected_overlap(parse_scene_text(base, "scene.toml"));
  EXPECT_NEAR(dry.impact_speed, v, 1e-12);
  EXPECT_NEAR(dry.impact_ratio, impact, 1e-9 * impact);
  EXPECT_EQ(dry.bridge_ratio, 0.0);
  EXPECT_NEAR(dry.limit, 2.0 * impact, 1e-9);

  std::string text = base;
  text.replace(text.find("[gravity]"), 9, "[liquid]\nsurface_tension = 1.0\n[gravity]");
  const auto wet = expected_overlap(parse_scene_text(text, "scene.toml"));
  const double bridge =
      std::pow(3.0 * 2.0 * std::numbers::pi * 1.0 * r / (4.0 * y * std::sqrt(0.5 * r)), 2.0 / 3.0) / r;
  EXPECT_NEAR(wet.bridge_ratio, bridge, 1e-9 * bridge);
  EXPECT_NEAR(wet.limit, 2.0 * (impact + bridge), 1e-9);

  text = base + "[guard]\nmax_overlap_ratio = 0.07\n";
  const Scene given = parse_scene_text(text, "scene.toml");
  EXPECT_TRUE(given.max_overlap_ratio_given);
  EXPECT_DOUBLE_EQ(given.max_overlap_ratio, 0.07);
}

// Stiff grains: the estimate falls below the former fixed 5 %, which stays the floor.
TEST(OverlapGuard, NeverFallsBelowFivePerCent) {
  std::string text = base;
  text.replace(text.find("1.0e7"), 5, "6.0e10");
  const auto stiff = expected_overlap(parse_scene_text(text, "scene.toml"));
  EXPECT_LT(2.0 * stiff.impact_ratio, 0.05);
  EXPECT_DOUBLE_EQ(stiff.limit, 0.05);
}

// Grains too soft for the small-strain contact law: E = 1e4 Pa (plausible) lands at 0.92 m/s with a
// Hertz overlap above the radius, so twice it is held at the cap. The limit stays the cap, and the
// scene warns plainly, with its own estimate and what to do; a limit given in [guard] does not.
TEST(OverlapGuard, WarnsWhenTheDerivedLimitIsHeldAtTheCap) {
  std::string text = base;
  text.replace(text.find("1.0e7"), 5, "1.0e4");
  const Scene soft = parse_scene_text(text, "scene.toml");
  const auto e = expected_overlap(soft);
  ASSERT_GT(e.impact_ratio, 1.0);
  EXPECT_TRUE(e.capped());
  EXPECT_DOUBLE_EQ(soft.max_overlap_ratio, OverlapEstimate::cap);
  ASSERT_EQ(soft.warnings.size(), 1u);
  const std::string& w = soft.warnings.front();
  EXPECT_EQ(
      w.find("scene.toml: the grains are too soft for the small-strain contact law at this impact speed: "
             "expected overlap 1.1"),
      0u)
      << w;
  EXPECT_NE(w.find("held at its cap 0.5"), std::string::npos) << w;
  EXPECT_NE(w.find("set [guard] max_overlap_ratio (at most 1) to run anyway, or stiffen the grains"),
            std::string::npos)
      << w;
  EXPECT_EQ(capped_overlap_guard(soft), w.substr(std::string("scene.toml: ").size()));
  EXPECT_NE(describe_overlap_guard(soft, true).find("held at the cap"), std::string::npos);

  const Scene given = parse_scene_text(text + "[guard]\nmax_overlap_ratio = 1.0\n", "scene.toml");
  EXPECT_TRUE(given.warnings.empty());
  EXPECT_FALSE(capped_overlap_guard(given));
  const Scene stiff = parse_scene_text(base, "scene.toml");
  EXPECT_TRUE(stiff.warnings.empty());
  EXPECT_FALSE(capped_overlap_guard(stiff));
  EXPECT_EQ(describe_overlap_guard(stiff, true).find("held at the cap"), std::string::npos);

  // Wet, E = 1e5 Pa, gamma = 1 N/m: the landing and a bridge's pull together.
  text = base;
  text.replace(text.find("1.0e7"), 5, "1.0e5");
  text.replace(text.find("[gravity]"), 9, "[liquid]\nsurface_tension = 1.0\n[gravity]");
  const Scene wet = parse_scene_text(text, "scene.toml");
  ASSERT_EQ(wet.warnings.size(), 1u);
  EXPECT_NE(wet.warnings.front().find("too soft for the small-strain contact law at this impact speed and "
                                      "bridge pull"),
            std::string::npos)
      << wet.warnings.front();
}

// `base` with `from` replaced by `to` is refused with `expected`; with [checks] allow_implausible
// it is a warning, or still refused with `when_allowed` when that is not empty.
struct ImplausibleCase {
  std::string from, to, expected;
  std::string when_allowed = "";
};

// `text` with `from` replaced by `to` is refused with a message holding `expected`.
void expect_refused(std::string text, const std::string& from, const std::string& to,
                    const std::string& expected) {
  text.replace(text.find(from), from.size(), to);
  try {
    parse_scene_text(text, "scene.toml");
    ADD_FAILURE() << to << " accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(expected), std::string::npos) << e.what();
  }
}

void expect_implausible(const ImplausibleCase& c) {
  expect_refused(base, c.from, c.to, c.expected);
  std::string text = base;
  text.replace(text.find(c.from), c.from.size(), c.to);
  const std::string allowing = text + "[checks]\nallow_implausible = true\n";
  if (!c.when_allowed.empty()) {
    try {
      parse_scene_text(allowing, "scene.toml");
      ADD_FAILURE() << c.to << " accepted with [checks]";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(c.when_allowed), std::string::npos) << e.what();
    }
    return;
  }
  const Scene allowed = parse_scene_text(allowing, "scene.toml");
  ASSERT_FALSE(allowed.warnings.empty()) << c.to;
  EXPECT_NE(allowed.warnings[0].find("implausible, allowed by [checks]"), std::string::npos)
      << allowed.warnings[0];
}

// Values no granular scene has are typos or unit slips: refused with file, line, key and range,
// unless [checks] allows them; Fr > 1 (centrifuging) warns.
TEST(Plausibility, RefusesAbsurdValuesNamingTheLineAndTheRange) {
  const ImplausibleCase cases[] = {
      {"density = 2460.0", "density = 2.46e33",
       "scene.toml:6: key 'material.density': expected a plausible value in [100, 25000] kg/m^3"},
      {"[gravity]", "[liquid]\nsurface_tension = 1e308\n[gravity]",
       "key 'liquid.surface_tension': expected a plausible value in [0, 2] N/m",
       "key 'liquid.surface_tension': expected the derived bridge overlap"},
      // Its lubrication limit makes the step 0 s: allowed, it still could never finish.
      {"[gravity]", "[liquid]\nviscosity = 1e308\n[gravity]", "key 'liquid.viscosity'",
       "key 'time.duration': expected settle + duration of at most 1e+13 steps"},
      {"[gravity]", "[liquid]\nvolume_fraction = 16\n[gravity]", "key 'liquid.volume_fraction'"},
      {"count = 100\ndiameter = 2.0e-3", "[[particles.list]]\nposition = [0.0, 0.0, 0.003]\nradius = 1e-7",
       "key 'particles.list[0].radius': expected a plausible value in [5e-07, 0.5] m"},
      {"density = 2460.0", "density = 2460.0\nrolling_damping = 1e9",
       "key 'material.rolling_damping': expected a plausible value in [0, 1] of the critical rolling "
       "damping"},
      {"lifters = 4", "lifters = 4\nspeed_rpm = 1.5e10",
       "key 'drum.speed_rpm': expected a speed with omega^2 R / g <= 10 (Fr = sqrt(omega^2 R / g) <= 3.16)"},
      // check printed a Hertz impact at -nan m/s: |g| overflowed to inf. Allowed, the impact
      // speed is still not finite.
      {"acceleration = [0.0, -9.81, 0.0]", "acceleration = [0.0, -1e300, 0.0]",
       "scene.toml:15: key 'gravity.acceleration': expected a plausible value in [0, 1000] m/s^2 in "
       "magnitude, "
       "got 1e+300",
       "scene.toml:15: key 'gravity.acceleration': expected the derived impact speed"},
      // A Hooke spring of 0 N/m: check printed a contact time of inf s.
      {"[time]", "[contact]\nnormal = \"hooke\"\ncharacteristic_velocity = 1e-300\n[time]",
       "key 'contact.characteristic_velocity': expected a plausible value in [0.0001, 1000] m/s, got 1e-300",
       "key 'contact.characteristic_velocity': expected the derived impact overlap"},
  };
  for (const auto& c : cases) expect_implausible(c);
}

// [checks] allow_implausible lets a value through, never a derived number that is not finite:
// check printed a nan impact speed for |g| = 1e300 m/s^2 (the norm overflows; without a drum the
// fall height is 0 and inf x 0 is nan) and an infinite Fr, C_E and impact overlap for 1e300 rpm.
TEST(Plausibility, DerivedNumbersThatAreNotFiniteAreRefusedEvenWhenAllowed) {
  struct Case {
    std::string from, to, expected;
  };
  const std::string explicit_particles =
      "[[particles.list]]\nposition = [0.0, 0.0, 0.0]\nradius = 1e-3\n"
      "[[particles.list]]\nposition = [0.0, 0.003, 0.0]\nradius = 1e-3";
  const Case cases[] = {
      {"acceleration = [0.0, -9.81, 0.0]", "acceleration = [0.0, -1e300, 0.0]",
       "scene.toml:15: key 'gravity.acceleration': expected the derived impact speed (from "
       "gravity.acceleration, drum.speed_rpm, drum.radius and particles.list[].velocity) to be a finite "
       "number, got inf m/s ([checks] allow_implausible does not lift this)"},
      {"lifters = 4", "lifters = 4\nspeed_rpm = 1e300",
       "scene.toml:21: key 'drum.speed_rpm': expected the derived impact overlap"},
  };
  for (const auto& c : cases)
    expect_refused(base + "[checks]\nallow_implausible = true\n", c.from, c.to, c.expected);
  std::string text = base + "[checks]\nallow_implausible = true\n";
  for (const auto& [from, to] :
       {std::pair<std::string, std::string>{"[drum]\nradius = 0.02\ndepth = 0.006\nlifters = 4\n", ""},
        {"count = 100\ndiameter = 2.0e-3", explicit_particles},
        {"-9.81", "-1e300"}})
    text.replace(text.find(from), from.size(), to);
  try {
    parse_scene_text(text, "scene.toml");
    ADD_FAILURE() << "a nan impact speed accepted";
  } catch (const InputError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("key 'gravity.acceleration': expected the derived impact speed"), std::string::npos)
        << msg;
    EXPECT_NE(msg.find("nan m/s"), std::string::npos) << msg;
  }
}

// Given particle and wall velocities had no range: 1e300 m/s gave an infinite impact speed. Up
// to 1000 m/s, a spin up to that speed at the surface of the smallest plausible grain (2e9 rad/s);
// allowed by [checks], a speed whose impact speed overflows is refused all the same, at its line.
TEST(Plausibility, GivenParticleAndWallVelocitiesHaveAPlausibleRange) {
  const auto particle = [](const std::string& key, const std::string& value) {
    return "[[particles.list]]\nposition = [0.0, 0.0, 0.003]\nradius = 1e-3\n" + key + " = " + value;
  };
  const std::string wall = "[[walls]]\nnormal = [0.0, 1.0, 0.0]\npoint = [0.0, -0.019, 0.0]\nvelocity = ";
  const ImplausibleCase cases[] = {
      {"count = 100\ndiameter = 2.0e-3", particle("velocity", "[0.0, -1e300, 0.0]"),
       "scene.toml:14: key 'particles.list[0].velocity': expected a plausible value in [0, 1000] m/s in "
       "magnitude, got 1e+300",
       "scene.toml:14: key 'particles.list[0].velocity': expected the derived impact speed"},
      {"count = 100\ndiameter = 2.0e-3", particle("velocity", "[800.0, 0.0, -800.0]"),
       "key 'particles.list[0].velocity': expected a plausible value in [0, 1000] m/s in magnitude, got "
       "1131.37",
       ""},
      {"count = 100\ndiameter = 2.0e-3", particle("angular_velocity", "[0.0, 0.0, 1e300]"),
       "key 'particles.list[0].angular_velocity': expected a plausible value in [0, 2e+09] rad/s in "
       "magnitude, got 1e+300",
       ""},
      {"[time]", wall + "[0.0, 0.0, 1e300]\n[time]",
       "scene.toml:25: key 'walls[0].velocity': expected a plausible value in [0, 1000] m/s in magnitude, "
       "got "
       "1e+300",
       ""},
  };
  for (const auto& c : cases) expect_implausible(c);
  std::string fast = base;
  fast.replace(fast.find("[time]"), 6, wall + "[0.0, 999.0, 0.0]\n[time]");
  EXPECT_NO_THROW(parse_scene_text(fast, "scene.toml"));
}

// A drum of 1 m x 1 m holds ~1e8 lattice sites; 200 beads take the lowest 200 of them, without
// the others ever being listed (listing them all took 3 GB).
TEST(Packing, AFewBeadsInALargeDrumTakeTheLowestSitesOnly) {
  std::string text = base;
  text.replace(text.find("radius = 0.02"), 13, "radius = 1.0");
  text.replace(text.find("depth = 0.006"), 13, "depth = 1.0");
  text.replace(text.find("count = 100"), 11, "count = 200");
  const Scene s = parse_scene_text(text, "scene.toml");
  PortableRng rng(s.packing->seed);
  const auto beads = generate_packing(*s.packing, *s.drum, rng);
  ASSERT_EQ(beads.size(), 200u);
  double highest = -1.0;
  for (const auto& b : beads) highest = std::max(highest, b.position.y());
  EXPECT_LT(highest, -0.9) << "the lowest sites lie at the bottom of the drum, y near -1 m";
}

// Fr and Bo take the gravity that drives the flow: its part across the drum's axis (z).
TEST(DrumState, TakesTheScenesGravityAcrossTheAxis) {
  const auto with_gravity = [](const std::string& g) {
    std::string text = base;
    text.replace(text.find("acceleration = [0.0, -9.81, 0.0]"), 32, "acceleration = " + g);
    return drum_state(parse_scene_text(text, "scene.toml"));
  };
  const grainbridge::DrumState s = with_gravity("[0.0, -9.81, 0.0]");
  EXPECT_EQ(s.gravity, 9.81);
  EXPECT_EQ(s.drum_radius, 0.02);
  EXPECT_EQ(s.density, 2460.0);
  EXPECT_EQ(with_gravity("[3.0, -4.0, 7.0]").gravity, 5.0);
  EXPECT_EQ(with_gravity("[0.0, 0.0, -9.81]").gravity, 0.0);
  EXPECT_EQ(with_gravity("[0.0, 0.0, 0.0]").gravity, 0.0);
}

TEST(Plausibility, ACentrifugingDrumWarns) {
  std::string text = base;
  text.replace(text.find("lifters = 4"), 11, "lifters = 4\nspeed_rpm = 250.0");  // Fr = 1.4 at R = 20 mm
  const Scene s = parse_scene_text(text, "scene.toml");
  ASSERT_EQ(s.warnings.size(), 1u);
  EXPECT_NE(s.warnings[0].find("the drum centrifuges"), std::string::npos) << s.warnings[0];
  EXPECT_TRUE(parse_scene_text(base, "scene.toml").warnings.empty());
}

TEST(SceneParsing, LiquidTableDefaults) {
  std::string text = base;
  text.replace(text.find("[gravity]"), 9, "[liquid]\n[gravity]");
  const Scene s = parse_scene_text(text, "scene.toml");
  ASSERT_TRUE(s.wet());
  EXPECT_DOUBLE_EQ(s.liquid->properties.surface_tension, 0.073);
  EXPECT_DOUBLE_EQ(s.liquid->properties.min_separation_ratio, 1e-3);
  EXPECT_EQ(s.liquid->friction_normal_force, FrictionNormalForce::contact);
  EXPECT_TRUE(s.drum->walls.wall_bridges);
  EXPECT_FALSE(s.drum->walls.end_plate_bridges);
}

// Without surface tension no bridge forms, so no liquid is needed (a viscous-only liquid); the
// geometric split does not use bridge_share.
TEST(SceneParsing, BridgesNeedLiquidOnlyWithSurfaceTension) {
  for (const char* liquid :
       {"surface_tension = 0.0\nvolume_fraction = 0.0\nviscosity = 1e-3",
        "surface_tension = 0.0\nbridge_share = 0.0", "bridge_volume = \"geometric\"\nbridge_share = 0.0"}) {
    std::string text = base;
    text.replace(text.find("[gravity]"), 9, std::string("[liquid]\n") + liquid + "\n[gravity]");
    EXPECT_NO_THROW(parse_scene_text(text, "scene.toml")) << liquid;
  }
}

// A subnormal volume fraction (1e-320) passed the check for 0: V_b rounded to 0, Willett's
// sqrt(R / V_b) was inf and the force at contact nan. Less than min_volume_fraction (a molecular
// film on the largest plausible grain) is refused with either law, [checks] or not.
TEST(SceneParsing, AVolumeFractionBelowAMolecularFilmIsRefusedEvenWhenAllowed) {
  const auto wet = [](const std::string& fraction, const std::string& law) {
    std::string text = base + "[checks]\nallow_implausible = true\n";
    text.replace(
        text.find("[time]"), 6,
        "[liquid]\nvolume_fraction = " + fraction + "\n[contact]\ncohesion = \"" + law + "\"\n[time]");
    return text;
  };
  for (const char* law : {"willett", "soulie"}) {
    SCOPED_TRACE(law);
    try {
      parse_scene_text(wet("1e-320", law), "scene.toml");
      ADD_FAILURE() << "accepted";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(
                    "scene.toml:23: key 'liquid.volume_fraction': expected a number >= 1e-09 while "
                    "surface_tension > 0: less is not even a molecular film, and leaves no bridge "
                    "(surface_tension = 0 switches the capillary force off), got 9.99989e-321"),
                std::string::npos)
          << e.what();
    }
    const Scene least = parse_scene_text(wet("1e-9", law), "scene.toml");
    EXPECT_EQ(least.liquid->properties.volume_fraction, min_volume_fraction);
    // A subnormal bridge share left V_b = 0 the same way.
    std::string share = wet("0.02", law);
    share.replace(share.find("[contact]"), 9, "bridge_share = 1e-320\n[contact]");
    try {
      parse_scene_text(share, "scene.toml");
      ADD_FAILURE() << "a bridge share of 1e-320 accepted";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("key 'liquid.bridge_share': expected a number in [1e-06, 1] while "
                                           "surface_tension > 0: a capillary bridge needs a volume"),
                std::string::npos)
          << e.what();
    }
    share.replace(share.find("1e-320"), 6, "1e-6");
    EXPECT_EQ(parse_scene_text(share, "scene.toml").liquid->properties.bridge_share, min_bridge_share);
  }
}

TEST(SceneParsing, TheLiggghtsEasoPresetSetsEasosSwitchesAndGivenKeysWin) {
  std::string text = base;
  text.replace(text.find("[gravity]"), 9, "[liquid]\npreset = \"liggghts_easo\"\n[gravity]");
  const Scene easo = parse_scene_text(text, "scene.toml");
  EXPECT_EQ(easo.liquid->preset, "liggghts_easo");
  EXPECT_EQ(easo.liquid->properties.bridge_volume, BridgeVolume::geometric);
  EXPECT_DOUBLE_EQ(easo.liquid->properties.film_thickness_ratio, 0.0);
  EXPECT_EQ(easo.liquid->friction_normal_force, FrictionNormalForce::contact);
  EXPECT_FALSE(easo.drum->walls.wall_bridges);  // wall/gran walls carry no bridge
  EXPECT_FALSE(
      parse_scene_text(text + "\n[[walls]]\nnormal = [0.0, 1.0, 0.0]\n", "scene.toml").planes.at(0).bridges);
  EXPECT_TRUE(
      parse_scene_text(base + "\n[[walls]]\nnormal = [0.0, 1.0, 0.0]\n", "scene.toml").planes.at(0).bridges);
  // check shows what the preset set, and the resolved scene parses back to the same switches.
  const std::string resolved = resolved_toml(easo);
  EXPECT_NE(resolved.find("preset = \"liggghts_easo\"  # sets: bridge_volume = \"geometric\""),
            std::string::npos)
      << resolved;
  EXPECT_NE(resolved.find("bridge_volume = \"geometric\"\n"), std::string::npos) << resolved;
  EXPECT_EQ(parse_scene_text(resolved, "resolved.toml").liquid->properties.bridge_volume,
            BridgeVolume::geometric);
  EXPECT_EQ(resolved_toml(parse_scene_text(resolved, "resolved.toml")), resolved);

  std::string given = base;
  given.replace(given.find("[gravity]"), 9,
                "[liquid]\npreset = \"liggghts_easo\"\nbridge_share = 0.05\n[gravity]");
  given.replace(given.find("lifters = 4"), 11, "lifters = 4\nwall_bridges = true");
  const Scene mixed = parse_scene_text(given, "scene.toml");
  EXPECT_DOUBLE_EQ(mixed.liquid->properties.bridge_share, 0.05);
  EXPECT_EQ(mixed.liquid->properties.bridge_volume,
            BridgeVolume::share);  // a share given means the share rule
  EXPECT_DOUBLE_EQ(mixed.liquid->properties.film_thickness_ratio, 0.0);
  EXPECT_TRUE(mixed.drum->walls.wall_bridges);
  // check and --explain say which of the preset's switches the scene overrode, and only those
  EXPECT_EQ(preset_description(*easo.liquid), liquid_preset("liggghts_easo").summary);
  const std::vector<std::string> overridden = {"bridge_volume", "[drum] wall_bridges"};
  EXPECT_EQ(mixed.liquid->preset_overrides, overridden);
  EXPECT_NE(resolved_toml(mixed).find("; the scene overrides bridge_volume, [drum] wall_bridges\n"),
            std::string::npos)
      << resolved_toml(mixed);
  EXPECT_EQ(resolved_toml(parse_scene_text(resolved_toml(mixed), "resolved.toml")), resolved_toml(mixed));

  std::string unknown = base;
  unknown.replace(unknown.find("[gravity]"), 9, "[liquid]\npreset = \"liggghts\"\n[gravity]");
  try {
    (void)parse_scene_text(unknown, "scene.toml");
    ADD_FAILURE() << "an unknown preset was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("key 'liquid.preset'"), std::string::npos) << e.what();
  }
}

TEST(SceneParsing, ResolvedSceneParsesBackToItself) {
  std::string text = base;
  text.replace(text.find("[gravity]"), 9,
               "[liquid]\nsurface_tension = 0.1\n[[walls]]\nnormal = [0.0, 1.0, 0.0]\n[gravity]");
  const std::string once = resolved_toml(parse_scene_text(text, "scene.toml"));
  const std::string twice = resolved_toml(parse_scene_text(once, "resolved.toml"));
  EXPECT_EQ(once, twice);
  EXPECT_NE(once.find("surface_tension = 0.10000000000000001"), std::string::npos) << once;
}

// /dev/zero would be read for ever; a directory read as empty would say [particles] is missing; a
// symbolic link loop was a filesystem error (exit 1, "run failed").
TEST(SceneParsing, ADeviceOrADirectoryIsNoSceneFile) {
  const std::filesystem::path loop =
      std::filesystem::temp_directory_path() / ("gb_scene_loop_" + std::to_string(::getpid()));
  std::filesystem::remove(loop);
  std::filesystem::create_symlink(loop, loop);
  const std::pair<std::string, std::string> cases[] = {{"/dev/zero", "a device, not a regular file"},
                                                       {"/tmp", "a directory, not a regular file"},
                                                       {loop.string(), "a symbolic link loop"}};
  for (const auto& [path, cause] : cases) {
    try {
      parse_scene(path);
      ADD_FAILURE() << path << " read as a scene";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(path + ": " + cause), std::string::npos) << e.what();
    }
  }
  std::filesystem::remove(loop);
}

TEST(SceneParsing, ANameWithControlCharactersIsWrittenEscaped) {
  std::string text = base;
  text.replace(text.find("name = \"base\""), 13, "name = \"a\\nb\\t\\\"c\\\"\"");
  const Scene s = parse_scene_text(text, "scene.toml");
  ASSERT_EQ(s.name, "a\nb\t\"c\"");
  const std::string resolved = resolved_toml(s);
  EXPECT_NE(resolved.find("name = \"a\\u000ab\\u0009\\\"c\\\"\"\n"), std::string::npos) << resolved;
  EXPECT_EQ(parse_scene_text(resolved, "resolved.toml").name, s.name);
}

}  // namespace
}  // namespace grainbridge::dem
