// The pipeline commands as users call them: the real `grainbridge` program, its steps run by
// tests/e2e/fake_grainbridge.sh (GRAINBRIDGE_PIPELINE_EXE), so exit codes, messages and the
// report are checked in a second.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>
#include <utility>
#include <vector>

namespace fs = std::filesystem;

namespace {

struct Workspace {
  fs::path dir = fs::temp_directory_path() / ("gb_e2e_pipeline_" + std::to_string(::getpid()));
  Workspace() {
    fs::remove_all(dir);
    fs::create_directories(dir);
    fs::copy_file(fs::path(GRAINBRIDGE_SOURCE_DIR) / "tests" / "e2e" / "fake_grainbridge.sh", dir / "fake");
    fs::permissions(dir / "fake", fs::perms::owner_all);
    std::ofstream(dir / "scene.toml") << "name = \"e2e\"\n[particles]\ncount = 10\ndiameter = 2.0e-3\n"
                                         "[drum]\nradius = 0.04\ndepth = 0.01\nspeed_rpm = 30.0\n";
  }
  ~Workspace() { fs::remove_all(dir); }
  // Exit status of `grainbridge ARGS` with the fake steps; output in out.txt.
  int grainbridge(const std::string& args, const std::string& environment = "") const {
    const std::string command = environment + " GRAINBRIDGE_PIPELINE_EXE='" + (dir / "fake").string() +
                                "' FAKE_LOG_DIR='" + dir.string() + "' '" + GRAINBRIDGE_BINARY + "' " + args +
                                " > '" + (dir / "out.txt").string() + "' 2>&1";
    const int status = std::system(command.c_str());
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  }
  std::string output() const {
    std::ifstream in(dir / "out.txt");
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
  }
};

// How many step commands a log holds (each is headed by "$ COMMAND").
int commands_in_log(const fs::path& log) {
  std::ifstream in(log);
  int n = 0;
  for (std::string line; std::getline(in, line);) n += line.rfind("$ ", 0) == 0;
  return n;
}

}  // namespace

TEST(SweepCommand, ReportsAFailedCaseWithExitOneAndSaysWhereTheResultsAre) {
  Workspace w;
  std::ofstream(w.dir / "spec.toml")
      << "base_scene = \"scene.toml\"\n[grid]\nsurface_tension = [0.0, 0.073]\n"
         "rpm = [20.0, 25.0, 30.0]\ntest_rpm = [20.0]\n";
  EXPECT_EQ(w.grainbridge("sweep '" + (w.dir / "spec.toml").string() + "' --out '" +
                          (w.dir / "out").string() + "'"),
            1)
      << w.output();
  EXPECT_NE(w.output().find((w.dir / "out" / "report.json").string()), std::string::npos) << w.output();
  std::ifstream in(w.dir / "out" / "report.json");
  const auto report = nlohmann::json::parse(in);
  ASSERT_EQ(report["cases"].size(), 6u);
  EXPECT_EQ(report["summary"]["cases_ok"].get<int>(), 4);  // the two 25 rpm runs fail, the rest go on
  // theta = 32 + 100 gamma and C_E = 2 + 10 gamma in the fake analyses: the line theta = 10 C_E + 12.
  const auto& line = report["fits"]["theta_vs_C_E"];
  EXPECT_EQ(line["points"].get<int>(), 4);
  EXPECT_NEAR(line["slope"].get<double>(), 10.0, 1e-9);
  EXPECT_NEAR(line["intercept"].get<double>(), 12.0, 1e-9);
  EXPECT_TRUE(fs::exists(w.dir / "out" / "report.csv"));
  EXPECT_TRUE(fs::exists(w.dir / "out" / "README.txt"));
}

// A step that failed after writing its product (predict records its failure in prediction.json)
// is run again on --resume; the steps that succeeded are not.
TEST(SweepCommand, ResumeRedoesOnlyTheStepsThatDidNotSucceed) {
  Workspace w;
  std::ofstream(w.dir / "spec.toml")
      << "base_scene = \"scene.toml\"\n[grid]\nsurface_tension = [0.0, 0.073]\nrpm = [30.0]\n";
  const std::string sweep =
      "sweep '" + (w.dir / "spec.toml").string() + "' --out '" + (w.dir / "out").string() + "'";
  EXPECT_EQ(w.grainbridge(sweep, "FAKE_PREDICT_FAILS=1"), 1) << w.output();
  fs::remove(w.dir / "calls.log");
  EXPECT_EQ(w.grainbridge(sweep + " --resume"), 0) << w.output();
  std::ifstream calls(w.dir / "calls.log");
  std::vector<std::string> commands;
  for (std::string line; std::getline(calls, line);) commands.push_back(line.substr(0, line.find(' ')));
  // the failed case's two predictions (at the DEM's theta, then from the line) run again
  EXPECT_EQ(commands, (std::vector<std::string>{"calibrate", "predict", "predict"})) << w.output();
  std::ifstream in(w.dir / "out" / "report.json");
  EXPECT_EQ(nlohmann::json::parse(in)["summary"]["cases_ok"].get<int>(), 2);
}

