#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "common/error.hpp"
#include "common/toml_input.hpp"
#include "coupling/pipeline/sweep.hpp"
#include "coupling/pipeline/sweep_spec.hpp"

using namespace grainbridge;
using namespace grainbridge::pipeline;
namespace fs = std::filesystem;

namespace {

struct TempDir {
  fs::path path;
  explicit TempDir(const std::string& tag)
      : path(fs::temp_directory_path() / ("gb_pipeline_" + tag + std::to_string(::getpid()))) {
    fs::remove_all(path);
    fs::create_directories(path);
  }
  ~TempDir() { fs::remove_all(path); }
};

void write(const fs::path& p, const std::string& text) { std::ofstream(p) << text; }

std::string read(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

const char* base_scene = R"(name = "pipeline-test"
[material]
density = 2500.0
[particles]
count = 100
diameter = 2.0e-3
[liquid]
surface_tension = 0.05
volume_fraction = 0.02
[drum]
radius = 0.05
depth = 0.01
speed_rpm = 10.0
)";

struct FakePipeline {
  TempDir dir;
  SweepSpec spec;
  SweepRun run;
  explicit FakePipeline(const std::string& tag = "sweep") : dir(tag) {
    write(dir.path / "scene.toml", base_scene);
    fs::copy_file(fs::path(GRAINBRIDGE_SOURCE_DIR) / "tests" / "e2e" / "fake_grainbridge.sh",
                  dir.path / "fake");
    fs::permissions(dir.path / "fake", fs::perms::owner_all);
    spec.name = "fake";
    spec.base_scene = dir.path / "scene.toml";
    spec.cases = grid_cases({0.0, 0.05}, {15.0, 20.0, 25.0}, {20.0}, {});
    run.executable = dir.path / "fake";
    run.out = dir.path / "out";
  }
};

}  // namespace

TEST(SweepGrid, MarksTestCasesByRpmOrSurfaceTension) {
  const auto cases = grid_cases({0.0, 0.073}, {15.0, 20.0}, {20.0}, {0.073});
  ASSERT_EQ(cases.size(), 4u);
  EXPECT_EQ(cases[0].role, "train");  // (0, 15)
  EXPECT_EQ(cases[1].role, "test");   // (0, 20)
  EXPECT_EQ(cases[2].role, "test");   // (0.073, 15)
  EXPECT_EQ(cases[2].name(), "gamma0.073_rpm15");
}

TEST(DerivedScene, ReplacesSurfaceTensionAndSpeedAndKeepsTheRest) {
  TempDir tmp("scene");
  write(tmp.path / "scene.toml", base_scene);
  write(tmp.path / "wet.toml", derived_scene(tmp.path / "scene.toml", {0.146, 25.0, "train"}));
  const auto wet = TomlDocument::load(tmp.path / "wet.toml");
  EXPECT_DOUBLE_EQ(wet.raw()["liquid"]["surface_tension"].value_or(0.0), 0.146);
  EXPECT_DOUBLE_EQ(wet.raw()["liquid"]["volume_fraction"].value_or(0.0), 0.02);
  EXPECT_DOUBLE_EQ(wet.raw()["drum"]["speed_rpm"].value_or(0.0), 25.0);
  EXPECT_DOUBLE_EQ(wet.raw()["drum"]["radius"].value_or(0.0), 0.05);
  write(tmp.path / "dry.toml", derived_scene(tmp.path / "scene.toml", {0.0, 15.0, "train"}));
  EXPECT_FALSE(
      TomlDocument::load(tmp.path / "dry.toml").raw().contains("liquid"));  // dry: no capillary code runs
}

