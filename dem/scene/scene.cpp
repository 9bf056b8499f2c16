#include "dem/scene/scene.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>
#include <optional>
#include <sstream>
#include <stdexcept>

#include "common/error.hpp"
#include "common/scales.hpp"
#include "common/toml_input.hpp"
#include "dem/contact/hertz_mindlin.hpp"
#include "dem/contact/lubrication.hpp"
#include "dem/scene/overlap_guard.hpp"
#include "dem/scene/packing.hpp"
#include "dem/scene/plausibility.hpp"

namespace grainbridge::dem {

namespace {

Material parse_material(const TomlTable& t) {
  Material m;
  m.youngs_modulus = t.number("youngs_modulus", m.youngs_modulus, Bounds::positive());
  m.poisson_ratio = t.number("poisson_ratio", m.poisson_ratio, Bounds::open(-1.0, 0.5));
  m.density = t.number("density", m.density, Bounds::positive());
  m.restitution = t.number("restitution", m.restitution, Bounds::open_closed(0.0, 1.0));
  m.sliding_friction = t.number("sliding_friction", m.sliding_friction, Bounds::non_negative());
  m.rolling_friction = t.number("rolling_friction", m.rolling_friction, Bounds::non_negative());
  const std::string model = t.choice("rolling_model", "epsd2", {"epsd2", "epsd", "none"});
  m.rolling_model = model == "epsd"   ? RollingModel::epsd
                    : model == "none" ? RollingModel::none
                                      : RollingModel::epsd2;
  m.rolling_damping = t.number("rolling_damping", m.rolling_damping, Bounds::non_negative());
  t.finish();
  return m;
}

void parse_particles(const TomlTable& t, Scene& s) {
  const auto list = t.array_of_tables("list");
  const bool generated = t.has("count");
  if (generated && !list.empty())
    t.fail("list", "either 'count' (a generated packing) or [[particles.list]], not both");
  if (!generated && list.empty())
    t.fail("count",
           "'count' (a generated packing) or a non-empty [[particles.list]]: the scene has no particles");
  if (generated) {
    GeneratedPacking g;
    g.count = t.integer("count", 0, 1, 100'000'000);
    g.diameter = t.number("diameter", g.diameter, Bounds::positive());
    g.size_spread = t.number("size_spread", g.size_spread, Bounds{0.0, 1.0, false, true});
    g.seed = static_cast<std::uint64_t>(t.integer("seed", 1, 0, std::numeric_limits<std::int64_t>::max()));
    s.packing = g;
  }
  for (const TomlTable& p : list) {
    ExplicitParticle e;
    e.position = p.required_vector3("position");
    e.velocity = p.vector3("velocity", Vec3::Zero());
    e.angular_velocity = p.vector3("angular_velocity", Vec3::Zero());
    e.radius = p.required_number("radius", Bounds::positive());
    e.fixed = p.boolean("fixed", false);
    p.finish();
    s.particles.push_back(e);
  }
  t.finish();
}

}  // namespace

LiquidPreset liquid_preset(const std::string& name) {
  if (name == "none") return {};
  if (name == "liggghts_easo")
    // easo splits the liquid geometrically (0.0670 of each grain's liquid for equal spheres); a
    // bridge is born on contact; the caps see the contact force; wall/gran walls carry no bridge
    // unless their model names the cohesion.
    return {
        BridgeVolume::geometric, 0.0, FrictionNormalForce::contact, false,
        "bridge_volume = \"geometric\", film_thickness_ratio = 0 (born on contact), friction_normal_force = "
        "\"contact\", [drum] wall_bridges = false, [[walls]] bridges = false"};
  throw std::out_of_range("unknown liquid preset " + name);
}

std::string preset_description(const LiquidSettings& l) {
  std::string text = liquid_preset(l.preset).summary;
  if (l.preset_overrides.empty()) return text;
  text += "; the scene overrides";
  for (std::size_t k = 0; k < l.preset_overrides.size(); ++k)
    text += (k ? ", " : " ") + l.preset_overrides[k];
  return text;
}

namespace {

// Soulie's law takes log V_b and Willett's sqrt(R / V_b): with surface tension, a bridge of no
// liquid makes the first contact's force non-finite, and so does one of a subnormal volume
// fraction (1e-320: V_b rounds to 0). Not lifted by [checks].
void check_bridge_liquid(const TomlTable& t, const LiquidProperties& p) {
  if (p.surface_tension == 0.0) return;
  const auto refuse = [&](const char* key, const Bounds& bounds, const char* why, double got) {
    t.fail(key, bounds.describe() + " while surface_tension > 0: " + why +
                    " (surface_tension = 0 switches the capillary force off), got " + format_number(got));
  };
  if (const Bounds least{min_volume_fraction, std::numeric_limits<double>::infinity()};
      !least.contains(p.volume_fraction))
    refuse("volume_fraction", least, "less is not even a molecular film, and leaves no bridge",
           p.volume_fraction);
  if (const Bounds least{min_bridge_share, 1.0};
      p.bridge_volume == BridgeVolume::share && !least.contains(p.bridge_share))
    refuse("bridge_share", least, "a capillary bridge needs a volume", p.bridge_share);
}

LiquidSettings parse_liquid(const TomlTable& t) {
  LiquidSettings l;
  LiquidProperties& p = l.properties;
  l.preset = t.choice("preset", "none", {"none", "liggghts_easo"});
  const LiquidPreset preset = liquid_preset(l.preset);
  p.film_thickness_ratio = preset.film_thickness_ratio;
  p.surface_tension = t.number("surface_tension", 0.073, Bounds::non_negative());
  l.contact_angle_deg = t.number("contact_angle_deg", 0.0, grainbridge::contact_angle_deg_bounds);
  p.contact_angle = l.contact_angle_deg * std::numbers::pi / 180.0;
  p.volume_fraction = t.number("volume_fraction", p.volume_fraction, Bounds::non_negative());
  const bool share_given = t.has("bridge_share");
  p.bridge_share = t.number("bridge_share", p.bridge_share, Bounds::closed(0.0, 1.0));
  const std::string volume_default =
      preset.bridge_volume == BridgeVolume::geometric && !share_given ? "geometric" : "share";
  p.bridge_volume = t.choice("bridge_volume", volume_default, {"share", "geometric"}) == "geometric"
                        ? BridgeVolume::geometric
                        : BridgeVolume::share;
  p.film_thickness_ratio = t.number("film_thickness_ratio", p.film_thickness_ratio, Bounds::non_negative());
  p.viscosity = t.number("viscosity", 0.0, Bounds::non_negative());
  p.min_separation_ratio = t.number("min_separation_ratio", p.min_separation_ratio, Bounds::positive());
  const std::string cap = preset.friction_normal_force == FrictionNormalForce::contact ? "contact" : "total";
  l.friction_normal_force = t.choice("friction_normal_force", cap, {"total", "contact"}) == "contact"
                                ? FrictionNormalForce::contact
                                : FrictionNormalForce::total;
  t.finish();
  check_bridge_liquid(t, p);
  if (l.preset != "none") {
    if (p.bridge_volume != preset.bridge_volume) l.preset_overrides.push_back("bridge_volume");
    if (p.film_thickness_ratio != preset.film_thickness_ratio)
      l.preset_overrides.push_back("film_thickness_ratio");
    if (l.friction_normal_force != preset.friction_normal_force)
      l.preset_overrides.push_back("friction_normal_force");
  }
  return l;
}

ContactSettings parse_contact(const TomlTable& t) {
  ContactSettings c;
  c.normal =
      t.choice("normal", "hertz", {"hertz", "hooke"}) == "hooke" ? NormalModel::hooke : NormalModel::hertz;
  const bool stiffness = t.has("stiffness"), velocity = t.has("characteristic_velocity");
  if (c.normal == NormalModel::hertz && (stiffness || velocity))
    t.fail(stiffness ? "stiffness" : "characteristic_velocity",
           "no Hooke parameter with normal = \"hertz\" (set normal = \"hooke\")");
  if (c.normal == NormalModel::hooke && stiffness == velocity)
    t.fail(stiffness ? "characteristic_velocity" : "normal",
           "normal = \"hooke\" with exactly one of stiffness (k_n, N/m) and characteristic_velocity (m/s)");
  c.stiffness = t.number("stiffness", 0.0, Bounds::positive());
  c.characteristic_velocity = t.number("characteristic_velocity", 0.0, Bounds::positive());
  c.cohesion = t.choice("cohesion", "soulie", {"soulie", "willett"}) == "willett" ? CohesionModel::willett
                                                                                  : CohesionModel::soulie;
  t.finish();
  return c;
}

DrumSettings parse_drum(const TomlTable& t, bool wall_bridges_default) {
  DrumSettings d;
  DrumWalls& w = d.walls;
  w.radius = t.required_number("radius", Bounds::positive());
  w.depth = t.required_number("depth", Bounds::positive());
  d.speed_rpm = t.number("speed_rpm", d.speed_rpm, Bounds::any());
  w.lifters = static_cast<int>(t.integer("lifters", 0, 0, 1000));
  w.lifter_diameter = t.number("lifter_diameter", w.lifters > 0 ? 2.0e-3 : 0.0, Bounds::non_negative());
  if (w.lifter_diameter >= w.radius) t.fail("lifter_diameter", "a diameter smaller than the drum radius");
  w.end_plates = t.boolean("end_plates", true);
  w.wall_bridges = t.boolean("wall_bridges", wall_bridges_default);
  w.end_plate_bridges = t.boolean("end_plate_bridges", false);
  t.finish();
  return d;
}

PlaneWall parse_wall(const TomlTable& t, bool bridges_default) {
  t.choice("type", "plane", {"plane"});
  PlaneWall w;
  w.point = t.vector3("point", Vec3::Zero());
  const Vec3 n = t.required_vector3("normal");
  if (!(n.norm() > 0.0)) t.fail("normal", "a non-zero vector");
  w.normal = n.normalized();
  w.velocity = t.vector3("velocity", Vec3::Zero());
  w.bridges = t.boolean("bridges", bridges_default);
  t.finish();
  return w;
}

void parse_time(const TomlTable& t, Scene& s) {
  s.time.step = t.number_or_auto("step", std::nullopt, Bounds::positive());
  s.time.rayleigh_fraction = t.number("rayleigh_fraction", s.time.rayleigh_fraction,
                                      Bounds::open_closed(0.0, max_rayleigh_fraction));
  s.time.settle = t.number("settle", s.time.settle, Bounds::non_negative());
  s.time.duration = t.number("duration", s.time.duration, Bounds::non_negative());
  t.finish();
}

void parse_output(const TomlTable& t, Scene& s) {
  s.output.directory = t.string("directory", "out/" + s.name);
  s.output.snapshot_interval = t.number("snapshot_interval", s.output.snapshot_interval, Bounds::positive());
  s.output.vtk = t.boolean("vtk", s.output.vtk);
  if (t.has("vtk_interval")) s.output.vtk_interval = t.number("vtk_interval", 0.0, Bounds::positive());
  if (t.has("contact_interval"))
    s.output.contact_interval = t.number("contact_interval", 0.0, Bounds::positive());
  s.output.checkpoint_interval =
      t.number("checkpoint_interval", s.output.checkpoint_interval, Bounds::positive());
  t.finish();
}

template <class F>
void with_table(const TomlTable& root, std::string_view key, F&& f) {
  if (auto t = root.table(key)) f(*t);
}

// Checks that need several tables at once.
void check_consistency(const TomlTable& root, const Scene& s) {
  if (s.packing && !s.drum) root.fail("particles.count", "a [drum] to fill (a generated packing needs one)");
  if (s.packing) {
    const auto count = static_cast<std::size_t>(s.packing->count);
    const double d_max = s.packing->diameter * (1.0 + s.packing->size_spread);
    const std::size_t capacity = packing_sites(*s.drum, d_max, count).size();
    if (capacity == 0)  // not one fits: the count is not what to change
      root.table("particles")
          ->fail("diameter",
                 "a diameter whose largest particle, d (1 + size_spread) = " + format_number(d_max) +
                     " m, fits in the drum; " + packing_obstacle(*s.drum, d_max));
    if (capacity < count)  // then every site of the drum was counted
      root.table("particles")
          ->fail("count", "at most " + std::to_string(capacity) +
                              " particles, the most that fit without overlap inside this drum");
  }
  if (s.drum) {
    const Walls walls(s.drum->walls, {});
    for (std::size_t k = 0; k < s.particles.size(); ++k)
      if (walls.outside(s.particles[k].position, WallState{}))
        root.fail("particles", "particle " + std::to_string(k) + " to lie inside the drum");
  }
  // An explicit step above a stability limit is refused: "a step <before><limit><after>, got <step>".
  const auto refuse_step_above = [&](double limit, const std::string& before, const std::string& after) {
    if (!s.time.step || !(*s.time.step > limit)) return;
    std::ostringstream msg;
    msg << "a step " << before << limit << after << ", got " << *s.time.step;
    root.table("time")->fail("step", msg.str());
  };
  std::ostringstream fraction;
  fraction << max_rayleigh_fraction;
  const std::string at_most = "of at most " + fraction.str() + " ";
  refuse_step_above(max_rayleigh_fraction * s.rayleigh_time(), at_most + "Rayleigh times (",
                    " s for the smallest particle; explicit integration of Hertz contacts is unstable beyond "
                    "that)");
  refuse_step_above(max_rayleigh_fraction * s.hooke_time_limit(),
                    at_most + "sqrt(m*/k_n) of the Hooke spring (", " s for the smallest particle)");
  refuse_step_above(s.lubrication_time_limit(), "below the lubrication stability limit ",
                    " s (2 m*/c at the minimum gap; the viscous damper creates energy beyond it)");
  refuse_step_above(
      s.rolling_time_limit(), "below the rolling stability limit ",
      " s (EPSD's rolling spring and damper, (sqrt(1 + zeta^2) - zeta) / omega_r for the smallest "
      "particle; the rolling torque creates energy beyond it)");
  if (const double steps = (s.time.settle + s.time.duration) / s.time_step(); !(steps <= max_steps)) {
    std::ostringstream msg;
    msg << "settle + duration of at most " << max_steps << " steps (" << max_steps * s.time_step()
        << " s at the step of " << s.time_step() << " s), got " << steps << " steps";
    if (const auto t = root.table("time"))
      t->fail(s.time.duration >= s.time.settle ? "duration" : "settle", msg.str());
    root.fail("time", msg.str());  // the defaults, with an automatic step of an implausible material
  }
}

// A number derived from the scene that check prints and run uses, and the keys it comes from.
struct DerivedNumber {
  const char* name;
  double value;
  const char* unit;
  std::vector<const char*> keys;
};

// The numbers check prints and run relies on must be finite. [checks] allow_implausible lets values
// through from which they overflow (|g| = 1e300 m/s^2 gave a nan impact speed); this check it does
// not lift. The error stands at the first of the number's keys that [checks] let through, if any.
void check_derived_finite(const TomlTable& root, const Scene& s) {
  const std::vector<const char*> grains = {"particles.diameter", "particles.list[].radius",
                                           "material.density", "material.youngs_modulus"};
  const auto with = [](std::vector<const char*> keys, const std::vector<const char*>& more) {
    keys.insert(keys.end(), more.begin(), more.end());
    return keys;
  };
  const std::vector<const char*> impact = {"gravity.acceleration", "drum.speed_rpm", "drum.radius",
                                           "particles.list[].velocity"};
  const std::vector<const char*> hooke = {"contact.stiffness", "contact.characteristic_velocity"};
  const auto overlap = expected_overlap(s);
  std::vector<DerivedNumber> derived = {
      {"Rayleigh time", s.rayleigh_time(), "s", grains},
      {"time step", s.time_step(), "s",
       with(with(grains, hooke), {"liquid.viscosity", "material.rolling_friction", "material.rolling_damping",
                                  "walls_material.rolling_friction", "walls_material.rolling_damping"})},
      {"impact speed", overlap.impact_speed, "m/s", impact},
      {"impact overlap", overlap.impact_ratio, "of the radius",
       with(with(impact, grains), with(hooke, {"walls_material.youngs_modulus", "walls_material.density"}))},
      {"bridge overlap", overlap.bridge_ratio, "of the radius",
       with(with({"liquid.surface_tension"}, grains), hooke)},
  };
  if (s.contact.normal == NormalModel::hooke)
    derived.push_back({"Hooke contact time", s.hooke_time_limit(), "s", with(hooke, grains)});
  if (const grainbridge::DrumState state = drum_state(s); s.drum && state.gravity > 0.0) {
    const auto n = grainbridge::dimensionless_numbers(state);
    const std::vector<const char*> froude = {"gravity.acceleration", "drum.speed_rpm", "drum.radius"};
    const std::vector<const char*> bond = with({"liquid.surface_tension", "gravity.acceleration"}, grains);
    derived.push_back({"Fr", n.Fr, "", froude});
    derived.push_back({"Bo", n.Bo, "", bond});
    derived.push_back({"C_E", n.C_E, "", with(bond, froude)});
    if (state.surface_tension > 0.0)  // dry, We is infinite by definition
      derived.push_back(
          {"We", n.We, "", with({"liquid.surface_tension", "drum.speed_rpm", "drum.radius"}, grains)});
  }
  for (const DerivedNumber& d : derived) {
    if (std::isfinite(d.value)) continue;
    std::string from;
    for (std::size_t k = 0; k < d.keys.size(); ++k)
      from += (k == 0 ? "" : k + 1 == d.keys.size() ? " and " : ", ") + std::string(d.keys[k]);
    std::optional<std::string> where;
    for (const char* key : d.keys)
      if (!where) where = allowed_implausible_at(s.warnings, key);
    const std::string expected = "the derived " + std::string(d.name) + " (from " + from + ") to be " +
                                 Bounds::any().describe() + ", got " + format_number(d.value) +
                                 (*d.unit ? " " : "") + d.unit +
                                 " ([checks] allow_implausible does not lift this)";
    if (where) throw InputError(*where + ": expected " + expected);
    const auto table = [](std::string_view key) { return std::string(key.substr(0, key.find('.'))); };
    const auto given = std::ranges::find_if(d.keys, [&](const char* key) { return root.has(table(key)); });
    root.fail(table(given == d.keys.end() ? d.keys.front() : *given), expected);
  }
}

Scene parse_document(const TomlDocument& doc, const std::string& source) {
  const TomlTable root = doc.root();
  Scene s;
  s.source = source;
  s.name = root.string("name", std::filesystem::path(source).stem().string());
  // The name labels the run and makes its default directory out/NAME, which must stay in out/.
  if (s.name.empty() || s.name == "." || s.name == ".." || s.name.find('/') != std::string::npos)
    root.fail("name",
              "a name without '/' that is not empty, \".\" or \"..\" (the default output "
              "directory is out/NAME; [output] directory sets another)");
  if (auto t = root.table("material")) s.material = parse_material(*t);
  if (auto t = root.table("walls_material")) s.walls_material = parse_material(*t);
  with_table(root, "contact", [&](const TomlTable& t) { s.contact = parse_contact(t); });
  if (auto t = root.table("particles"))
    parse_particles(*t, s);
  else
    root.fail("particles", "a [particles] table (a generated packing or an explicit list)");
  with_table(root, "liquid", [&](const TomlTable& t) {
    s.liquid = parse_liquid(t);
    s.liquid->properties.law = s.contact.cohesion;
  });
  with_table(root, "gravity", [&](const TomlTable& t) {
    s.gravity = t.vector3("acceleration", Vec3(0.0, -9.81, 0.0));
    t.finish();
  });
  const bool wall_bridges_default = liquid_preset(s.liquid ? s.liquid->preset : "none").wall_bridges;
  with_table(root, "drum", [&](const TomlTable& t) { s.drum = parse_drum(t, wall_bridges_default); });
  if (s.liquid && s.liquid->preset != "none" && s.drum && s.drum->walls.wall_bridges != wall_bridges_default)
    s.liquid->preset_overrides.push_back("[drum] wall_bridges");
  for (const TomlTable& t : root.array_of_tables("walls"))
    s.planes.push_back(parse_wall(t, wall_bridges_default));
  with_table(root, "time", [&](const TomlTable& t) { parse_time(t, s); });
  with_table(root, "guard", [&](const TomlTable& t) {
    s.max_overlap_ratio_given = t.has("max_overlap_ratio");
    s.max_overlap_ratio = t.number("max_overlap_ratio", s.max_overlap_ratio, Bounds::open_closed(0.0, 1.0));
    t.finish();
  });
  with_table(root, "neighbour", [&](const TomlTable& t) {
    if (t.has("skin")) s.skin = t.number("skin", 0.0, Bounds::positive());
    if (t.has("bin_size")) s.bin_size = t.number("bin_size", 0.0, Bounds::positive());
    s.spatial_sort = t.boolean("sort", s.spatial_sort);
    t.finish();
  });
  s.output.directory = "out/" + s.name;
  with_table(root, "output", [&](const TomlTable& t) { parse_output(t, s); });
  with_table(root, "checks", [&](const TomlTable& t) {
    s.allow_implausible = t.boolean("allow_implausible", false);
    t.finish();
  });
  root.finish();
  s.warnings = check_plausible(root, s, s.allow_implausible);  // first: an absurd value explains what follows
  check_consistency(root, s);
  check_derived_finite(root, s);
  if (!s.max_overlap_ratio_given) s.max_overlap_ratio = expected_overlap(s).limit;
  if (const auto capped = capped_overlap_guard(s)) s.warnings.push_back(source + ": " + *capped);
  return s;
}

std::string number_text(double x) {
  std::ostringstream out;
  out.precision(17);
  out << x;
  std::string s = out.str();
  if (s.find_first_of(".eEn") == std::string::npos) s += ".0";
  return s;
}

std::string vector_text(const Vec3& v) {
  return "[" + number_text(v.x()) + ", " + number_text(v.y()) + ", " + number_text(v.z()) + "]";
}

std::string quoted(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') {
      out += '\\';
      out += c;
    } else if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) {  // a control character: \uXXXX
      char escaped[8];
      std::snprintf(escaped, sizeof escaped, "\\u%04x", static_cast<unsigned>(static_cast<unsigned char>(c)));
      out += escaped;
    } else {
      out += c;
    }
  }
  return out + "\"";
}