// The step names of calls.log, in order.
std::vector<std::string> called_steps(const Workspace& w) {
  std::ifstream calls(w.dir / "calls.log");
  std::vector<std::string> steps;
  for (std::string line; std::getline(calls, line);) steps.push_back(line.substr(0, line.find(' ')));
  return steps;
}

// The per-frame angles take the fields' window: with [coarse_grain] to, analyze had read the frames
// to the end of the run.
TEST(SweepCommand, TheAnalysisTakesTheCoarseGrainingWindow) {
  Workspace w;
  std::ofstream(w.dir / "spec.toml") << "base_scene = \"scene.toml\"\n[grid]\nsurface_tension = [0.0]\n"
                                        "rpm = [30.0]\n[coarse_grain]\nfrom = 0.5\nto = 0.75\n";
  EXPECT_EQ(w.grainbridge("sweep '" + (w.dir / "spec.toml").string() + "' --out '" +
                          (w.dir / "out").string() + "'"),
            0)
      << w.output();
  std::ifstream calls(w.dir / "calls.log");
  int analyses = 0;
  for (std::string line; std::getline(calls, line);) {
    if (!line.starts_with("analyze ")) continue;
    ++analyses;
    EXPECT_NE(line.find(" --from 0.5 "), std::string::npos) << line;
    EXPECT_NE(line.find(" --to 0.75"), std::string::npos) << line;
  }
  EXPECT_EQ(analyses, 1);
}

// A prediction made with an earlier calibration is not kept: once the cases that failed analyse
// on --resume, the calibration is fitted to more cases and every case is predicted with it. Had
// the other cases kept theirs, the report would mix two rheologies under one file name.
TEST(SweepCommand, ResumePredictsAgainWhenTheCalibrationChanged) {
  Workspace w;
  std::ofstream(w.dir / "spec.toml")
      << "base_scene = \"scene.toml\"\n[grid]\nsurface_tension = [0.0, 0.073]\n"
         "rpm = [20.0, 30.0]\ntest_rpm = [20.0]\n";
  const std::string sweep =
      "sweep '" + (w.dir / "spec.toml").string() + "' --out '" + (w.dir / "out").string() + "'";
  EXPECT_EQ(w.grainbridge(sweep, "FAKE_ANALYZE_FAILS=0.073"), 1) << w.output();
  fs::remove(w.dir / "calls.log");
  ASSERT_EQ(w.grainbridge(sweep + " --resume"), 0) << w.output();
  const std::vector<std::string> analyse_and_calibrate{"analyze", "analyze", "calibrate"};
  auto steps = called_steps(w);
  EXPECT_EQ(std::count(steps.begin(), steps.end(), "predict"), 8) << w.output();  // 4 cases, 2 each
  steps.erase(std::remove(steps.begin(), steps.end(), "predict"), steps.end());
  EXPECT_EQ(steps, analyse_and_calibrate);
  // Resumed again, the calibration comes out the same: every prediction is kept.
  fs::remove(w.dir / "calls.log");
  ASSERT_EQ(w.grainbridge(sweep + " --resume"), 0) << w.output();
  EXPECT_EQ(called_steps(w), std::vector<std::string>{"calibrate"});
}

