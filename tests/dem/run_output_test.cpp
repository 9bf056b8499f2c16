// What `run` writes and when: VTK at its own interval, energy.csv one appended row per snapshot,
// a restart that drops a torn last row and continues the file, and contacts at their own interval
// across restarts.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "common/error.hpp"
#include "common/file_lock.hpp"
#include "common/snapshot_layout.hpp"
#include "dem/simulation/run.hpp"
#include "dem_test_support.hpp"

namespace grainbridge::dem {
namespace {

namespace fs = std::filesystem;
using namespace testing;

// Three beads dropped onto the plane y = 0, 0.1 s, snapshots every 0.01 s, VTK every 0.04 s.
Scene dropped_beads(const fs::path& out, double duration) {
  Scene s = bare_scene(material(1e7, 0.25, 2460, 0.5, 0.3), 2e-5);
  s.gravity = Vec3(0, -9.81, 0);
  s.planes.push_back(PlaneWall{});
  for (int k = 0; k < 3; ++k)
    s.particles.push_back(sphere(Vec3(3e-3 * k, 2e-3 + 1e-3 * k, 0), Vec3::Zero(), 1e-3));
  s.time.duration = duration;
  s.output.directory = out.string();
  s.output.snapshot_interval = 0.01;
  s.output.vtk_interval = 0.04;
  s.output.checkpoint_interval = 0.05;
  return s;
}

std::vector<std::string> lines(const fs::path& file) {
  std::ifstream in(file);
  std::vector<std::string> out;
  for (std::string line; std::getline(in, line);) out.push_back(line);
  return out;
}

int files_starting(const fs::path& dir, const std::string& prefix) {
  int n = 0;
  for (const auto& e : fs::directory_iterator(dir)) n += e.path().filename().string().rfind(prefix, 0) == 0;
  return n;
}

class RunOutput : public ::testing::Test {
 protected:
  void SetUp() override {
    dir = fs::temp_directory_path() / ("grainbridge_run_output_" + std::to_string(::getpid()));
    fs::remove_all(dir);
  }
  void TearDown() override {
    fs::remove_all(dir);
    fs::remove_all(aside());
  }
  fs::path aside() const { return dir.string() + "_aside"; }
  void run(const Scene& s, std::optional<fs::path> restart = std::nullopt, std::optional<fs::path> out = {}) {
    RunOptions o;
    o.output_directory = out.value_or(dir);
    o.threads = 1;
    o.restart = restart;
    std::ostringstream log;
    run_scene(s, o, log);
  }
  fs::path dir;
};

// The command line caps --threads; a program calling run_scene gets the same cap as bad input,
// before any output, not libgomp's segmentation fault (common/thread_limit.hpp).
TEST_F(RunOutput, MoreThreadsThanTheLimitAreRefusedBeforeAnyOutput) {
  RunOptions o;
  o.output_directory = dir;
  o.threads = 100000;
  std::ostringstream log;
  try {
    run_scene(dropped_beads(dir, 0.1), o, log);
    FAIL() << "ran with 100000 threads";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("100000 threads; expected at most 1024"), std::string::npos)
        << e.what();
  }
  EXPECT_FALSE(fs::exists(dir / "energy.csv"));
}

TEST_F(RunOutput, VtkFramesComeAtTheirOwnIntervalAndEnergyRowsAtEverySnapshot) {
  run(dropped_beads(dir, 0.1));
  EXPECT_EQ(files_starting(dir / "vtk", "particles_"), 4);  // t = 0, 0.04, 0.08 and the end
  const auto rows = lines(dir / "energy.csv");
  ASSERT_EQ(rows.size(), 1u + 11u);  // header, t = 0, 0.01, ..., 0.1
  EXPECT_EQ(rows.front().rfind("time,", 0), 0u);
  EXPECT_NEAR(std::stod(rows.back()), 0.1, 1e-9);
}

TEST_F(RunOutput, ARestartDropsATornLastRowAndContinuesTheFile) {
  run(dropped_beads(dir, 0.1));
  const auto before = lines(dir / "energy.csv");
  {
    std::ofstream torn(dir / "energy.csv", std::ios::app);
    torn << "0.1";  // the row of t = 0.11 cut by a crash: it reads as t = 0.1, and has no newline
  }
  run(dropped_beads(dir, 0.2), dir / "checkpoint.h5");
  const auto after = lines(dir / "energy.csv");
  ASSERT_EQ(after.size(), before.size() + 10u);  // t = 0.11 ... 0.2 appended
  for (std::size_t k = 0; k < before.size(); ++k) EXPECT_EQ(after[k], before[k]);
  for (std::size_t k = 1; k < after.size(); ++k) {
    EXPECT_EQ(std::count(after[k].begin(), after[k].end(), ','),
              std::count(after[0].begin(), after[0].end(), ','))
        << after[k];
    if (k > 1) {
      EXPECT_GT(std::stod(after[k]), std::stod(after[k - 1]));
    }
  }
  EXPECT_NEAR(std::stod(after.back()), 0.2, 1e-9);
}

// The time step puts the checkpoint at t = 0.050000000006 s, whose row reads 0.05000000001 s: the
// row's 10 digits round up past the checkpoint's time, and the restart must still keep it.
TEST_F(RunOutput, ARestartKeepsTheCheckpointsOwnRowWhenItsPrintedTimeRoundsUp) {
  const auto scene = [&](double duration) {
    Scene s = dropped_beads(dir, duration);
    s.time.step = 0.050000000006 / 2500;
    return s;
  };
  run(scene(0.1), std::nullopt, aside());
  run(scene(0.05));
  ASSERT_EQ(lines(dir / "energy.csv").back().rfind("0.05000000001,", 0), 0u)
      << "the case is not the one meant";
  run(scene(0.1), dir / "checkpoint.h5");
  EXPECT_EQ(lines(dir / "energy.csv"), lines(aside() / "energy.csv"));
}

// A shorter run into the same directory leaves none of the longer run's frames or checkpoint.
TEST_F(RunOutput, AFreshRunReplacesTheEarlierRunInItsDirectory) {
  run(dropped_beads(dir, 0.1));
  ASSERT_TRUE(fs::exists(dir / "checkpoint.h5"));
  run(dropped_beads(dir, 0.02));
  EXPECT_EQ(files_starting(dir / "vtk", "particles_"), 2);  // t = 0 and the end
  EXPECT_EQ(lines(dir / "energy.csv").size(), 1u + 3u);
  EXPECT_EQ(h5::File::open(dir / "checkpoint.h5").int_attribute("step"), 1000);  // the end, 0.02 s / 2e-5 s
}

// A second run into a directory that a run is writing had cleared the first one's files while it
// ran, both exiting 0. The directory's lock (DIR/.lock, held here as the first run would hold it)
// refuses it before it touches anything; once the lock is free the run goes ahead.
TEST_F(RunOutput, ARunIntoADirectoryAnotherRunIsWritingIsRefused) {
  run(dropped_beads(dir, 0.02));
  const auto earlier = lines(dir / "energy.csv");
  {
    const auto held = FileLock::try_acquire(dir / ".lock", true);
    ASSERT_TRUE(held);
    try {
      run(dropped_beads(dir, 0.04));
      ADD_FAILURE() << "a run into a locked directory went ahead";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("option --out: " + dir.string() +
                                           ": another grainbridge run, sweep or study is writing into it"),
                std::string::npos)
          << e.what();
    }
    EXPECT_TRUE(fs::exists(dir / "checkpoint.h5"));
    EXPECT_EQ(lines(dir / "energy.csv"), earlier);
  }
  run(dropped_beads(dir, 0.04));
  EXPECT_GT(lines(dir / "energy.csv").size(), earlier.size());
}