void write_material(std::ostream& out, const std::string& table, const Material& m) {
  out << "\n[" << table << "]\n"
      << "youngs_modulus = " << number_text(m.youngs_modulus) << "\n"
      << "poisson_ratio = " << number_text(m.poisson_ratio) << "\n"
      << "density = " << number_text(m.density) << "\n"
      << "restitution = " << number_text(m.restitution) << "\n"
      << "sliding_friction = " << number_text(m.sliding_friction) << "\n"
      << "rolling_friction = " << number_text(m.rolling_friction) << "\n"
      << "rolling_model = " << quoted(std::string(rolling_model_name(m.rolling_model))) << "\n"
      << "rolling_damping = " << number_text(m.rolling_damping) << "\n";
}

void write_particles(std::ostream& out, const Scene& s) {
  out << "\n[particles]\n";
  if (s.packing)
    out << "count = " << s.packing->count << "\ndiameter = " << number_text(s.packing->diameter)
        << "\nsize_spread = " << number_text(s.packing->size_spread) << "\nseed = " << s.packing->seed
        << "\n";
  for (const ExplicitParticle& p : s.particles)
    out << "\n[[particles.list]]\nposition = " << vector_text(p.position)
        << "\nvelocity = " << vector_text(p.velocity)
        << "\nangular_velocity = " << vector_text(p.angular_velocity)
        << "\nradius = " << number_text(p.radius) << "\nfixed = " << (p.fixed ? "true" : "false") << "\n";
}

