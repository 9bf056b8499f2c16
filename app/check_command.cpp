// `grainbridge check SCENE`: validate a scene, print it resolved with the derived numbers.
#include <cmath>
#include <iostream>
#include <memory>
#include <string>

#include "app/commands.hpp"
#include "common/scales.hpp"
#include "dem/scene/overlap_guard.hpp"
#include "dem/scene/scene.hpp"
#include "dem/simulation/run.hpp"

namespace grainbridge::cli {

namespace {

void print_dimensionless(const dem::Scene& scene, std::ostream& out) {
  if (!scene.drum) return;
  const grainbridge::DrumState s = dem::drum_state(scene);
  if (!(s.gravity > 0.0)) {
    out << "# Fr, Bo, We and C_E are not defined: no gravity across the drum's axis (z)\n";
    return;
  }
  if (s.gravity < (1.0 - 1e-9) * scene.gravity.norm())
    out << "# gravity has a part along the drum's axis (z); Fr and Bo use the part across it, " << s.gravity
        << " m/s^2\n";
  const auto n = grainbridge::dimensionless_numbers(s);
  out << "Fr = " << n.Fr << "\nBo = " << n.Bo << "\nWe = " << n.We << "  # SI\nWe_paper = " << n.We_paper
      << "  # omega in rpm, the paper's convention\nC_E = " << n.C_E << "  # Bo^(1/2) + "
      << grainbridge::paper_lambda << " Fr\n";
}

}  // namespace

void add_check_command(CLI::App& app, int& exit_code) {
  auto scene_path = std::make_shared<std::string>();
  auto* sub = app.add_subcommand(
      "check", "validate a scene; print it resolved, with time step, Rayleigh time, Fr, Bo, We, C_E");
  sub->add_option("SCENE", *scene_path, "scene file (TOML)")->required();
  sub->callback([scene_path, &exit_code] {
    const dem::Scene scene = dem::parse_scene(*scene_path);
    for (const auto& w : scene.warnings) std::cerr << "grainbridge: warning: " << w << "\n";
    dem::check_listed_particles(scene);
    std::cout << dem::resolved_toml(scene) << "\n";
    dem::print_derived_numbers(scene, std::cout);
    std::cout << dem::describe_overlap_guard(scene, !scene.max_overlap_ratio_given) << "\n";
    print_dimensionless(scene, std::cout);
    exit_code = 0;
  });
}

}  // namespace grainbridge::cli