// A run the guard stops before its first checkpoint leaves none: the earlier run's checkpoint,
// which the stop message would point the user to, is gone with the rest of that run. A scene
// refused before it runs (a bead placed inside the plane) leaves the earlier run as it was.
TEST_F(RunOutput, AStoppedRunLeavesNoCheckpointOfTheEarlierRun) {
  run(dropped_beads(dir, 0.1));
  ASSERT_TRUE(fs::exists(dir / "checkpoint.h5"));
  const auto earlier = lines(dir / "energy.csv");
  Scene buried = dropped_beads(dir, 0.1);
  buried.particles[0].position.y() = 0.1e-3;  // 90 % of its radius inside the plane
  buried.max_overlap_ratio = 0.5;
  EXPECT_THROW(run(buried), InputError);
  EXPECT_TRUE(fs::exists(dir / "checkpoint.h5"));
  EXPECT_EQ(lines(dir / "energy.csv"), earlier);
  Scene thrown = dropped_beads(dir, 0.1);
  thrown.particles[0].position.y() = 1.05e-3;  // 0.05 mm above the plane, at 50 m/s: 1 mm a step
  thrown.particles[0].velocity.y() = -50.0;
  thrown.max_overlap_ratio = 0.5;
  EXPECT_THROW(run(thrown), RunError);
  EXPECT_FALSE(fs::exists(dir / "checkpoint.h5"));
  EXPECT_TRUE(fs::exists(dir / "summary.json"));  // the stopped run's own, written at the stop
}

