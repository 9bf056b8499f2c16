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
  grainbridge::DrumState s;
  s.omega_rpm = std::abs(scene.drum->speed_rpm);
  s.surface_tension = scene.liquid ? scene.liquid->properties.surface_tension : 0.0;
  s.contact_angle_deg = scene.liquid ? scene.liquid->contact_angle_deg : 0.0;
  s.drum_radius = scene.drum->walls.radius;
  s.particle_radius = 0.5 * scene.mean_diameter();
  s.density = scene.material.density;
  if (scene.gravity.norm() > 0.0) s.gravity = scene.gravity.norm();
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
    std::cout << dem::resolved_toml(scene) << "\n";
    dem::print_derived_numbers(scene, std::cout);
    std::cout << dem::describe_overlap_guard(scene, !scene.max_overlap_ratio_given) << "\n";
    print_dimensionless(scene, std::cout);
    exit_code = 0;
  });
}

}  // namespace grainbridge::cli