void write_liquid(std::ostream& out, const LiquidSettings& l) {
  const LiquidProperties& p = l.properties;
  out << "\n[liquid]\n";
  if (l.preset != "none") out << "preset = \"" << l.preset << "\"  # sets: " << preset_description(l) << "\n";
  out << "surface_tension = " << number_text(p.surface_tension)
      << "\ncontact_angle_deg = " << number_text(l.contact_angle_deg)
      << "\nvolume_fraction = " << number_text(p.volume_fraction)
      << "\nbridge_share = " << number_text(p.bridge_share)
      << "\nbridge_volume = " << (p.bridge_volume == BridgeVolume::geometric ? "\"geometric\"" : "\"share\"")
      << "\nfilm_thickness_ratio = " << number_text(p.film_thickness_ratio)
      << "\nviscosity = " << number_text(p.viscosity)
      << "\nmin_separation_ratio = " << number_text(p.min_separation_ratio) << "\nfriction_normal_force = "
      << (l.friction_normal_force == FrictionNormalForce::total ? "\"total\"" : "\"contact\"") << "\n";
}

void write_contact(std::ostream& out, const ContactSettings& c) {
  out << "\n[contact]\nnormal = " << quoted(std::string(normal_model_name(c.normal))) << "\n";
  if (c.stiffness > 0.0) out << "stiffness = " << number_text(c.stiffness) << "\n";
  if (c.characteristic_velocity > 0.0)
    out << "characteristic_velocity = " << number_text(c.characteristic_velocity) << "\n";
  out << "cohesion = " << quoted(std::string(cohesion_model_name(c.cohesion))) << "\n";
}