// A sweep's [run] duration: every case runs that long, and its default window is the second half of
// that rotation; the spec reads it, and a study, whose levels keep their scene's duration, refuses it.
TEST(DerivedScene, ASweepsDurationReplacesTheScenesAndSetsTheWindow) {
  TempDir tmp("duration");
  const std::string scene = std::string(base_scene) + "[time]\nstep = 1e-7\nsettle = 0.1\nduration = 1.0\n";
  write(tmp.path / "scene.toml", scene);
  write(tmp.path / "long.toml", derived_scene(tmp.path / "scene.toml", {0.0, 15.0, "train"}, 3.0));
  EXPECT_DOUBLE_EQ(TomlDocument::load(tmp.path / "long.toml").raw()["time"]["duration"].value_or(0.0), 3.0);
  EXPECT_DOUBLE_EQ(TomlDocument::load(tmp.path / "long.toml").raw()["time"]["settle"].value_or(0.0), 0.1);
  const SteadyWindow window = steady_window(tmp.path / "scene.toml", std::nullopt, 3.0);
  EXPECT_DOUBLE_EQ(window.from, 1.6);
  EXPECT_DOUBLE_EQ(window.to, 3.1);
  write(tmp.path / "spec.toml",
        "name = \"s\"\nbase_scene = \"scene.toml\"\n[grid]\nsurface_tension = [0.0]\nrpm = [15.0]\n"
        "[run]\nduration = 3.0\n");
  EXPECT_EQ(read_sweep_spec(tmp.path / "spec.toml").duration, 3.0);
  write(tmp.path / "zero.toml",
        "name = \"s\"\nbase_scene = \"scene.toml\"\n[grid]\nsurface_tension = [0.0]\nrpm = [15.0]\n"
        "[run]\nduration = 0\n");
  EXPECT_THROW(read_sweep_spec(tmp.path / "zero.toml"), InputError);
}

TEST(DerivedScene, NumbersComeFromTheScene) {
  TempDir tmp("numbers");
  write(tmp.path / "scene.toml", base_scene);
  const auto s = drum_state(tmp.path / "scene.toml", {0.05, 20.0, "test"});
  EXPECT_DOUBLE_EQ(s.drum_radius, 0.05);
  EXPECT_DOUBLE_EQ(s.particle_radius, 1.0e-3);
  EXPECT_DOUBLE_EQ(s.density, 2500.0);
}

TEST(SweepSpecFile, ReadsTheGridAndRejectsUnknownKeys) {
  TempDir tmp("spec");
  write(tmp.path / "scene.toml", base_scene);
  write(tmp.path / "spec.toml",
        "name = \"s\"\nbase_scene = \"scene.toml\"\n[grid]\nsurface_tension = [0.0, 0.05]\n"
        "rpm = [15.0, 20.0]\ntest_rpm = [20.0]\n[run]\nsteps = 100\n[coarse_grain]\nwidth_d = 1.0000001\n");
  const auto spec = read_sweep_spec(tmp.path / "spec.toml");
  EXPECT_EQ(spec.cases.size(), 4u);
  // passed on as written, not cut to the 6 digits of names ("1")
  EXPECT_EQ(spec.coarse_grain_options,
            (std::vector<std::string>{"--kernel", "gauss", "--width-d", "1.0000001"}));
  EXPECT_EQ(*spec.steps, 100);
  EXPECT_EQ(spec.base_scene, tmp.path / "scene.toml");
  write(tmp.path / "typo.toml",
        "base_scene = \"scene.toml\"\n[grid]\nsurface_tension = [0.0]\nrpms = [15.0]\n");
  try {
    read_sweep_spec(tmp.path / "typo.toml");
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("grid.rpms"), std::string::npos) << e.what();
  }
  write(tmp.path / "noscene.toml",
        "base_scene = \"missing.toml\"\n[grid]\nsurface_tension = [0.0]\nrpm = [15.0]\n");
  EXPECT_THROW(read_sweep_spec(tmp.path / "noscene.toml"), InputError);
}

