// What a study leaves in its directory (docs/study.md): study.csv, study.json, advice.txt and one
// Pareto figure per observable.
#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <map>
#include <sstream>

#include "common/atomic_file.hpp"
#include "common/error.hpp"
#include "coupling/pipeline/study.hpp"
#include "coupling/report/figures.hpp"

namespace grainbridge::pipeline {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

std::string csv_number(const std::optional<double>& v) {
  if (!v || !std::isfinite(*v)) return "";
  std::ostringstream s;
  s << std::setprecision(10) << *v;
  return s.str();
}

std::string csv_text(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string out = "\"";
  for (char c : s) out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

std::optional<bool> within(const StudySpec& spec, const StudyRow& r) {
  const auto d = r.scaled_difference();
  if (!d) return std::nullopt;
  return *d <= spec.tolerance.at(r.observable);
}

std::string observable_unit(const std::string& o) {
  if (o == "theta" || o == "repose_angle") return "deg";
  if (o == "h_max" || o == "h_max_continuum") return "m";
  return "";
}

std::string tolerance_text(const StudySpec& spec, const std::string& o) {
  std::ostringstream s;
  const double t = spec.tolerance.at(o);
  if (relative_observable(o))
    s << std::setprecision(3) << 100.0 * t << " %";
  else
    s << std::setprecision(3) << t << (observable_unit(o).empty() ? "" : " " + observable_unit(o));
  return s.str();
}

std::string level_text(const std::string& knob, double value) {
  std::ostringstream s;
  s << knob << " = " << std::setprecision(4) << value;
  const auto& unit = knob_info(knob).unit;
  if (!unit.empty()) s << " " << unit;
  return s.str();
}

std::string difference_text(const StudyRow& r) {
  std::ostringstream s;
  const auto d = r.difference().value_or(NAN);
  if (relative_observable(r.observable)) {
    s << std::showpos << std::fixed << std::setprecision(1) << 100.0 * d / *r.reference << std::noshowpos
      << " %";
    if (r.difference_error)
      s << " +- " << std::setprecision(1) << 196.0 * *r.difference_error / std::abs(*r.reference);
  } else {
    s << std::showpos << std::fixed << std::setprecision(2) << d << std::noshowpos;
    if (r.difference_error) s << " +- " << std::setprecision(2) << 1.96 * *r.difference_error;
    s << (observable_unit(r.observable).empty() ? "" : " " + observable_unit(r.observable));
  }
  return s.str();
}

std::string seconds(double t) {
  std::ostringstream s;
  s << std::fixed << std::setprecision(t < 10 ? 1 : 0) << t << " s";
  return s.str();
}

// A model choice is not cheaper or dearer: say what each alternative changes, and whether the
// change is beyond its own 95 % interval.
std::string sensitivity_line(const std::vector<const StudyRow*>& rows, const StudyRow& reference) {
  std::ostringstream s;
  s << "  " << reference.observable << " (" << reference.case_name << "):";
  for (const auto* r : rows) {
    if (r == &reference || !r->difference()) continue;
    const bool resolved = r->difference_error && std::abs(*r->difference()) > 1.96 * *r->difference_error;
    s << " " << level_text(r->knob, r->value) << " changes it by " << difference_text(*r) << " against "
      << level_text(reference.knob, reference.value)
      << (resolved ? " (beyond its 95 % interval)" : " (within its 95 % interval)") << ";";
  }
  std::string out = s.str();
  out.back() = '.';
  return out;
}

// One sentence: the cheapest level within the tolerance, or the nearest when none is cheaper.
std::string advice_line(const StudySpec& spec, const std::vector<const StudyRow*>& rows) {
  const auto ref =
      std::find_if(rows.begin(), rows.end(), [](const StudyRow* r) { return r->reference_level; });
  const StudyRow& reference = **ref;
  if (knob_info(reference.knob).reference == DefaultReference::base) return sensitivity_line(rows, reference);
  const StudyRow* cheapest = nullptr;
  for (const auto* r : rows)
    if (within(spec, *r).value_or(false) && (!cheapest || r->wall_time < cheapest->wall_time)) cheapest = r;
  std::ostringstream s;
  s << "  " << reference.observable << " (" << reference.case_name << "): ";
  const std::string versus = level_text(reference.knob, reference.value);
  if (!cheapest || cheapest == &reference || cheapest->wall_time >= reference.wall_time) {
    const StudyRow* nearest = nullptr;
    for (const auto* r : rows)
      if (r != &reference && r->scaled_difference() &&
          (!nearest || *r->scaled_difference() < *nearest->scaled_difference()))
        nearest = r;
    s << "no cheaper level stays within " << tolerance_text(spec, reference.observable) << " of " << versus;
    if (nearest)
      s << "; the nearest, " << level_text(nearest->knob, nearest->value) << ", differs by "
        << difference_text(*nearest);
    return s.str() + ".";
  }
  s << level_text(cheapest->knob, cheapest->value) << " keeps it within "
    << tolerance_text(spec, reference.observable) << " of " << versus << " (" << difference_text(*cheapest)
    << ")";
  if (cheapest->wall_time > 0.0 && reference.wall_time < 1.05 * cheapest->wall_time)
    s << " at the same cost (" << seconds(cheapest->wall_time) << ")";
  else if (cheapest->wall_time > 0.0)
    s << " at " << std::fixed << std::setprecision(1) << reference.wall_time / cheapest->wall_time
      << " times less cost (" << seconds(cheapest->wall_time) << " against " << seconds(reference.wall_time)
      << ")";
  if (cheapest->difference_error &&
      1.96 * *cheapest->difference_error >
          spec.tolerance.at(reference.observable) *
              (relative_observable(reference.observable) ? std::abs(*reference.estimate) : 1.0))
    s << "; not resolved: the 95 % interval of the difference is wider than the tolerance, so the "
         "statistics, not the knob, bound it";
  return s.str() + ".";
}

// The base level's DEM and continuum cost per case, with the continuum's accuracy there.
std::string continuum_cost_lines(const std::string& knob, const StudyOutcome& o) {
  std::ostringstream s;
  for (const auto& r : o.rows) {
    if (r.knob != knob || r.observable != "h_max_continuum" || !r.reference_level || !r.estimate) continue;
    const auto dem = std::find_if(o.rows.begin(), o.rows.end(), [&](const StudyRow& x) {
      return x.knob == r.knob && x.value == r.value && x.observable == "h_max" && x.case_name == r.case_name;
    });
    if (dem == o.rows.end() || !dem->estimate) continue;
    const double continuum = r.wall_time - dem->wall_time;
    s << "  " << r.case_name << " at " << level_text(r.knob, r.value) << ": the DEM took "
      << seconds(dem->dem_wall_time) << ", the continuum solve " << seconds(continuum);
    if (continuum > 0.0)
      s << " (" << std::fixed << std::setprecision(0) << dem->dem_wall_time / continuum << " times less)";
    s << "; its h_max is " << std::showpos << std::fixed << std::setprecision(1)
      << 100.0 * (*r.estimate - *dem->estimate) / *dem->estimate << std::noshowpos << " % from the DEM's.\n";
  }
  return s.str();
}

json row_json(const StudySpec& spec, const StudyRow& r) {
  const auto opt = [](const std::optional<double>& v) {
    return v && std::isfinite(*v) ? json(*v) : json(nullptr);
  };
  const auto w = within(spec, r);
  return {{"knob", r.knob},
          {"value", r.value},
          {"reference_level", r.reference_level},
          {"observable", r.observable},
          {"case", r.case_name},
          {"estimate", opt(r.estimate)},
          {"error", opt(r.error)},
          {"error_interval", opt(r.error_interval)},
          {"reference", opt(r.reference)},
          {"difference", opt(r.difference())},
          {"difference_error", opt(r.difference_error)},
          {"scaled_difference", opt(r.scaled_difference())},
          {"tolerance", spec.tolerance.at(r.observable)},
          {"relative", relative_observable(r.observable)},
          {"within_tolerance", w ? json(*w) : json(nullptr)},
          {"wall_time", r.wall_time},
          {"dem_wall_time", r.dem_wall_time},
          {"cpu_time", r.cpu_time},
          {"particle_steps_per_second", opt(r.particle_steps_per_second)},
          {"peak_memory_bytes", r.peak_memory_bytes},
          {"status", r.status}};
}

}  // namespace

const std::vector<std::string>& study_csv_columns() {
  static const std::vector<std::string> columns = {"knob",
                                                   "value",
                                                   "reference_level",
                                                   "observable",
                                                   "case",
                                                   "estimate",
                                                   "error",
                                                   "error_interval",
                                                   "reference",
                                                   "difference",
                                                   "difference_error",
                                                   "scaled_difference",
                                                   "tolerance",
                                                   "relative",
                                                   "within_tolerance",
                                                   "wall_time",
                                                   "dem_wall_time",
                                                   "cpu_time",
                                                   "particle_steps_per_second",
                                                   "peak_memory_bytes",
                                                   "status"};
  return columns;
}

std::string study_csv(const StudySpec& spec, const StudyOutcome& o) {
  std::ostringstream s;
  for (std::size_t k = 0; k < study_csv_columns().size(); ++k) s << (k ? "," : "") << study_csv_columns()[k];
  s << "\n";
  for (const auto& r : o.rows) {
    const auto j = row_json(spec, r);
    for (std::size_t k = 0; k < study_csv_columns().size(); ++k) {
      const auto& v = j.at(study_csv_columns()[k]);
      s << (k ? "," : "");
      if (v.is_string())
        s << csv_text(v.get<std::string>());
      else if (v.is_boolean())
        s << (v.get<bool>() ? "true" : "false");
      else if (v.is_number_integer())
        s << v.get<long>();
      else if (v.is_number())
        s << csv_number(v.get<double>());
    }
    s << "\n";
  }
  return s.str();
}

namespace {

// The records of a CSV text: "quoted, cells" may hold commas, newlines and "" for a quote.
// Each record keeps the line it starts on.
std::vector<std::pair<int, std::vector<std::string>>> csv_records(const std::string& text) {
  std::vector<std::pair<int, std::vector<std::string>>> records;
  std::vector<std::string> cells(1);
  bool quoted = false;
  int line = 1, start = 1;
  for (std::size_t k = 0; k < text.size(); ++k) {
    const char c = text[k];
    if (quoted && c == '"' && k + 1 < text.size() && text[k + 1] == '"') {
      cells.back() += '"', ++k;
    } else if (c == '"') {
      quoted = !quoted;
    } else if (c == ',' && !quoted) {
      cells.emplace_back();
    } else if (c == '\n' && !quoted) {
      if (cells.size() > 1 || !cells[0].empty()) records.emplace_back(start, cells);
      cells.assign(1, "");
      start = ++line;
    } else if (c != '\r' || quoted) {
      line += c == '\n' ? 1 : 0;
      cells.back() += c;
    }
  }
  if (cells.size() > 1 || !cells[0].empty()) records.emplace_back(start, cells);
  return records;
}

}  // namespace

std::vector<StudyRow> read_study_csv(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in) throw InputError(file.string() + ": cannot be read (a study.csv was expected)");
  std::ostringstream text;
  text << in.rdbuf();
  const auto records = csv_records(text.str());
  if (records.empty()) throw InputError(file.string() + ": empty (a study.csv was expected)");
  std::map<std::string, std::size_t> column;
  for (std::size_t k = 0; k < records[0].second.size(); ++k) column[records[0].second[k]] = k;
  for (const auto& name : study_csv_columns())
    if (!column.count(name))
      throw InputError(file.string() + ": line " + std::to_string(records[0].first) + ": no column '" + name +
                       "' (a study.csv was expected)");
  std::vector<StudyRow> rows;
  for (std::size_t r = 1; r < records.size(); ++r) {
    const auto& [line, cells] = records[r];
    const auto where = file.string() + ": line " + std::to_string(line);
    if (cells.size() != records[0].second.size())
      throw InputError(where + ": " + std::to_string(cells.size()) + " cells, the header has " +
                       std::to_string(records[0].second.size()));
    const auto text_of = [&](const std::string& name) -> const std::string& {
      return cells[column.at(name)];
    };
    const auto number = [&](const std::string& name) -> std::optional<double> {
      const auto& t = text_of(name);
      if (t.empty()) return std::nullopt;
      double v = 0.0;
      const auto [end, ec] = std::from_chars(t.data(), t.data() + t.size(), v);
      if (ec != std::errc() || end != t.data() + t.size())
        throw InputError(where + ": column '" + name + "': '" + t + "' is not a number");
      if (!std::isfinite(v))  // a study writes an empty cell where it has no number
        throw InputError(where + ": column '" + name + "': '" + t +
                         "'; expected a finite number or an empty cell");
      return v;
    };
    const auto required = [&](const std::string& name) {
      const auto v = number(name);
      if (!v) throw InputError(where + ": column '" + name + "' is empty (a number was expected)");
      return *v;
    };
    StudyRow row;
    row.knob = text_of("knob");
    row.value = required("value");
    row.observable = text_of("observable");
    row.case_name = text_of("case");
    row.estimate = number("estimate");
    row.error = number("error");
    row.error_interval = number("error_interval");
    row.wall_time = required("wall_time");
    row.dem_wall_time = required("dem_wall_time");
    row.cpu_time = required("cpu_time");
    row.particle_steps_per_second = number("particle_steps_per_second");
    const double memory = required("peak_memory_bytes");
    if (!(memory >= 0.0 && memory < 1e18 && memory == std::floor(memory)))
      throw InputError(where + ": column 'peak_memory_bytes': " + text_of("peak_memory_bytes") +
                       " is not a byte count");
    row.peak_memory_bytes = static_cast<long>(memory);
    row.status = text_of("status");
    rows.push_back(row);
  }
  return rows;
}