// A DEM run killed before it finished (no run.done) but past a checkpoint continues from the
// checkpoint on --resume; a case whose run had finished is not run again.
TEST(SweepCommand, ResumeContinuesAKilledRunFromItsCheckpoint) {
  Workspace w;
  std::ofstream(w.dir / "spec.toml")
      << "base_scene = \"scene.toml\"\n[grid]\nsurface_tension = [0.0, 0.073]\nrpm = [30.0]\n";
  const std::string sweep =
      "sweep '" + (w.dir / "spec.toml").string() + "' --out '" + (w.dir / "out").string() + "'";
  ASSERT_EQ(w.grainbridge(sweep), 0) << w.output();
  fs::path killed, finished;
  for (const auto& e : fs::directory_iterator(w.dir / "out" / "cases"))
    (e.path().filename().string().find("0.073") != std::string::npos ? killed : finished) = e.path();
  ASSERT_FALSE(killed.empty());
  ASSERT_FALSE(finished.empty());
  fs::remove(killed / "logs" / "run.done");
  fs::remove(killed / "run" / "summary.json");
  std::ofstream(killed / "run" / "checkpoint.h5") << "state";
  std::ofstream(finished / "run" / "checkpoint.h5") << "state";
  fs::remove(w.dir / "calls.log");
  ASSERT_EQ(w.grainbridge(sweep + " --resume"), 0) << w.output();
  std::ifstream calls(w.dir / "calls.log");
  std::vector<std::string> runs;
  for (std::string line; std::getline(calls, line);)
    if (line.rfind("run ", 0) == 0) runs.push_back(line);
  ASSERT_EQ(runs.size(), 1u) << w.output();
  EXPECT_NE(runs[0].find((killed / "scene.toml").string()), std::string::npos) << runs[0];
  EXPECT_NE(runs[0].find("--restart " + (killed / "run" / "checkpoint.h5").string()), std::string::npos)
      << runs[0];  // its cost is the last segment's scaled to the whole run: 12.5 s for a quarter of the
                   // steps
  std::ifstream in(w.dir / "out" / "report.json");
  const auto report = nlohmann::json::parse(in);  // a loop over parse(in)["cases"] reads a destroyed value
  for (const auto& c : report["cases"])
    EXPECT_DOUBLE_EQ(c["dem_wall_time"].get<double>(), c["surface_tension"].get<double>() > 0 ? 50.0 : 12.5)
        << c;
  std::ifstream done(killed / "logs" / "run.done");
  std::stringstream text;
  text << done.rdbuf();
  EXPECT_NE(text.str().find("restarted: cost scaled by 4"), std::string::npos) << text.str();
  EXPECT_EQ(commands_in_log(killed / "logs" / "run.log"), 2)
      << "the continued run's log keeps the first segment";
  EXPECT_EQ(commands_in_log(finished / "logs" / "run.log"), 1);
  // A checkpoint of another scene (the spec or base scene changed since) is not continued.
  fs::remove(killed / "logs" / "run.done");
  fs::remove(killed / "run" / "summary.json");
  std::ofstream(w.dir / "scene.toml", std::ios::app) << "[time]\nduration = 3.0\n";
  fs::remove(w.dir / "calls.log");
  ASSERT_EQ(w.grainbridge(sweep + " --resume"), 0) << w.output();
  std::ifstream again(w.dir / "calls.log");
  bool restarted = false;
  int runs_again = 0;
  for (std::string line; std::getline(again, line);) {
    restarted |= line.find("--restart") != std::string::npos;
    runs_again += line.rfind("run ", 0) == 0;
  }
  EXPECT_FALSE(restarted) << "a changed scene must start over";
  EXPECT_EQ(runs_again, 2) << "the finished case's run is of the old scene too";
}

// A sweep run again into the same directory (not --resume) runs every step afresh, and each log
// then describes the product beside it, not every run before it.
TEST(SweepCommand, ARunAgainStartsEachLogAnew) {
  Workspace w;
  std::ofstream(w.dir / "spec.toml")
      << "base_scene = \"scene.toml\"\n[grid]\nsurface_tension = [0.0]\nrpm = [30.0]\n";
  const std::string sweep =
      "sweep '" + (w.dir / "spec.toml").string() + "' --out '" + (w.dir / "out").string() + "'";
  ASSERT_EQ(w.grainbridge(sweep), 0) << w.output();
  ASSERT_EQ(w.grainbridge(sweep), 0) << w.output();
  int logs = 0;
  for (const auto& c : fs::directory_iterator(w.dir / "out" / "cases"))
    for (const auto& log : fs::directory_iterator(c.path() / "logs"))
      if (log.path().extension() == ".log") {
        EXPECT_EQ(commands_in_log(log.path()), 1) << log.path();
        ++logs;
      }
  EXPECT_GE(logs, 3);  // run, coarse-grain, analyze, predict
  EXPECT_EQ(commands_in_log(w.dir / "out" / "logs" / "calibrate.log"), 1);
}

