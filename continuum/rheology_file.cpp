#include "continuum/rheology_file.hpp"

#include <array>
#include <charconv>
#include <numbers>
#include <sstream>

#include "common/scales.hpp"
#include "common/toml_input.hpp"

namespace grainbridge::continuum {
namespace {

constexpr double deg = std::numbers::pi / 180.0;

MuICoefficients read_coefficients(const TomlTable& t, const MuICoefficients& fallback) {
  MuICoefficients mu;
  mu.mu_s = t.number("mu_s", fallback.mu_s, Bounds::positive());
  mu.mu_2 = t.number("mu_2", fallback.mu_2, Bounds::positive());
  mu.I_0 = t.number("I_0", fallback.I_0, Bounds::positive());
  if (!(mu.mu_2 > mu.mu_s)) t.fail("mu_2", "a number > mu_s = " + std::to_string(mu.mu_s));
  return mu;
}

void read_rheology(const TomlTable& t, RheologyFile& out) {
  RheologySpec& spec = out.problem.rheology;
  out.model = t.choice("model", "mu_i_cohesive",
                       {"mu_i", "mu_i_cohesive", "mu_i_effective_pressure", "mu_i_tabulated"});
  if (out.model == "mu_i_tabulated") {
    spec.form = RheologyForm::tabulated;
    const auto rows = t.array_of_tables("table");
    if (rows.empty()) t.fail("table", "at least one [[rheology.table]] row with eta, mu_s, mu_2, I_0");
    for (const auto& row : rows) {
      spec.table.push_back(
          {row.required_number("eta", Bounds::non_negative()), read_coefficients(row, spec.dry)});
      if (spec.table.size() > 1 && !(spec.table.back().eta > spec.table[spec.table.size() - 2].eta))
        row.fail("eta", "rows sorted by strictly increasing eta");
      row.finish();
    }
  } else {
    spec.dry = read_coefficients(t, spec.dry);
    if (out.model == "mu_i_cohesive") spec.kappa_c = t.number("kappa_c", 0.0, Bounds::non_negative());
    if (out.model == "mu_i_effective_pressure") {
      spec.form = RheologyForm::effective_pressure;
      spec.kappa_p = t.number("kappa_p", 0.0, Bounds::non_negative());
    }
  }
  t.finish();
}

void read_layer(const TomlTable& t, LayerProblem& p) {
  p.phi_layer = t.number("phi_layer", p.phi_layer, Bounds::open_closed(0.0, 1.0));
  p.phi_bed = t.number("phi_bed", p.phi_bed, Bounds::open_closed(0.0, 1.0));
  p.chi = t.number("chi", p.chi, Bounds::non_negative());
  p.mu_w = t.number("mu_w", p.mu_w, Bounds::non_negative());
  p.slope_deficit = t.number("slope_deficit", p.slope_deficit, Bounds::any());
  p.slope_deficit_bond = t.number("slope_deficit_bond", p.slope_deficit_bond, Bounds::any());
  p.slope_deficit_froude = t.number("slope_deficit_froude", p.slope_deficit_froude, Bounds::any());
  p.closure = t.choice("closure", "T1", {"T1", "T2"}) == "T1" ? FrictionClosure::T1 : FrictionClosure::T2;
  p.inertia = t.boolean("inertia", p.inertia);
  p.scheme = t.choice("scheme", "trapezoid", {"trapezoid", "implicit_euler"}) == "trapezoid"
                 ? SourceScheme::trapezoid
                 : SourceScheme::implicit_euler;
  p.upstream_offset = t.number("upstream_offset", p.upstream_offset, Bounds::open(0.0, 0.5));
  p.h_min_d = t.number("h_min_d", p.h_min_d, Bounds::open_closed(0.0, 1.0));
  t.finish();
}

void read_drum(const TomlTable& t, LayerProblem& p) {
  p.drum_radius = t.number("radius", p.drum_radius, Bounds::positive());
  p.drum_depth = t.number("depth", p.drum_depth, Bounds::positive());
  p.fill_fraction = t.number("fill_fraction", p.fill_fraction, Bounds::positive());
  if (!fill_fraction_bounds.contains(p.fill_fraction))
    t.fail("fill_fraction", fill_fraction_bounds.describe() +
                                " (above one half the flat-surface layer model has a critical point)");
  p.grains.diameter = t.number("particle_diameter", p.grains.diameter, Bounds::positive());
  p.grains.density = t.number("density", p.grains.density, Bounds::positive());
  p.contact_angle = t.number("contact_angle_deg", 0.0, contact_angle_deg_bounds) * deg;
  p.gravity = t.number("gravity", p.gravity, Bounds::positive());
  t.finish();
}

RheologyFile read(const TomlDocument& doc) {
  RheologyFile out;
  const TomlTable root = doc.root();
  const auto rheology = root.table("rheology");
  if (!rheology) root.fail("rheology", "a [rheology] table");
  read_rheology(*rheology, out);
  if (const auto layer = root.table("layer")) read_layer(*layer, out.problem);
  if (const auto drum = root.table("drum")) read_drum(*drum, out.problem);
  if (const auto theta = root.table("theta")) {
    out.theta_fit =
        ThetaFit{theta->required_number("intercept_deg", Bounds::any()),  // an angle only where used
                 theta->required_number("slope_deg", Bounds::any()),
                 theta->number("lambda", 12.0, Bounds::non_negative())};
    theta->finish();
  }
  root.finish();
  return out;
}

}  // namespace

RheologyFile read_rheology_file(const std::filesystem::path& path) { return read(TomlDocument::load(path)); }

RheologyFile parse_rheology_file(std::string_view text, std::string name) {
  return read(TomlDocument::parse(text, std::move(name)));
}

namespace {

std::string shortest(double v) {
  std::array<char, 32> buffer{};
  const auto end = std::to_chars(buffer.data(), buffer.data() + buffer.size(), v).ptr;
  std::string text(buffer.data(), end);
  if (text.find_first_of(".en") == std::string::npos) text += ".0";  // TOML reads "3" as an integer
  return text;
}

class Writer {
 public:
  explicit Writer(const RheologyFileNotes& notes) : notes_(notes) {
    for (const auto& line : notes.header) out_ << "# " << line << "\n";
  }
  void table(std::string_view name, bool array = false) {
    out_ << "\n" << (array ? "[[" : "[") << name << (array ? "]]" : "]");
    comment(name);
    table_ = name;
  }
  void number(std::string_view key, double v) { line(key, shortest(v)); }
  void text(std::string_view key, std::string_view v) { line(key, "\"" + std::string(v) + "\""); }
  void boolean(std::string_view key, bool v) { line(key, v ? "true" : "false"); }
  std::string str() const { return out_.str(); }