void write_drum(std::ostream& out, const DrumSettings& d) {
  const DrumWalls& w = d.walls;
  out << "\n[drum]\nradius = " << number_text(w.radius) << "\ndepth = " << number_text(w.depth)
      << "\nspeed_rpm = " << number_text(d.speed_rpm) << "\nlifters = " << w.lifters
      << "\nlifter_diameter = " << number_text(w.lifter_diameter) << "\nend_plates = " << std::boolalpha
      << w.end_plates << "\nwall_bridges = " << w.wall_bridges
      << "\nend_plate_bridges = " << w.end_plate_bridges << "\n";
}

}  // namespace

double Scene::mean_diameter() const {
  if (packing) return packing->diameter;
  double sum = 0.0;
  for (const auto& p : particles) sum += 2.0 * p.radius;
  return particles.empty() ? 0.0 : sum / static_cast<double>(particles.size());
}

double Scene::solid_volume() const {
  if (packing) {
    const double d = packing->diameter, s = packing->size_spread;
    return static_cast<double>(packing->count) * std::numbers::pi / 6.0 * d * d * d * (1.0 + s * s);
  }
  double v = 0.0;
  for (const auto& p : particles) v += 4.0 / 3.0 * std::numbers::pi * p.radius * p.radius * p.radius;
  return v;
}