// A value twice made two cases of one name run into one directory, and so did two values that
// differ below the name's 6 digits; a held-out value the grid does not have held out nothing.
TEST(SweepSpecFile, RefusesRepeatedGridValuesAndHeldOutValuesOffTheGrid) {
  TempDir tmp("grid");
  write(tmp.path / "scene.toml", base_scene);
  const auto refused = [&](const std::string& grid, const std::string& expected) {
    write(tmp.path / "spec.toml", "base_scene = \"scene.toml\"\n[grid]\n" + grid);
    try {
      read_sweep_spec(tmp.path / "spec.toml");
      ADD_FAILURE() << grid << " accepted";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(expected), std::string::npos) << e.what();
    }
  };
  refused("surface_tension = [0.0, 0.0]\nrpm = [10.0]\n",
          "key 'grid.surface_tension': expected distinct values");
  refused("surface_tension = [0.0]\nrpm = [10.0, 20.0, 10.0]\n",
          "key 'grid.rpm': expected distinct values; 10");
  refused("surface_tension = [0.0]\nrpm = [10.0, 20.0, 10.0000001]\n",
          "key 'grid.rpm': expected values of distinct names; 10 and 10.0000001 are both named rpm10");
  refused("surface_tension = [0.073, 0.0730000001]\nrpm = [10.0]\n",
          "key 'grid.surface_tension': expected values of distinct names; 0.073 and 0.0730000001");
  refused("surface_tension = [0.0]\nrpm = [10.0, 20.0]\ntest_rpm = [15.0]\n", "key 'grid.test_rpm'");
  refused("surface_tension = [0.0, 0.05]\nrpm = [10.0]\ntest_surface_tension = [0.073]\n",
          "key 'grid.test_surface_tension': expected values of the grid's own list; 0.073 is not in it "
          "(surface_tension = [0, 0.05])");
  // Rounded to 6 digits, both would read 10 (the case is named rpm10).
  refused("surface_tension = [0.0]\nrpm = [10.0000001, 20.0]\ntest_rpm = [10.0]\n",
          "key 'grid.test_rpm': expected values of the grid's own list; 10 is not in it (rpm = [10.0000001, "
          "20])");
}

// A case whose scene `run` refuses (here the wet case of a base scene whose own surface tension
// is 0) had failed only after the cases before it had run.
TEST(SweepSpecFile, RefusesACaseWhoseSceneRunWouldRefuse) {
  TempDir tmp("case_scene");
  std::string scene = base_scene;
  scene.replace(scene.find("surface_tension = 0.05"), 22, "surface_tension = 0.0\nbridge_share = 0.0");
  write(tmp.path / "scene.toml", scene);
  write(tmp.path / "spec.toml",
        "base_scene = \"scene.toml\"\n[grid]\nsurface_tension = [0.0]\nrpm = [10.0]\n");
  EXPECT_NO_THROW(read_sweep_spec(tmp.path / "spec.toml"));
  write(tmp.path / "spec.toml",
        "base_scene = \"scene.toml\"\n[grid]\nsurface_tension = [0.0, 0.05]\nrpm = [10.0]\n");
  try {
    read_sweep_spec(tmp.path / "spec.toml");
    ADD_FAILURE() << "a case of bridge_share 0 at 0.05 N/m accepted";
  } catch (const InputError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("key 'grid.surface_tension': expected cases the base scene accepts; "),
              std::string::npos)
        << m;
    EXPECT_NE(m.find("as case gamma0.05_rpm10 derives it"), std::string::npos) << m;
    EXPECT_NE(m.find("key 'liquid.bridge_share'"), std::string::npos) << m;
  }
}

// A speed of 0 and a bed fraction above 1 were accepted and failed calibrate and predict only
// after every DEM run; 0 for the calibrate keys that take it was refused.
TEST(SweepSpecFile, TakesWhatCalibrateAndPredictTake) {
  TempDir tmp("bounds");
  write(tmp.path / "scene.toml", base_scene);
  const auto error_of = [&](const std::string& body) -> std::string {
    write(tmp.path / "spec.toml", "base_scene = \"scene.toml\"\n" + body);
    try {
      read_sweep_spec(tmp.path / "spec.toml");
    } catch (const InputError& e) {
      return e.what();
    }
    return "";
  };
  const std::string grid = "[grid]\nsurface_tension = [0.0]\nrpm = [10.0]\n";
  EXPECT_NE(error_of("[grid]\nsurface_tension = [0.0]\nrpm = [0.0, 10.0]\n")
                .find("key 'grid.rpm': expected an array, each a number > 0"),
            std::string::npos);
  EXPECT_NE(error_of(grid + "[calibrate]\nbed_fraction = 1.5\n")
                .find("key 'calibrate.bed_fraction': expected a number in [0, 1], got 1.5"),
            std::string::npos);
  EXPECT_EQ(error_of(grid + "[calibrate]\nbed_fraction = 1.0\nsurface_distance_d = 0.0\n"), "");
  // [predict] cells took 8 to 100000, predict --cells 4 to 1000000.
  EXPECT_EQ(error_of(grid + "[predict]\ncells = 4\n"), "");
  EXPECT_EQ(error_of(grid + "[predict]\ncells = 1000000\n"), "");
  EXPECT_NE(error_of(grid + "[predict]\ncells = 3\n").find("key 'predict.cells'"), std::string::npos);
}