 private:
  void line(std::string_view key, const std::string& value) {
    out_ << key << " = " << value;
    comment(table_ + "." + std::string(key));
  }
  void comment(std::string_view name) {
    if (const auto it = notes_.comments.find(name); it != notes_.comments.end()) out_ << "  # " << it->second;
    out_ << "\n";
  }
  const RheologyFileNotes& notes_;
  std::ostringstream out_;
  std::string table_;
};

void write_coefficients(Writer& w, const MuICoefficients& mu) {
  w.number("mu_s", mu.mu_s);
  w.number("mu_2", mu.mu_2);
  w.number("I_0", mu.I_0);
}

}  // namespace

std::string rheology_file_text(const RheologyFile& f, const RheologyFileNotes& notes) {
  const LayerProblem& p = f.problem;
  const RheologySpec& spec = p.rheology;
  Writer w(notes);
  w.table("rheology");
  w.text("model", f.model);
  if (f.model != "mu_i_tabulated") write_coefficients(w, spec.dry);
  if (f.model == "mu_i_cohesive") w.number("kappa_c", spec.kappa_c);
  if (f.model == "mu_i_effective_pressure") w.number("kappa_p", spec.kappa_p);
  if (f.model == "mu_i_tabulated")
    for (const CohesionRow& row : spec.table) {
      w.table("rheology.table", true);
      w.number("eta", row.eta);
      write_coefficients(w, row.coefficients);
    }
  w.table("layer");
  w.number("phi_layer", p.phi_layer);
  w.number("phi_bed", p.phi_bed);
  w.number("chi", p.chi);
  w.number("mu_w", p.mu_w);
  w.number("slope_deficit", p.slope_deficit);
  w.number("slope_deficit_bond", p.slope_deficit_bond);
  w.number("slope_deficit_froude", p.slope_deficit_froude);
  w.text("closure", p.closure == FrictionClosure::T1 ? "T1" : "T2");
  w.boolean("inertia", p.inertia);
  w.text("scheme", p.scheme == SourceScheme::trapezoid ? "trapezoid" : "implicit_euler");
  w.number("upstream_offset", p.upstream_offset);
  w.number("h_min_d", p.h_min_d);
  w.table("drum");
  w.number("radius", p.drum_radius);
  w.number("depth", p.drum_depth);
  w.number("fill_fraction", p.fill_fraction);
  w.number("particle_diameter", p.grains.diameter);
  w.number("density", p.grains.density);
  w.number("contact_angle_deg", p.contact_angle / deg);
  w.number("gravity", p.gravity);
  if (f.theta_fit) {
    w.table("theta");
    w.number("intercept_deg", f.theta_fit->intercept_deg);
    w.number("slope_deg", f.theta_fit->slope_deg);
    w.number("lambda", f.theta_fit->lambda);
  }
  return w.str();
}

}  // namespace grainbridge::continuum