double Scene::min_radius() const {
  if (packing) return 0.5 * packing->diameter * (1.0 - packing->size_spread);
  double r = std::numeric_limits<double>::infinity();
  for (const auto& p : particles) r = std::min(r, p.radius);
  return r;
}

double Scene::max_radius() const {
  if (packing) return 0.5 * packing->diameter * (1.0 + packing->size_spread);
  double r = 0.0;
  for (const auto& p : particles) r = std::max(r, p.radius);
  return r;
}

double Scene::drum_omega() const { return drum ? rpm_to_rad_per_s(drum->speed_rpm) : 0.0; }
double Scene::neighbour_skin() const { return skin ? *skin : 0.1 * mean_diameter(); }
double Scene::rayleigh_time() const { return dem::rayleigh_time(min_radius(), material); }
double Scene::lubrication_time_limit() const {
  if (!liquid || liquid->properties.viscosity <= 0.0) return std::numeric_limits<double>::infinity();
  // The smallest particle sets the limit; check its pair with an equal particle and with a wall.
  const double r = min_radius();
  const double m = 4.0 / 3.0 * std::numbers::pi * r * r * r * material.density;
  return std::min(lubrication_critical_time_step(0.5 * r, 0.5 * m, liquid->properties),
                  lubrication_critical_time_step(r, m, liquid->properties));
}

