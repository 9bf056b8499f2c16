#include "coupling/report/run_report.hpp"

#include <sstream>

#include "common/atomic_file.hpp"

namespace grainbridge::coupling::report {

using nlohmann::json;

namespace {

json line_json(const std::optional<LineWithR2>& line) {
  if (!line) return nullptr;
  return {{"slope", line->slope},
          {"intercept", line->intercept},
          {"r_squared", line->r_squared},
          {"points", line->points}};
}

std::string csv_cell(const std::optional<double>& v) {
  if (!v) return "";
  std::ostringstream s;
  s.precision(10);
  s << *v;
  return s.str();
}

// The runs that carry every one of the given optional columns.
template <class... Getters>
std::vector<const RunRecord*> runs_with(const std::vector<RunRecord>& runs, Getters... get) {
  std::vector<const RunRecord*> out;
  for (const auto& r : runs)
    if ((get(r).has_value() && ...)) out.push_back(&r);
  return out;
}

}  // namespace

RunReport build_report(std::vector<RunRecord> runs) {
  RunReport report;
  report.runs = std::move(runs);
  const auto C_E = [](const RunRecord& r) { return r.C_E; };
  const auto Bo = [](const RunRecord& r) { return r.Bo; };
  const auto Fr = [](const RunRecord& r) { return r.Fr; };
  const auto alpha = [](const RunRecord& r) { return r.alpha; };

  std::vector<double> x, y, z;
  for (const auto* r : runs_with(report.runs, C_E)) x.push_back(*r->C_E), y.push_back(r->theta_deg);
  report.theta_vs_C_E = fit_line_r2(x, y);

  x.clear(), y.clear();
  for (const auto* r : runs_with(report.runs, Bo, Fr))
    x.push_back(*r->Bo), z.push_back(*r->Fr), y.push_back(r->theta_deg);
  report.lambda_fit = fit_lambda(y, x, z);

  x.clear(), y.clear();
  for (const auto* r : runs_with(report.runs, alpha)) x.push_back(r->h_max), y.push_back(*r->alpha);
  report.runs_with_alpha = x.size();
  report.pearson_h_max_alpha = pearson(x, y);
  return report;
}

std::string report_csv(const RunReport& report) {
  std::ostringstream out;
  out << "run,omega_rpm,gamma,Fr,Bo,We,We_paper,C_E,theta,h_max,h_max_d,alpha\n";
  for (const auto& r : report.runs)
    out << '"' << r.source << '"' << ',' << csv_cell(r.omega_rpm) << ',' << csv_cell(r.surface_tension) << ','
        << csv_cell(r.Fr) << ',' << csv_cell(r.Bo) << ',' << csv_cell(r.We) << ',' << csv_cell(r.We_paper)
        << ',' << csv_cell(r.C_E) << ',' << csv_cell(r.theta_deg) << ',' << csv_cell(r.h_max) << ','
        << csv_cell(r.h_max_d) << ',' << csv_cell(r.alpha) << '\n';
  return out.str();
}

json report_json(const RunReport& report) {
  json runs = json::array();
  for (const auto& r : report.runs)
    runs.push_back({{"source", r.source},
                    {"omega_rpm", optional_json(r.omega_rpm)},
                    {"gamma", optional_json(r.surface_tension)},
                    {"Fr", optional_json(r.Fr)},
                    {"Bo", optional_json(r.Bo)},
                    {"We", optional_json(r.We)},
                    {"We_paper", optional_json(r.We_paper)},
                    {"C_E", optional_json(r.C_E)},
                    {"theta", r.theta_deg},
                    {"h_max", r.h_max},
                    {"h_max_d", r.h_max_d},
                    {"alpha", optional_json(r.alpha)}});
  json lambda = nullptr;
  if (report.lambda_fit)
    lambda = {{"lambda", report.lambda_fit->lambda}, {"line", line_json(report.lambda_fit->line)}};
  return {{"runs", runs},
          {"fits",
           {{"theta_vs_C_E", line_json(report.theta_vs_C_E)},
            {"lambda_fit", lambda},
            {"pearson_h_max_alpha", optional_json(report.pearson_h_max_alpha)},
            {"runs_with_alpha", report.runs_with_alpha}}}};
}

void write_report(const RunReport& report, const std::filesystem::path& dir) {
  std::filesystem::create_directories(dir);
  write_text_atomically(dir / "report.csv", report_csv(report));
  write_text_atomically(dir / "report.json", report_json(report).dump(2) + "\n");
}

}  // namespace grainbridge::coupling::report