// A directory where snapshots.h5 must go ends the run, and no half-made file is left beside it.
TEST_F(RunOutput, ASnapshotFileThatCannotTakeItsPlaceEndsTheRunAndLeavesNoTemporaryFile) {
  fs::create_directories(dir / "snapshots.h5");
  EXPECT_THROW(run(dropped_beads(dir, 0.02)), RunError);
  EXPECT_FALSE(fs::exists(dir / "snapshots.h5.tmp"));
}

// A restart may change the liquid, the output and the duration, nothing of the particles or walls.
TEST(RestartChanges, NameTheKeysARestartMustKeepAndNoneOfThoseItMayChange) {
  Scene before = dropped_beads("out", 0.1);
  Scene after = before;
  after.name = "renamed";
  after.time.duration = 0.3;
  after.time.settle = 0.2;  // fill dry, then wet: the wet bed settles before the drum turns
  after.output.snapshot_interval = 0.02;
  after.liquid = LiquidSettings{};
  EXPECT_TRUE(restart_changes(resolved_toml(before), resolved_toml(after)).empty());
  after.material.density = 2500;
  after.planes.push_back(PlaneWall{Vec3(0.1, 0, 0), -Vec3::UnitX()});
  const auto changes = restart_changes(resolved_toml(before), resolved_toml(after));
  ASSERT_EQ(changes.size(), 2u);
  EXPECT_EQ(changes[0].rfind("[material] density = 2500.0 (checkpoint: 2460.0)", 0), 0u) << changes[0];
  EXPECT_EQ(changes[1].rfind("walls = [", 0), 0u) << changes[1];
}

// With the automatic step the density also changes the step; the refusal had named the step
// ("set [time] step"), and doing so led only to a second refusal naming the density.
TEST_F(RunOutput, ARestartWithAnotherMaterialIsRefusedNamingTheKey) {
  for (const bool automatic_step : {false, true}) {
    Scene first = dropped_beads(dir, 0.05);
    if (automatic_step) first.time.step.reset();
    run(first);
    Scene denser = first;
    denser.time.duration = 0.1;
    denser.material.density = 2500;
    try {
      run(denser, dir / "checkpoint.h5");
      FAIL() << "restarted with another density";
    } catch (const InputError& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find("[material] density"), std::string::npos) << what;
      EXPECT_EQ(what.find("time step"), std::string::npos) << what;
    }
  }
}

// The run in `aside` stopped at 0.02 s; the checkpoint is of t = 0.05 s. Continuing it there would
// join the frames of two runs in one file.
TEST_F(RunOutput, ARestartIntoAnotherRunsDirectoryIsRefused) {
  run(dropped_beads(dir, 0.05));
  run(dropped_beads(aside(), 0.02), std::nullopt, aside());
  const auto before = lines(aside() / "energy.csv");
  try {
    run(dropped_beads(aside(), 0.1), dir / "checkpoint.h5", aside());
    FAIL() << "continued into another run's directory";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("holds the output of another run"), std::string::npos) << e.what();
  }
  EXPECT_EQ(lines(aside() / "energy.csv"), before) << "a refused restart must leave the files alone";
  run(dropped_beads(dir, 0.1), dir / "checkpoint.h5");  // its own directory: continues
  EXPECT_NEAR(std::stod(lines(dir / "energy.csv").back()), 0.1, 1e-9);
}