// Whether a process is gone (or a zombie whose parent has not reaped it).
bool process_gone(pid_t pid) {
  std::ifstream stat("/proc/" + std::to_string(pid) + "/stat");
  std::string line;
  if (!std::getline(stat, line)) return true;
  const auto close = line.rfind(')');
  return close != std::string::npos && close + 2 < line.size() && line[close + 2] == 'Z';
}

// Starts `grainbridge ARGS` in the background with fake run steps that take 20 s, and returns its
// pid once its first run step is alive (0 if none started), with that step's pid in `step`.
pid_t start_slow_pipeline(const Workspace& w, const std::string& args, pid_t& step) {
  const std::string pid_file = (w.dir / ("pipeline." + std::to_string(std::rand()) + ".pid")).string();
  const std::string start = "(FAKE_RUN_SECONDS=20 GRAINBRIDGE_PIPELINE_EXE='" + (w.dir / "fake").string() +
                            "' FAKE_LOG_DIR='" + w.dir.string() + "' '" + GRAINBRIDGE_BINARY + "' " + args +
                            " > /dev/null 2>&1 & echo $! > '" + pid_file + "')";
  if (std::system(start.c_str()) != 0) return 0;
  step = 0;
  for (int k = 0; k < 200 && step == 0; ++k) {  // the fake run marks itself alive.PID
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    for (const auto& e : fs::directory_iterator(w.dir))
      if (e.path().filename().string().rfind("alive.", 0) == 0)
        step = static_cast<pid_t>(std::stol(e.path().extension().string().substr(1)));
  }
  pid_t pipeline = 0;
  std::ifstream(pid_file) >> pipeline;
  return step > 0 ? pipeline : 0;
}

// Stops a pipeline started by start_slow_pipeline; whether its run step ended with it.
bool stop_pipeline(pid_t pipeline, pid_t step) {
  ::kill(pipeline, SIGTERM);
  bool gone = false;
  for (int k = 0; k < 100 && !gone; ++k) {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    gone = process_gone(step);
  }
  if (!gone) ::kill(step, SIGKILL);
  return gone;
}

// A sweep stopped by SIGTERM (kill, a scheduler's time limit) stops the step it is running: left
// alone, a DEM step ran on into the case directory that a resumed sweep then ran again.
TEST(SweepCommand, ASweepStoppedBySigtermStopsItsRunningStep) {
  Workspace w;
  std::ofstream(w.dir / "spec.toml")
      << "base_scene = \"scene.toml\"\n[grid]\nsurface_tension = [0.0]\nrpm = [30.0]\n";
  pid_t step = 0;
  const pid_t sweep = start_slow_pipeline(
      w, "sweep '" + (w.dir / "spec.toml").string() + "' --out '" + (w.dir / "out").string() + "'", step);
  ASSERT_GT(sweep, 0) << "the run step did not start";
  EXPECT_TRUE(stop_pipeline(sweep, step)) << "the run step " << step << " goes on without its sweep";
  EXPECT_TRUE(process_gone(sweep));
}

// Two pipelines writing into one directory at once mixed their cases, calibrations and reports,
// each ending with exit 0: while one runs, another sweep or study into the same --out is refused,
// naming the directory. The --only-case tasks of a sweep run side by side, one task per case.
TEST(SweepCommand, OneDirectoryTakesOnePipelineAtATime) {
  Workspace w;
  const auto spec = (w.dir / "spec.toml").string(), out = (w.dir / "out").string();
  std::ofstream(spec) << "base_scene = \"scene.toml\"\n[grid]\nsurface_tension = [0.0]\nrpm = [20.0, 30.0]\n";
  std::ofstream(w.dir / "study.toml") << "base_scene = \"scene.toml\"\n[[knob]]\nname = \"cg_width_d\"\n"
                                         "levels = [1.0, 2.0]\n";
  pid_t step = 0;
  const pid_t sweep = start_slow_pipeline(w, "sweep '" + spec + "' --out '" + out + "'", step);
  ASSERT_GT(sweep, 0) << "the run step did not start";
  EXPECT_EQ(w.grainbridge("sweep '" + spec + "' --out '" + out + "'"), 2) << w.output();
  EXPECT_NE(w.output().find("option --out: " + out + ": another grainbridge"), std::string::npos)
      << w.output();
  EXPECT_EQ(w.grainbridge("study '" + (w.dir / "study.toml").string() + "' --out '" + out + "'"), 2)
      << w.output();
  EXPECT_NE(w.output().find("another grainbridge"), std::string::npos) << w.output();
  EXPECT_EQ(w.grainbridge("sweep '" + spec + "' --out '" + out + "' --resume --only-case gamma0_rpm30"), 2)
      << w.output();
  EXPECT_TRUE(stop_pipeline(sweep, step));
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  // A task beside another case's task runs; a second task of the same case does not.
  for (auto& e : fs::directory_iterator(w.dir))
    if (e.path().filename().string().rfind("alive.", 0) == 0) fs::remove(e.path());
  const pid_t task = start_slow_pipeline(
      w, "sweep '" + spec + "' --out '" + out + "' --resume --only-case gamma0_rpm20", step);
  ASSERT_GT(task, 0) << "the task's run step did not start";
  EXPECT_EQ(w.grainbridge("sweep '" + spec + "' --out '" + out + "' --resume --only-case gamma0_rpm30"), 0)
      << w.output();
  EXPECT_EQ(w.grainbridge("sweep '" + spec + "' --out '" + out + "' --resume --only-case gamma0_rpm20"), 2)
      << w.output();
  EXPECT_NE(w.output().find("another task of this case"), std::string::npos) << w.output();
  EXPECT_EQ(w.grainbridge("sweep '" + spec + "' --out '" + out + "' --resume --gather"), 2) << w.output();
  EXPECT_NE(w.output().find("another grainbridge"), std::string::npos) << w.output();
  EXPECT_TRUE(stop_pipeline(task, step));
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  EXPECT_EQ(w.grainbridge("sweep '" + spec + "' --out '" + out + "' --resume"), 0) << w.output();
}