ContactParameters Scene::contact_parameters_with(const Material& other) const {
  ContactParameters p = contact_parameters(material, other);
  p.normal = contact.normal;
  p.hooke_stiffness = contact.stiffness;
  p.characteristic_velocity = contact.characteristic_velocity;
  return p;
}

double Scene::hooke_time_limit() const {
  if (contact.normal != NormalModel::hooke) return std::numeric_limits<double>::infinity();
  const double r = min_radius();
  const double m = 4.0 / 3.0 * std::numbers::pi * r * r * r * material.density;
  auto limit = [&](const Material& other, double r_eff, double m_eff) {
    return std::sqrt(m_eff / hooke_stiffness(r_eff, m_eff, contact_parameters_with(other)));
  };
  return std::min(limit(material, 0.5 * r, 0.5 * m), limit(wall_material(), r, m));
}

double Scene::rolling_time_limit() const {
  constexpr double infinite = std::numeric_limits<double>::infinity();
  if (material.rolling_model != RollingModel::epsd || !(material.rolling_friction > 0.0)) return infinite;
  const double r = min_radius();
  const double m = 4.0 / 3.0 * std::numbers::pi * r * r * r * material.density;
  const double spin = 0.4 * m * r * r;  // the particle's moment of inertia
  // k_r = 2.25 mu_r^2 R*^2 k_n turns the relative rotation, of inertia `inertia`, at
  // omega_r = sqrt(k_r / inertia); the damper 2 eta_r sqrt(I_r k_r) takes its I_r from the kernel, so
  // its damping ratio is zeta = eta_r sqrt(I_r / inertia). Velocity Verlet with the damper on the
  // half-step rate is stable for omega_r dt < 2 (sqrt(1 + zeta^2) - zeta); the limit is half that,
  // (sqrt(1 + zeta^2) - zeta) / omega_r, as sqrt(m*/k_n) is half of the Hooke spring's 2 / omega_n.
  // Hertz's k_n follows the overlap, k_r with it: omega_r / omega_n = sqrt(2.25 mu_r^2 R*^2 m* /
  // inertia) at any overlap, so the rolling spring is held where the Rayleigh time holds the normal
  // one, at t_R omega_n / omega_r; Hooke's k_n is fixed and gives omega_r itself.
  auto limit = [&](const Material& other, double r_eff, double m_eff, double inertia, double damper_inertia) {
    const ContactParameters p = contact_parameters_with(other);
    if (!(p.rolling_friction > 0.0)) return infinite;
    const double stiffness_ratio =
        2.25 * p.rolling_friction * p.rolling_friction * r_eff * r_eff;  // k_r / k_n
    const double zeta = p.rolling_damping * std::sqrt(damper_inertia / inertia);
    const double normal = contact.normal == NormalModel::hooke
                              ? std::sqrt(m_eff / hooke_stiffness(r_eff, m_eff, p))  // 1 / omega_n
                              : rayleigh_time();
    return normal * std::sqrt(inertia / (stiffness_ratio * m_eff)) / (std::hypot(1.0, zeta) + zeta);
  };
  // An equal pair turns against each other (inertia I/2, I_r = rolling_inertia); on a wall the
  // particle alone (I, I_r = 1.4 m r^2 as the wall contacts take it).
  return std::min(limit(material, 0.5 * r, 0.5 * m, 0.5 * spin, rolling_inertia(m, r, m, r)),
                  limit(wall_material(), r, m, spin, 1.4 * m * r * r));
}