// A wet and a dry run of the same beads, both at t = 0.05 s, differ only in what a restart may
// change: the dry run's checkpoint had continued the wet run's files, joining two runs at a jump.
TEST_F(RunOutput, ARestartFromAnotherRunOfTheSameStepIsRefused) {
  Scene wet = dropped_beads(dir, 0.05);
  LiquidSettings liquid;
  liquid.properties.surface_tension = 0.073;
  wet.liquid = liquid;
  run(wet);
  run(dropped_beads(aside(), 0.05), std::nullopt, aside());
  const auto before = lines(dir / "energy.csv");
  Scene longer = wet;
  longer.time.duration = 0.1;
  try {
    run(longer, aside() / "checkpoint.h5");
    FAIL() << "continued the wet run's files from the dry run's checkpoint";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("its snapshots.h5 began as a run of another scene than the checkpoint's run:"),
              std::string::npos)
        << what;
    EXPECT_NE(what.find("[liquid] surface_tension = 0.072999999999999995 (checkpoint: not set)"),
              std::string::npos)
        << what;
  }
  EXPECT_EQ(lines(dir / "energy.csv"), before);
  // A restart that changes the liquid stays the run it was; a second restart into its files goes on.
  Scene drier = longer;
  drier.liquid->properties.surface_tension = 0.05;
  run(drier, dir / "checkpoint.h5");
  drier.time.duration = 0.12;
  run(drier, dir / "checkpoint.h5");
  EXPECT_NEAR(std::stod(lines(dir / "energy.csv").back()), 0.12, 1e-9);
}

// A restart whose scene ends before its checkpoint ran no step, exit 0, and its resolved.toml
// gave a duration that ended before the frames did.
TEST_F(RunOutput, ARestartOfAShorterDurationThanItsCheckpointIsRefused) {
  run(dropped_beads(dir, 0.05));
  const auto resolved = lines(dir / "resolved.toml");
  try {
    run(dropped_beads(dir, 0.02), dir / "checkpoint.h5");
    FAIL() << "restarted past the scene's end";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("the checkpoint is at t = 0.05 s, after the scene's end, [time] "
                                         "settle + duration = 0.02 s"),
              std::string::npos)
        << e.what();
  }
  EXPECT_EQ(lines(dir / "resolved.toml"), resolved);
  run(dropped_beads(dir, 0.05), dir / "checkpoint.h5");  // at its end: nothing to run, not an error
}

// A restart from an earlier checkpoint drops the later frames from vtk/ as from the indexes.
TEST_F(RunOutput, ARestartFromAnEarlierCheckpointRemovesTheLaterVtkFrames) {
  run(dropped_beads(dir, 0.05));
  fs::copy_file(dir / "checkpoint.h5", dir / "early.h5");
  run(dropped_beads(dir, 0.1), dir / "checkpoint.h5");
  ASSERT_EQ(files_starting(dir / "vtk", "particles_"), 5);  // t = 0, 0.04, 0.05 and 0.08, 0.1
  run(dropped_beads(dir, 0.06), dir / "early.h5");
  // Kept: t = 0, 0.04 and 0.05 (the checkpoint's step), then the new end, 0.06.
  EXPECT_EQ(files_starting(dir / "vtk", "particles_"), 4);
  const auto index = lines(dir / "particles.pvd");
  EXPECT_EQ(std::count_if(index.begin(), index.end(),
                          [](const std::string& l) { return l.find("<DataSet") != std::string::npos; }),
            4);
  for (const auto& e : fs::directory_iterator(dir / "vtk")) {
    const std::string name = e.path().filename().string();
    EXPECT_TRUE(std::any_of(index.begin(), index.end(),
                            [&](const std::string& l) { return l.find(name) != std::string::npos; }) ||
                name.rfind("drum_", 0) == 0)
        << name << " is in no index";
  }
}