// A train case whose analysis found no flowing layer (h_max 0: a run too short, a slipping bed)
// cannot be calibrated on. It failed the calibration of every case with calibrate's
// "--h-max: expected a number > 0, got 0", which named no case; the status now names it.
TEST(SweepCommand, ATrainCaseWithoutAFlowingLayerIsNamed) {
  Workspace w;
  std::ofstream(w.dir / "spec.toml")
      << "base_scene = \"scene.toml\"\n[grid]\nsurface_tension = [0.0, 0.073]\nrpm = [30.0]\n";
  EXPECT_EQ(
      w.grainbridge("sweep '" + (w.dir / "spec.toml").string() + "' --out '" + (w.dir / "out").string() + "'",
                    "FAKE_NO_LAYER=0.073"),
      1)
      << w.output();  // not predicted: no rheology file to fall back on
  std::ifstream in(w.dir / "out" / "report.json");
  const auto report = nlohmann::json::parse(in);
  const auto status = report["calibration"]["status"].get<std::string>();
  EXPECT_NE(status.find("gamma0.073_rpm30"), std::string::npos) << status;
  EXPECT_NE(status.find("h_max = 0"), std::string::npos) << status;
  EXPECT_EQ(status.find("gamma0_rpm30"), std::string::npos) << status;
  EXPECT_NE(w.output().find("gamma0.073_rpm30"), std::string::npos) << w.output();
}

TEST(SweepCommand, ABadSpecIsExitTwoNamingTheKey) {
  Workspace w;
  std::ofstream(w.dir / "spec.toml")
      << "base_scene = \"scene.toml\"\n[grid]\nsurface_tension = [0.0]\nrpm = \"fast\"\n";
  EXPECT_EQ(w.grainbridge("sweep '" + (w.dir / "spec.toml").string() + "' --out '" +
                          (w.dir / "out").string() + "'"),
            2);
  EXPECT_NE(w.output().find("grid.rpm"), std::string::npos) << w.output();
  EXPECT_FALSE(fs::exists(w.dir / "out" / "report.json"));
}

// The spec's [calibrate] keys are calibrate's options: a value the option refuses must be
// refused in the spec, before any DEM runs, and one it takes must be taken.
TEST(SweepCommand, TheCalibrateKeysTakeWhatCalibrateTakes) {
  Workspace w;
  std::ofstream(w.dir / "fields.h5") << "";
  for (const std::string key :
       {"shear_rate_factor", "surface_distance_d", "bed_fraction", "interface_distance_d",
        "min_inertial_number", "max_mu_error", "wall_distance_widths"})
    for (const std::string value : {"0.0", "1.0", "1.5"}) {
      std::ofstream(w.dir / "spec.toml") << "base_scene = \"scene.toml\"\n[grid]\nsurface_tension = [0.0]\n"
                                            "rpm = [10.0]\n[calibrate]\n"
                                         << key << " = " << value << "\n";
      w.grainbridge("sweep '" + (w.dir / "spec.toml").string() + "' --out '" + (w.dir / "out").string() +
                    "' --emit commands '" + (w.dir / "jobs").string() + "'");
      const bool spec_refuses = w.output().find("calibrate." + key) != std::string::npos;
      std::string flag = "--" + key;
      std::replace(flag.begin(), flag.end(), '_', '-');
      w.grainbridge("calibrate '" + (w.dir / "fields.h5").string() + "' --rpm 10 --out '" +
                    (w.dir / "r.toml").string() + "' " + flag + " " + value);
      const bool calibrate_refuses = w.output().find(flag + ":") != std::string::npos;
      EXPECT_EQ(spec_refuses, calibrate_refuses) << key << " = " << value << ": " << w.output();
    }
}