StepLimit Scene::step_limit() const {
  StepLimit shortest{StepLimit::Kind::rayleigh, rayleigh_time()};
  for (const StepLimit& l : {StepLimit{StepLimit::Kind::lubrication, lubrication_time_limit()},
                             StepLimit{StepLimit::Kind::hooke, hooke_time_limit()},
                             StepLimit{StepLimit::Kind::rolling, rolling_time_limit()}})
    if (l.value < shortest.value) shortest = l;
  return shortest;
}

double Scene::time_step() const {
  if (time.step) return *time.step;
  return time.rayleigh_fraction * step_limit().value;
}

std::string describe_time_step(const Scene& s) {
  if (s.time.step) return "given in [time] step";
  const StepLimit l = s.step_limit();
  std::ostringstream out;
  out << s.time.rayleigh_fraction << " (rayleigh_fraction) x the ";
  switch (l.kind) {
    case StepLimit::Kind::rayleigh:
      out << "Rayleigh time";
      return out.str();
    case StepLimit::Kind::lubrication:
      out << "lubrication limit " << l.value << " s (2 m*/c of the viscous damper at the minimum gap)";
      break;
    case StepLimit::Kind::hooke:
      out << "Hooke limit " << l.value << " s (sqrt(m*/k_n) of the stiffest Hooke contact)";
      break;
    case StepLimit::Kind::rolling:
      out << "rolling limit " << l.value
          << " s (EPSD's rolling spring and damper, (sqrt(1 + zeta^2) - zeta) / omega_r)";
      break;
  }
  out << ", shorter than the Rayleigh time";
  return out.str();
}

Scene parse_scene(const std::filesystem::path& path) {
  return parse_document(TomlDocument::load(path), path.string());
}

Scene parse_scene_text(const std::string& text, const std::string& name) {
  return parse_document(TomlDocument::parse(text, name), name);
}

grainbridge::DrumState drum_state(const Scene& scene) {
  grainbridge::DrumState s;
  if (scene.drum) {
    s.omega_rpm = std::abs(scene.drum->speed_rpm);
    s.drum_radius = scene.drum->walls.radius;
  }
  s.surface_tension = scene.liquid ? scene.liquid->properties.surface_tension : 0.0;
  s.contact_angle_deg = scene.liquid ? scene.liquid->contact_angle_deg : 0.0;
  s.particle_radius = 0.5 * scene.mean_diameter();
  s.density = scene.material.density;
  s.gravity = std::hypot(scene.gravity.x(), scene.gravity.y());
  return s;
}