// 1 where a frame of snapshots.h5 records its contacts; frames that do not hold no contact rows.
std::vector<int> contacts_recorded(const fs::path& snapshots) {
  const h5::Location file = snapshot_layout::open_snapshots(snapshots);
  std::vector<int> recorded;
  for (std::size_t f = 0; f < snapshot_layout::committed_frames(file); ++f) {
    const Frame frame = snapshot_layout::read_frame(file, f);
    if (!frame.contacts_recorded) {
      EXPECT_EQ(frame.contacts.size(), 0u) << "frame " << f;
    }
    recorded.push_back(frame.contacts_recorded ? 1 : 0);
  }
  return recorded;
}

TEST_F(RunOutput, ContactsComeAtTheirOwnIntervalAlsoAcrossARestart) {
  Scene s = dropped_beads(dir, 0.1);
  s.output.contact_interval = 0.03;
  run(s);
  // Snapshots every 0.01 s; contacts at t = 0, 0.03, 0.06, 0.09 and the end.
  EXPECT_EQ(contacts_recorded(dir / "snapshots.h5"), (std::vector<int>{1, 0, 0, 1, 0, 0, 1, 0, 0, 1, 1}));
  const Frame settled = snapshot_layout::read_frame(snapshot_layout::open_snapshots(dir / "snapshots.h5"), 9);
  EXPECT_EQ(settled.contacts.size(), 3u);  // the three beads rest on the plane
  s.time.duration = 0.2;
  run(s, dir / "checkpoint.h5");
  // The schedule continues: 0.12, 0.15, 0.18 and the new end.
  EXPECT_EQ(contacts_recorded(dir / "snapshots.h5"),
            (std::vector<int>{1, 0, 0, 1, 0, 0, 1, 0, 0, 1, 1, 0, 1, 0, 0, 1, 0, 0, 1, 0, 1}));
}

// A checkpoint can fall between a contact instant (t = 0.05) and the snapshot that records it
// (t = 0.06). A restart from it still records those contacts: the continued file reads as the
// uninterrupted run's, frame for frame.
TEST_F(RunOutput, ARestartBetweenAContactInstantAndItsSnapshotStillRecordsIt) {
  Scene s = dropped_beads(dir, 0.1);
  s.output.snapshot_interval = 0.02;
  s.output.contact_interval = 0.05;
  run(s);
  const auto uninterrupted = contacts_recorded(dir / "snapshots.h5");
  EXPECT_EQ(uninterrupted, (std::vector<int>{1, 0, 0, 1, 0, 1}));  // t = 0, 0.02, ..., 0.1
  fs::create_directories(aside());
  fs::copy_file(dir / "snapshots.h5", aside() / "uninterrupted.h5");
  // The checkpoint of t = 0.05, from a run of the same steps that ends there.
  Scene early = s;
  early.time.duration = 0.05;
  run(early, std::nullopt, aside() / "early");
  run(s, aside() / "early" / "checkpoint.h5");  // drops the frames after 0.05 and makes them again
  EXPECT_EQ(contacts_recorded(dir / "snapshots.h5"), uninterrupted);
  const h5::Location a = snapshot_layout::open_snapshots(aside() / "uninterrupted.h5");
  const h5::Location b = snapshot_layout::open_snapshots(dir / "snapshots.h5");
  ASSERT_EQ(snapshot_layout::committed_frames(b), snapshot_layout::committed_frames(a));
  for (std::size_t f = 0; f < snapshot_layout::committed_frames(a); ++f) {
    const Frame x = snapshot_layout::read_frame(a, f), y = snapshot_layout::read_frame(b, f);
    EXPECT_EQ(x.step, y.step) << "frame " << f;
    EXPECT_EQ(x.position, y.position) << "frame " << f;
    EXPECT_EQ(x.contacts.force_normal, y.contacts.force_normal) << "frame " << f;
  }
}

}  // namespace
}  // namespace grainbridge::dem