TEST(DemoCommand, RunsTheGivenSceneEndToEnd) {
  Workspace w;
  std::ofstream(w.dir / "given.toml") << "[rheology]\nmu_s = 0.38\nmu_2 = 0.64\nI_0 = 0.279\n";
  EXPECT_EQ(w.grainbridge("demo --scene '" + (w.dir / "scene.toml").string() + "' --rheology '" +
                          (w.dir / "given.toml").string() + "' --out '" + (w.dir / "demo").string() + "'"),
            0)
      << w.output();
  std::ifstream in(w.dir / "demo" / "report.json");
  const auto report = nlohmann::json::parse(in);
  ASSERT_EQ(report["cases"].size(), 6u);  // the grid of cases/sweeps/demo.toml on the given scene
  int test = 0;
  for (const auto& c : report["cases"]) {
    EXPECT_EQ(c["status"], "ok") << c.dump();
    test += c["role"] == "test" ? 1 : 0;
  }
  EXPECT_EQ(test, 2);
  EXPECT_EQ(report["calibration"]["source"], "calibrated");
  EXPECT_NE(w.output().find("theta fit"), std::string::npos) << w.output();  // the printed table
}

TEST(CalibrateCommand, AMissingFieldsFileIsExitTwo) {
  Workspace w;
  EXPECT_EQ(w.grainbridge("calibrate '" + (w.dir / "none.h5").string() + "' --rpm 15 --out '" +
                          (w.dir / "r.toml").string() + "'"),
            2);
  EXPECT_NE(w.output().find("none.h5"), std::string::npos) << w.output();
}

namespace {

std::vector<std::string> file_lines(const fs::path& file) {
  std::ifstream in(file);
  std::vector<std::string> out;
  for (std::string line; std::getline(in, line);) out.push_back(line);
  return out;
}

}  // namespace

// A sweep spread over a scheduler: one resumable `--only-case` command per case, then the report
// command, gives the report a local sweep gives.
TEST(SweepCommand, EmittedCaseCommandsAndTheReportCommandGiveTheLocalReport) {
  Workspace w;
  const auto spec = (w.dir / "spec.toml").string(), out = (w.dir / "out").string();
  std::ofstream(spec) << "base_scene = \"scene.toml\"\n[grid]\nsurface_tension = [0.0, 0.073]\n"
                         "rpm = [20.0, 25.0, 30.0]\ntest_rpm = [20.0]\n";
  ASSERT_EQ(w.grainbridge("sweep '" + spec + "' --out '" + out + "' --emit commands '" +
                          (w.dir / "cmd").string() + "'"),
            0)
      << w.output();
  const auto commands = file_lines(w.dir / "cmd" / "commands.txt");
  ASSERT_EQ(commands.size(), 6u);
  EXPECT_NE(commands[0].find("--only-case 'gamma0_rpm20'"), std::string::npos) << commands[0];
  EXPECT_NE(commands[0].find("--exe '" + (w.dir / "fake").string() + "'"), std::string::npos) << commands[0];
  int failed = 0;
  for (const auto& line : commands) {
    const int status =
        std::system(("FAKE_LOG_DIR='" + w.dir.string() + "' " + line + " > /dev/null 2>&1").c_str());
    failed += WIFEXITED(status) && WEXITSTATUS(status) == 1;
  }
  EXPECT_EQ(failed, 2);                                     // the two 25 rpm runs fail, each in its own task
  EXPECT_FALSE(fs::exists(w.dir / "out" / "report.json"));  // a task reports nothing
  const auto report_line = file_lines(w.dir / "cmd" / "report_command.txt").at(0);
  EXPECT_NE(report_line.find(" --gather"), std::string::npos) << report_line;
  const auto runs_before = file_lines(w.dir / "calls.log").size();
  const int status =
      std::system(("FAKE_LOG_DIR='" + w.dir.string() + "' " + report_line + " > /dev/null 2>&1").c_str());
  EXPECT_EQ(WEXITSTATUS(status), 1);
  const auto calls = file_lines(w.dir / "calls.log");
  for (std::size_t k = runs_before; k < calls.size(); ++k)  // the report job runs no case step again
    EXPECT_TRUE(calls[k].rfind("calibrate", 0) == 0 || calls[k].rfind("predict", 0) == 0) << calls[k];
  std::ifstream in(w.dir / "out" / "report.json");
  const auto report = nlohmann::json::parse(in);
  ASSERT_EQ(report["cases"].size(), 6u);
  EXPECT_EQ(report["summary"]["cases_ok"].get<int>(), 4);
  EXPECT_NEAR(report["fits"]["theta_vs_C_E"]["slope"].get<double>(), 10.0, 1e-9);
  for (const auto& c : report["cases"]) {
    if (c["directory"].get<std::string>().find("rpm25") == std::string::npos) continue;
    EXPECT_NE(c["status"].get<std::string>().find("not finished at run"), std::string::npos) << c.dump();
  }
}