namespace {

// What read_sweep_spec says of a spec file `text`: its InputError, or "" when it reads.
std::string spec_error(const fs::path& spec, const std::string& text) {
  write(spec, text);
  try {
    read_sweep_spec(spec);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

// Each of these was accepted and failed every case only after its DEM run: a step count run
// refuses, a scene given as the rheology file, a window that ends before it starts or starts after
// the runs end.
TEST(SweepSpecFile, RefusesWhatWouldFailEveryCaseAfterItsDem) {
  TempDir tmp("after_dem");
  write(tmp.path / "scene.toml", base_scene);
  const auto error_of = [&](const std::string& head, const std::string& tables) {
    return spec_error(tmp.path / "spec.toml", "base_scene = \"scene.toml\"\n" + head +
                                                  "[grid]\nsurface_tension = [0.0]\nrpm = [10.0]\n" + tables);
  };
  const std::string spec = (tmp.path / "spec.toml").string();
  EXPECT_NE(error_of("", "[run]\nsteps = 100000000000000\n").find(spec + ":6: key 'run.steps'"),
            std::string::npos);
  EXPECT_EQ(error_of("", "[run]\nsteps = 10000000000000\n"), "");
  const auto scene_as_rheology = error_of("rheology = \"scene.toml\"\n", "");
  EXPECT_NE(scene_as_rheology.find(spec + ":2: key 'rheology': expected a rheology file as predict reads it"),
            std::string::npos)
      << scene_as_rheology;
  EXPECT_NE(scene_as_rheology.find("expected a [rheology] table"), std::string::npos) << scene_as_rheology;
  const auto backwards = error_of("", "[coarse_grain]\nfrom = 0.03\nto = 0.01\n");
  EXPECT_NE(backwards.find(spec + ":7: key 'coarse_grain.to': expected a time after from = 0.03 s, got 0.01"),
            std::string::npos)
      << backwards;
  const auto late = error_of("", "[coarse_grain]\nfrom = 100\n");
  EXPECT_NE(late.find(spec + ":6: key 'coarse_grain.from': expected a time before the runs end at t = "),
            std::string::npos)
      << late;
  EXPECT_NE(error_of("", "[coarse_grain]\nto = 0.01\n").find("key 'coarse_grain.to'"), std::string::npos);
  EXPECT_EQ(error_of("", "[coarse_grain]\nfrom = 0.03\nto = 100\n"), "");
}

// A case's scene refused by run was always reported at grid.surface_tension: the key is the value
// the scene refuses, or the base scene when it is no scene file.
TEST(SweepSpecFile, NamesTheKeyThatMadeACasesSceneRefused) {
  TempDir tmp("refused_key");
  // Under gravity, so that the scene refuses a drum that centrifuges.
  write(tmp.path / "scene.toml", std::string(base_scene) + "[gravity]\nacceleration = [0.0, -9.81, 0.0]\n");
  const auto error_of = [&](const std::string& text) { return spec_error(tmp.path / "spec.toml", text); };
  const std::string spec = (tmp.path / "spec.toml").string();
  const auto fast = error_of(
      "base_scene = \"scene.toml\"\n[grid]\nsurface_tension = [0.0, 0.05]\nrpm = [10.0, 20.0, 1e6]\n");
  EXPECT_NE(fast.find(spec + ":4: key 'grid.rpm': expected cases the base scene accepts; "),
            std::string::npos)
      << fast;
  EXPECT_NE(fast.find("rpm1e+06"), std::string::npos) << fast;
  const auto directory = error_of("base_scene = \".\"\n[grid]\nsurface_tension = [0.0]\nrpm = [10.0]\n");
  EXPECT_NE(directory.find(spec + ":1: key 'base_scene': expected a scene file ("), std::string::npos)
      << directory;
  EXPECT_NE(directory.find("is not a regular file"), std::string::npos) << directory;
}

TEST(Sweep, AFailedCaseIsReportedAndTheOthersGoOn) {
  FakePipeline p;
  auto outcome = run_sweep(p.spec, p.run);
  write_report(p.spec, p.run, outcome);
  ASSERT_EQ(outcome.cases.size(), 6u);
  for (const auto& c : outcome.cases) {
    if (c.spec.omega_rpm == 25.0) {
      EXPECT_EQ(c.status, "failed at run (exit 1): run failed: unstable: overlap 30 %");
      EXPECT_FALSE(c.h_max_continuum);
    } else {
      EXPECT_EQ(c.status, "ok") << c.spec.name();
      ASSERT_TRUE(c.h_max_continuum && c.h_max_continuum_dem_theta);  // what both predict steps wrote
      EXPECT_DOUBLE_EQ(*c.h_max_continuum, 1.1 * (0.01 + 0.1 * c.spec.surface_tension));
      EXPECT_DOUBLE_EQ(*c.theta_deg_dem, 30.0 + 100.0 * c.spec.surface_tension);  // the surface slope
      EXPECT_DOUBLE_EQ(*c.repose_angle_deg_dem, 32.0 + 100.0 * c.spec.surface_tension);
    }
  }
  EXPECT_EQ(outcome.rheology_source, "calibrated");
  // calibration saw exactly the successful train cases (15 rpm, both gammas)
  const std::string calls = read(p.dir.path / "calls.log");
  const auto calibrate = calls.substr(calls.find("calibrate"));
  const auto line = calibrate.substr(0, calibrate.find('\n'));
  EXPECT_NE(line.find("gamma0_rpm15/fields.h5"), std::string::npos) << line;
  EXPECT_NE(line.find("--h-max"), std::string::npos)
      << line;  // the slope deficit is fitted to the DEM's h_max
  EXPECT_NE(line.find("gamma0.05_rpm15/fields.h5"), std::string::npos) << line;
  EXPECT_EQ(line.find("rpm20"), std::string::npos) << line;
  EXPECT_EQ(line.find("--mu-from"), std::string::npos) << line;  // a dry train case exists
}

TEST(Sweep, JobsRunCasesSideBySideAndKeepTheCommandsInCaseOrder) {
  FakePipeline sequential("sequential"), parallel("parallel");
  const auto one = run_sweep(sequential.spec, sequential.run);
  ::setenv("FAKE_RUN_SECONDS", "0.4", 1);
  parallel.run.jobs = 3;
  const auto three = run_sweep(parallel.spec, parallel.run);
  ::unsetenv("FAKE_RUN_SECONDS");
  std::istringstream running(read(parallel.dir.path / "running.log"));
  int most = 0;
  for (int alive = 0; running >> alive;) most = std::max(most, alive);
  EXPECT_GE(most, 2);  // five 0.4 s runs on three jobs overlap (the sixth case fails at once)
  EXPECT_LE(most, 3);
  ASSERT_EQ(one.commands.size(), three.commands.size());
  for (std::size_t k = 0; k < one.commands.size(); ++k) {
    auto a = one.commands[k], b = three.commands[k];
    for (auto* text : {&a, &b}) {  // the temporary directories differ
      const auto& dir = text == &a ? sequential.dir.path.string() : parallel.dir.path.string();
      for (std::size_t at; (at = text->find(dir)) != std::string::npos;) text->replace(at, dir.size(), "D");
    }
    EXPECT_EQ(a, b) << k;
  }
  ASSERT_EQ(one.cases.size(), three.cases.size());
  for (std::size_t k = 0; k < one.cases.size(); ++k) {
    EXPECT_EQ(one.cases[k].status, three.cases[k].status) << k;
    EXPECT_EQ(one.cases[k].h_max_continuum, three.cases[k].h_max_continuum) << k;
  }
}

TEST(Sweep, ReportHasTheInterfaceKeys) {
  FakePipeline p;
  auto outcome = run_sweep(p.spec, p.run);
  write_report(p.spec, p.run, outcome);
  std::ifstream in(p.run.out / "report.json");
  const auto report = nlohmann::json::parse(in);
  for (const char* key :
       {"surface_tension", "rpm", "Fr", "Bo", "We", "We_paper", "C_E", "role", "theta_deg_dem", "h_max_dem",
        "h_max_continuum", "alpha", "dem_wall_time", "continuum_wall_time"})
    EXPECT_TRUE(report["cases"][0].contains(key)) << key;
  EXPECT_TRUE(report["cases"][0]["We"].is_null());  // dry: infinite We
  EXPECT_DOUBLE_EQ(report["cases"][1]["theta_deg_dem"].get<double>(), 30.0);
  EXPECT_DOUBLE_EQ(report["cases"][1]["alpha"].get<double>(), 2.1);
  EXPECT_DOUBLE_EQ(report["cases"][1]["dem_wall_time"].get<double>(), 12.5);
  EXPECT_EQ(report["calibration"]["mu_s"]["interval95"].size(), 2u);
  EXPECT_EQ(report["summary"]["test_cases_compared"].get<int>(), 2);
  EXPECT_EQ(report["summary"]["h_max_rel_error_by_kind"]["test_wet"]["cases"].get<int>(), 1);
  for (const char* key : {"theta_deg_predicted", "h_max_continuum_dem_theta", "repose_angle_deg_dem"})
    EXPECT_TRUE(report["cases"][1][key].is_number()) << key;
  const std::string csv = read(p.run.out / "report.csv");
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 7);  // header and six cases
  EXPECT_NE(read(p.run.out / "README.txt").find("failed at run"), std::string::npos);
}

TEST(Sweep, WithoutADryTrainCaseMuIIsHeldFromTheGivenRheology) {
  FakePipeline p;
  p.spec.cases = grid_cases({0.05}, {15.0, 20.0}, {20.0}, {});
  write(p.dir.path / "given.toml", "[rheology]\nmu_s = 0.38\nmu_2 = 0.64\nI_0 = 0.279\n");
  p.spec.rheology = p.dir.path / "given.toml";
  auto outcome = run_sweep(p.spec, p.run);
  EXPECT_EQ(outcome.rheology_source, "calibrated");
  EXPECT_NE(read(p.dir.path / "calls.log").find("--mu-from " + (p.dir.path / "given.toml").string()),
            std::string::npos);
}

// The predict command lines of a sweep's cases (the fake program logs every call).
std::vector<std::string> predict_calls(const fs::path& log) {
  std::ifstream in(log);
  std::vector<std::string> out;
  for (std::string line; std::getline(in, line);)
    if (line.rfind("predict ", 0) == 0) out.push_back(line);
  return out;
}

// Predicted with a given rheology file (no train case: calibration not run), a case had taken that
// file's drum, R = 0.097 m for the paper's drum, where the scene's is 0.05 m: every predict gets
// the scene's drum and grains. A calibrated file keeps the grains its fields measured.
TEST(Sweep, EveryPredictTakesTheScenesDrum) {
  FakePipeline p;
  p.spec.cases = grid_cases({0.05}, {15.0}, {15.0}, {});
  write(p.dir.path / "given.toml",
        "[rheology]\nmu_s = 0.38\nmu_2 = 0.64\nI_0 = 0.279\n[drum]\nradius = 0.09696\n");
  p.spec.rheology = p.dir.path / "given.toml";
  const auto given = run_sweep(p.spec, p.run);
  EXPECT_EQ(given.rheology_source, "given");
  const std::string drum = "--drum-radius 0.05 --drum-depth 0.01 --fill-fraction " +
                           argument_text(drum_description(p.spec.base_scene).fill_fraction);
  const auto calls = predict_calls(p.dir.path / "calls.log");
  ASSERT_EQ(calls.size(), 2u);  // with the DEM's theta, and with the line's
  for (const auto& call : calls)
    EXPECT_NE(call.find(drum + " --particle-diameter 0.002 --density 2500 --contact-angle-deg 0"),
              std::string::npos)
        << call;

  FakePipeline calibrated("sweep_calibrated_drum");
  calibrated.spec.cases = grid_cases({0.0}, {15.0}, {}, {});
  EXPECT_EQ(run_sweep(calibrated.spec, calibrated.run).rheology_source, "calibrated");
  for (const auto& call : predict_calls(calibrated.dir.path / "calls.log")) {
    EXPECT_NE(call.find(drum), std::string::npos) << call;
    EXPECT_EQ(call.find("--particle-diameter"), std::string::npos) << call;
  }
}

TEST(Sweep, WithoutAnyRheologyCasesAreMarkedNotPredicted) {
  FakePipeline p;
  p.spec.cases = grid_cases({0.05}, {15.0}, {}, {});
  auto outcome = run_sweep(p.spec, p.run);
  EXPECT_EQ(outcome.rheology_source, "none");
  EXPECT_EQ(outcome.cases[0].status.rfind("not predicted", 0), 0u) << outcome.cases[0].status;
}

TEST(DerivedScene, DrumDescriptionGivesTheBulkFillFraction) {
  TempDir tmp("drum");
  write(tmp.path / "scene.toml", base_scene);
  const auto d = drum_description(tmp.path / "scene.toml");
  EXPECT_DOUBLE_EQ(d.radius, 0.05);
  EXPECT_DOUBLE_EQ(d.depth, 0.01);
  EXPECT_DOUBLE_EQ(d.lifter_diameter, 0.0);  // no lifters in the scene
  // 100 beads of 2 mm +-5 %: 4.18879e-9 m^3 each times E[d^3] / d^3 = 1 + 0.05^2, / 0.6 bulk,
  // / (pi 0.05^2 0.01) drum
  EXPECT_NEAR(d.fill_fraction, 100 * 4.18879e-9 * 1.0025 / 0.6 / (3.14159265 * 0.05 * 0.05 * 0.01), 1e-6);
}

TEST(SweepSpecFile, TheShippedSweepsParse) {
  for (const char* name : {"quick.toml", "paper.toml", "medium.toml", "demo.toml"}) {
    const fs::path path = fs::path(GRAINBRIDGE_SOURCE_DIR) / "cases" / "sweeps" / name;
    const auto spec = read_sweep_spec(path);
    EXPECT_TRUE(std::any_of(spec.cases.begin(), spec.cases.end(), [](const SweepCase& c) {
      return c.role == "test";
    })) << name;
    EXPECT_TRUE(std::any_of(spec.cases.begin(), spec.cases.end(),
                            [](const SweepCase& c) { return c.role == "train" && c.surface_tension == 0.0; }))
        << name << ": a dry train case fits mu(I)";
  }
  EXPECT_EQ(
      read_sweep_spec(fs::path(GRAINBRIDGE_SOURCE_DIR) / "cases" / "sweeps" / "paper.toml").cases.size(),
      15u);
  const auto medium = read_sweep_spec(fs::path(GRAINBRIDGE_SOURCE_DIR) / "cases" / "sweeps" / "medium.toml");
  EXPECT_EQ(medium.cases.size(), 12u);
  EXPECT_GE(3 * std::count_if(medium.cases.begin(), medium.cases.end(),
                              [](const SweepCase& c) { return c.role == "test"; }),
            12);  // at least a third held out
}

// A sweep cut short with --steps coarse-grains the second half of the rotation it ran, not the
// scene's full window, which the shortened runs never reach.
TEST(SteadyWindow, FollowsARunCutShortAndRefusesOneThatNeverTurns) {
  TempDir dir("steady");
  write(dir.path / "scene.toml",
        std::string(base_scene) + "[time]\nstep = 1e-7\nsettle = 0.1\nduration = 1.0\n");
  const SteadyWindow full = steady_window(dir.path / "scene.toml");
  EXPECT_DOUBLE_EQ(full.from, 0.6);
  EXPECT_DOUBLE_EQ(full.to, 1.1);
  const SteadyWindow cut = steady_window(dir.path / "scene.toml", 3'000'000);  // ends at t = 0.3 s
  EXPECT_DOUBLE_EQ(cut.from, 0.2);
  EXPECT_DOUBLE_EQ(cut.to, 0.3);
  EXPECT_DOUBLE_EQ(steady_window(dir.path / "scene.toml", 100'000'000).from, 0.6);  // longer than the scene
  try {
    steady_window(dir.path / "scene.toml", 500'000);
    FAIL() << "a run that ends while settling has no window";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("before"), std::string::npos) << e.what();
  }
}