std::string study_advice(const StudySpec& spec, const StudyOutcome& o) {
  std::ostringstream s;
  s << "What accuracy costs: study '" << spec.name << "' (" << spec.pipeline.base_scene.filename().string()
    << ")\n"
    << "Each knob is varied alone from the base; every level is compared with its knob's reference level.\n"
    << "Tolerances:";
  for (const auto& obs : spec.observables) s << " " << obs << " " << tolerance_text(spec, obs) << ";";
  s << "\nCost: wall time on this machine of the DEM (for the simulated time the level needs), the fields "
       "and\n"
    << "the analysis, plus the calibration or the continuum solve for the observables that need them.\n";
  for (const auto& knob : spec.knobs) {
    s << "\n"
      << knob.name << " (" << knob_info(knob.name).meaning << "), reference "
      << level_text(knob.name, knob.reference) << ":\n";
    for (const auto& obs : spec.observables) {
      std::vector<std::string> cases;
      for (const auto& r : o.rows)
        if (r.knob == knob.name && r.observable == obs &&
            std::find(cases.begin(), cases.end(), r.case_name) == cases.end())
          cases.push_back(r.case_name);
      for (const auto& c : cases) {
        std::vector<const StudyRow*> rows;
        for (const auto& r : o.rows)
          if (r.knob == knob.name && r.observable == obs && r.case_name == c) rows.push_back(&r);
        const bool has_reference = std::any_of(
            rows.begin(), rows.end(), [](const StudyRow* r) { return r->reference_level && r->estimate; });
        if (has_reference)
          s << advice_line(spec, rows) << "\n";
        else
          s << "  " << obs << " (" << c << "): not measured at the reference level.\n";
      }
    }
  }
  const auto cost = continuum_cost_lines(spec.knobs.front().name, o);
  if (!cost.empty())
    s << "\nDEM against continuum, at " << level_text(spec.knobs.front().name, spec.knobs.front().reference)
      << ":\n"
      << cost;
  return s.str();
}

void write_study_report(const StudySpec& spec, const StudyRun& run, StudyOutcome& o) {
  write_text_atomically(run.out / "study.csv", study_csv(spec, o));
  json rows = json::array();
  for (const auto& r : o.rows) rows.push_back(row_json(spec, r));
  json commands = o.commands;
  const json report{{"study", spec.name},
                    {"description", spec.description},
                    {"spec", fs::absolute(spec.file).string()},
                    {"rows", rows},
                    {"commands", commands}};
  write_text_atomically(run.out / "study.json", report.dump(1) + "\n");
  write_text_atomically(run.out / "advice.txt", study_advice(spec, o));
  coupling::report::FigureRequest figures;
  figures.report_json = run.out / "study.csv";
  figures.out_dir = run.out;
  figures.script = coupling::report::find_figure_script("study_figures.py");
  figures.log = run.out / "logs" / "figures.log";
  fs::create_directories(run.out / "logs");
  const auto why_not = figures.script
                           ? coupling::report::draw_figures(figures)
                           : std::optional<std::string>("scripts/figures/study_figures.py not found");
  o.figures = why_not ? "not drawn: " + *why_not : "written";
}

}  // namespace grainbridge::pipeline