// Steps that end before the drum turns leave nothing to analyse: a local sweep refuses them before
// any DEM runs, and so must --emit, before it writes tasks that would each be refused on the cluster.
TEST(SweepCommand, EmitRefusesStepsThatEndBeforeTheDrumTurns) {
  Workspace w;
  const auto spec = (w.dir / "spec.toml").string();
  std::ofstream(spec) << "base_scene = \"scene.toml\"\n[grid]\nsurface_tension = [0.0]\nrpm = [20.0]\n";
  for (const std::string kind : {"commands", "slurm"}) {
    const auto dir = w.dir / kind;
    EXPECT_EQ(w.grainbridge("sweep '" + spec + "' --out '" + (w.dir / "out").string() +
                            "' --steps 10 --emit " + kind + " '" + dir.string() + "'"),
              2)
        << kind;
    EXPECT_NE(w.output().find("--steps 10: the runs would end at"), std::string::npos) << w.output();
    EXPECT_FALSE(fs::exists(dir)) << kind;
  }
  std::ofstream(spec, std::ios::app) << "[run]\nsteps = 10\n";
  EXPECT_EQ(w.grainbridge("sweep '" + spec + "' --out '" + (w.dir / "out").string() + "' --emit commands '" +
                          (w.dir / "jobs").string() + "'"),
            2);
  EXPECT_NE(w.output().find("nothing to analyse"), std::string::npos) << w.output();
}

// The report job gathers what the tasks left: after the spec or the base scene changed, a task's
// steps are of other inputs, and reporting them as this spec's results would mix two specs.
TEST(SweepCommand, GatherRefusesStepsOfAnotherSpecOrScene) {
  Workspace w;
  const auto spec = (w.dir / "spec.toml").string(), out = (w.dir / "out").string();
  const std::string grid =
      "base_scene = \"scene.toml\"\n[grid]\nsurface_tension = [0.0]\nrpm = [20.0, 30.0]\n";
  std::ofstream(spec) << grid;
  ASSERT_EQ(w.grainbridge("sweep '" + spec + "' --out '" + out + "' --emit commands '" +
                          (w.dir / "cmd").string() + "'"),
            0)
      << w.output();
  for (const auto& line : file_lines(w.dir / "cmd" / "commands.txt"))
    ASSERT_EQ(std::system(("FAKE_LOG_DIR='" + w.dir.string() + "' " + line + " > /dev/null 2>&1").c_str()),
              0);
  const auto gather = "sweep '" + spec + "' --out '" + out + "' --resume --gather";
  ASSERT_EQ(w.grainbridge(gather), 0) << w.output();  // as the tasks ran it
  const auto statuses = [&] {
    std::ifstream in(w.dir / "out" / "report.json");
    const auto report = nlohmann::json::parse(in);
    std::vector<std::string> out;
    for (const auto& c : report["cases"]) out.push_back(c["status"].get<std::string>());
    return out;
  };
  std::ofstream(spec) << grid << "[coarse_grain]\nwidth_d = 2.0\n";
  EXPECT_EQ(w.grainbridge(gather), 1) << w.output();
  for (const auto& status : statuses())
    EXPECT_NE(status.find("not finished at coarse-grain: "), std::string::npos) << status;
  EXPECT_NE(statuses()[0].find("records other inputs"), std::string::npos) << statuses()[0];
  std::ofstream(spec) << grid;
  const fs::path scene = w.dir / "out" / "cases" / "gamma0_rpm20" / "scene.toml";
  const auto scene_before = file_lines(scene);
  std::ofstream(w.dir / "scene.toml", std::ios::app) << "[time]\nduration = 3.0\n";
  EXPECT_EQ(w.grainbridge(gather), 1) << w.output();
  for (const auto& status : statuses())
    EXPECT_NE(status.find("not finished at run: "), std::string::npos) << status;
  EXPECT_EQ(file_lines(scene), scene_before) << "the scene beside the run is the one it ran";
}