std::string resolved_toml(const Scene& s) {
  std::ostringstream out;
  out << "# resolved scene: every default written out\nname = " << quoted(s.name) << "\n";
  write_material(out, "material", s.material);
  if (s.walls_material) write_material(out, "walls_material", *s.walls_material);
  write_contact(out, s.contact);
  write_particles(out, s);
  if (s.liquid) write_liquid(out, *s.liquid);
  if (s.gravity != Vec3::Zero()) out << "\n[gravity]\nacceleration = " << vector_text(s.gravity) << "\n";
  if (s.drum) write_drum(out, *s.drum);
  for (const PlaneWall& w : s.planes)
    out << "\n[[walls]]\ntype = \"plane\"\npoint = " << vector_text(w.point)
        << "\nnormal = " << vector_text(w.normal) << "\nvelocity = " << vector_text(w.velocity)
        << "\nbridges = " << (w.bridges ? "true" : "false") << "\n";
  out << "\n[time]\nstep = " << (s.time.step ? number_text(*s.time.step) : "\"auto\"")
      << "\nrayleigh_fraction = " << number_text(s.time.rayleigh_fraction)
      << "\nsettle = " << number_text(s.time.settle) << "\nduration = " << number_text(s.time.duration)
      << "\n";
  out << "\n[guard]\nmax_overlap_ratio = " << number_text(s.max_overlap_ratio) << "\n";
  if (s.allow_implausible) out << "\n[checks]\nallow_implausible = true\n";
  out << "\n[neighbour]\nskin = " << number_text(s.neighbour_skin()) << "\n";
  if (s.bin_size) out << "bin_size = " << number_text(*s.bin_size) << "\n";
  if (s.spatial_sort) out << "sort = true\n";
  out << "\n[output]\ndirectory = " << quoted(s.output.directory)
      << "\nsnapshot_interval = " << number_text(s.output.snapshot_interval) << "\nvtk = " << std::boolalpha
      << s.output.vtk
      << "\nvtk_interval = " << number_text(s.output.vtk_interval.value_or(s.output.snapshot_interval))
      << "\ncontact_interval = "
      << number_text(s.output.contact_interval.value_or(s.output.snapshot_interval))
      << "\ncheckpoint_interval = " << number_text(s.output.checkpoint_interval) << "\n";
  return out.str();
}

namespace {

// The keys behind restart_may_change_text(); time.step and rayleigh_fraction may be spelt another
// way as long as the step itself stays, which read_checkpoint checks.
bool restart_may_change(const std::string& key) {
  static const char* const tables[] = {"liquid.", "output.", "guard.", "checks.", "neighbour."};
  static const char* const keys[] = {"name",        "contact.cohesion", "time.duration",
                                     "time.settle", "time.step",        "time.rayleigh_fraction"};
  return std::ranges::any_of(tables, [&](const char* t) { return key.starts_with(t); }) ||
         std::ranges::any_of(keys, [&](const char* k) { return key == k; });
}

std::string described(const std::string& key, const std::string& value) {
  const auto dot = key.rfind('.');
  if (dot == std::string::npos) return key + " = " + value;
  return "[" + key.substr(0, dot) + "] " + key.substr(dot + 1) + " = " + value;
}

}  // namespace

std::string restart_may_change_text() {
  return "[liquid] (with [contact] cohesion), [output], [guard], [checks], [neighbour], the name and [time] "
         "duration and settle";
}

namespace {

std::vector<std::string> differences(const std::string& checkpoint_scene, const std::string& scene,
                                     bool (*ignored)(const std::string&)) {
  const auto before = TomlDocument::parse(checkpoint_scene, "the checkpoint's scene").leaves();
  const auto now = TomlDocument::parse(scene, "the scene").leaves();
  std::vector<std::string> changes;
  for (const auto& [key, value] : now) {
    if (ignored(key)) continue;
    const auto was = before.find(key);
    if (was == before.end())
      changes.push_back(described(key, value) + " (checkpoint: not set)");
    else if (was->second != value)
      changes.push_back(described(key, value) + " (checkpoint: " + was->second + ")");
  }
  for (const auto& [key, value] : before)
    if (!ignored(key) && !now.contains(key))
      changes.push_back(described(key, "not set") + " (checkpoint: " + value + ")");
  return changes;
}

}  // namespace

std::vector<std::string> restart_changes(const std::string& checkpoint_scene, const std::string& scene) {
  return differences(checkpoint_scene, scene, restart_may_change);
}

bool neighbour_settings_changed(const std::string& checkpoint_scene, const std::string& scene) {
  return !differences(checkpoint_scene, scene, [](const std::string& key) {
            return !key.starts_with("neighbour.");
          }).empty();
}

std::vector<std::string> trajectory_changes(const std::string& before, const std::string& now) {
  return differences(before, now, [](const std::string& key) {
    return restart_may_change(key) && !key.starts_with("liquid.") && key != "contact.cohesion" &&
           key != "time.settle";
  });
}

}  // namespace grainbridge::dem