TEST(SweepCommand, EmitsASlurmArrayAndADependentReportJob) {
  Workspace w;
  const auto spec = (w.dir / "spec.toml").string();
  std::ofstream(spec)
      << "base_scene = \"scene.toml\"\n[grid]\nsurface_tension = [0.0, 0.073]\nrpm = [20.0, 30.0]\n";
  const auto dir = w.dir / "slurm";
  ASSERT_EQ(w.grainbridge("sweep '" + spec + "' --out '" + (w.dir / "out").string() +
                          "' --threads 4 --emit slurm '" + dir.string() + "'"),
            0)
      << w.output();
  std::ifstream in(dir / "cases.slurm");
  const std::string cases{std::istreambuf_iterator<char>(in), {}};
  EXPECT_NE(cases.find("#SBATCH --array=0-3\n"), std::string::npos) << cases;
  EXPECT_NE(cases.find("#SBATCH --cpus-per-task=4\n"), std::string::npos) << cases;
  for (const char* name : {"'gamma0_rpm20'", "'gamma0_rpm30'", "'gamma0.073_rpm20'", "'gamma0.073_rpm30'"})
    EXPECT_NE(cases.find(name), std::string::npos) << name;
  EXPECT_NE(cases.find("--only-case \"${cases[$SLURM_ARRAY_TASK_ID]}\""), std::string::npos) << cases;
  std::ifstream submit_in(dir / "submit.sh");
  const std::string submit{std::istreambuf_iterator<char>(submit_in), {}};
  EXPECT_NE(submit.find("--dependency=afterany:"), std::string::npos) << submit;
  for (const char* file : {"cases.slurm", "report.slurm", "submit.sh"}) {
    EXPECT_EQ(std::system(("bash -n '" + (dir / file).string() + "'").c_str()), 0)
        << file << ": not valid shell";
    EXPECT_NE(fs::status(dir / file).permissions() & fs::perms::owner_exec, fs::perms::none) << file;
  }
  EXPECT_EQ(w.grainbridge("sweep '" + spec + "' --out x --emit pbs '" + dir.string() + "'"), 2);
  EXPECT_NE(w.output().find("option --emit"), std::string::npos) << w.output();
  EXPECT_EQ(w.grainbridge("sweep '" + spec + "' --out x --only-case gamma1_rpm1"), 2);
  EXPECT_NE(w.output().find("its cases: gamma0_rpm20"), std::string::npos) << w.output();
}

// One task, the gathering and the tasks' scripts are three ways to run a sweep: --only-case with
// --gather had run the task and exited 1, and --emit had written every case's task, ignoring
// --only-case.
TEST(SweepCommand, OnlyCaseGatherAndEmitExcludeEachOther) {
  Workspace w;
  const auto spec = (w.dir / "spec.toml").string();
  std::ofstream(spec) << "base_scene = \"scene.toml\"\n[grid]\nsurface_tension = [0.0]\nrpm = [20.0, 30.0]\n";
  const std::string sweep = "sweep '" + spec + "' --out '" + (w.dir / "out").string() + "' ";
  const std::string emit = "--emit commands '" + (w.dir / "jobs").string() + "'";
  using Refused = std::pair<std::string, std::string>;  // options, the option the message names
  for (const auto& [options, named] :
       {Refused{"--only-case gamma0_rpm20 --gather", "--only-case"},
        Refused{"--only-case gamma0_rpm20 " + emit, "--emit"}, Refused{"--gather " + emit, "--emit"}}) {
    EXPECT_EQ(w.grainbridge(sweep + options), 2) << options << "\n" << w.output();
    EXPECT_NE(w.output().find("excludes"), std::string::npos) << w.output();
    EXPECT_NE(w.output().find(named), std::string::npos) << w.output();
  }
  EXPECT_FALSE(fs::exists(w.dir / "jobs")) << "--emit wrote the scripts";
  EXPECT_FALSE(fs::exists(w.dir / "calls.log")) << "a step ran";
}
