// The DEM over MPI ranks (docs/parallel.md), run as a user runs it: `mpirun -np N grainbridge run`.
// The run does not depend on the number of ranks: checkpoints, snapshots and energy.csv are compared
// bit for bit with a single process.
#include <gtest/gtest.h>
#include <toml++/toml.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "common/hdf5.hpp"
#include "common/snapshot_layout.hpp"
#include "tests/e2e/program.hpp"

namespace {

namespace fs = std::filesystem;
using grainbridge::Frame;
namespace h5 = grainbridge::h5;

// Named after the build tree too (tests/CMakeLists.txt): the suites of two trees may run at once.
fs::path scratch(const std::string& name) {
  const std::string tree = std::to_string(std::hash<std::string>{}(GRAINBRIDGE_BINARY));
  const fs::path dir = fs::temp_directory_path() / ("grainbridge_parallel_" + tree + "_" + name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

std::string q(const fs::path& p) { return "'" + p.string() + "'"; }

// The quick wet drum turning after 0.02 s of settling, so that a short run has bridges forming and
// breaking and particles crossing between the ranks' boxes.
fs::path quick_wet_scene(const fs::path& dir, bool sort) {
  auto scene =
      toml::parse_file((fs::path(GRAINBRIDGE_SOURCE_DIR) / "cases" / "drum_quick_wet.toml").string());
  scene["time"].as_table()->insert_or_assign("settle", 0.02);
  scene["output"].as_table()->insert_or_assign("vtk", false);
  scene["output"].as_table()->insert_or_assign("snapshot_interval", 0.02);
  if (sort) {
    if (!scene["neighbour"]) scene.insert("neighbour", toml::table{});
    scene["neighbour"].as_table()->insert_or_assign("sort", true);
  }
  const fs::path path = dir / "scene.toml";
  std::ofstream out(path);
  out << toml::toml_formatter(scene) << "\n";
  return path;
}

nlohmann::json summary(const fs::path& run) {
  std::ifstream in(run / "summary.json");
  return nlohmann::json::parse(in);
}

void run_ok(int ranks, const std::string& args, const fs::path& log) {
  const int status = ranks == 0 ? program::run(args, log) : program::mpirun(ranks, args, log);
  ASSERT_EQ(status, 0) << args << " on " << ranks << " ranks\n" << program::read(log);
}

// Every dataset of `a` equals `b`'s, bit for bit (read as doubles, exact for the integer columns).
void expect_same_datasets(const h5::Location& a, const h5::Location& b, const std::string& path = "") {
  for (const std::string& name : a.children()) {
    const std::string where = path + "/" + name;
    ASSERT_TRUE(b.exists(name)) << where;
    bool is_group = true;  // a group has no shape
    try {
      a.shape(name);
      is_group = false;
    } catch (const std::exception&) {
    }
    if (is_group) {
      expect_same_datasets(a.group(name), b.group(name), where);
      continue;
    }
    const auto x = a.read<double>(name), y = b.read<double>(name);
    ASSERT_EQ(x.dims, y.dims) << where;
    std::size_t differ = 0, first = 0;
    for (std::size_t k = 0; k < x.data.size(); ++k)
      if (std::memcmp(&x.data[k], &y.data[k], sizeof(double)) != 0 && differ++ == 0) first = k;
    EXPECT_EQ(differ, 0u) << where << ": first at " << first << ": " << x.data[first] << " vs "
                          << y.data[first];
  }
}

void expect_same_checkpoint(const fs::path& a, const fs::path& b) {
  const h5::File fa = h5::File::open(a), fb = h5::File::open(b);
  expect_same_datasets(fa, fb);
  for (const char* name : {"step"}) EXPECT_EQ(fa.int_attribute(name), fb.int_attribute(name)) << name;
  for (const char* name : {"time", "drum_angle", "initial_energy", "max_overlap_ratio", "wall_work"})
    EXPECT_EQ(fa.double_attribute(name), fb.double_attribute(name)) << name;
}

// The snapshot frames at the steps both runs recorded (a run cut by --steps adds a frame where it
// stops), particles and contacts, bit for bit.
void expect_same_frames(const fs::path& a, const fs::path& b) {
  namespace layout = grainbridge::snapshot_layout;
  const h5::File fa = h5::File::open(a), fb = h5::File::open(b);
  std::map<std::int64_t, std::size_t> in_b;
  for (std::size_t f = 0; f < layout::committed_frames(fb); ++f) in_b[layout::read_frame(fb, f).step] = f;
  std::size_t compared = 0;
  for (std::size_t f = 0; f < layout::committed_frames(fa); ++f) {
    const Frame x = layout::read_frame(fa, f);
    if (!in_b.contains(x.step)) continue;
    const Frame y = layout::read_frame(fb, in_b[x.step]);
    ++compared;
    ASSERT_EQ(x.id, y.id) << "step " << x.step;
    for (std::size_t i = 0; i < x.size(); ++i) {
      ASSERT_EQ(x.position[i], y.position[i]) << "step " << x.step << ", particle " << x.id[i];
      ASSERT_EQ(x.velocity[i], y.velocity[i]) << "step " << x.step << ", particle " << x.id[i];
      ASSERT_EQ(x.angular_velocity[i], y.angular_velocity[i])
          << "step " << x.step << ", particle " << x.id[i];
      ASSERT_EQ(x.force[i], y.force[i]) << "step " << x.step << ", particle " << x.id[i];
    }
    ASSERT_EQ(x.contacts.pairs, y.contacts.pairs) << "step " << x.step;
    for (std::size_t c = 0; c < x.contacts.pairs.size(); ++c) {
      ASSERT_EQ(x.contacts.force_normal[c], y.contacts.force_normal[c])
          << "step " << x.step << ", contact " << c;
      ASSERT_EQ(x.contacts.force_tangential[c], y.contacts.force_tangential[c]) << "step " << x.step;
      ASSERT_EQ(x.contacts.force_capillary[c], y.contacts.force_capillary[c]) << "step " << x.step;
      ASSERT_EQ(x.contacts.bridge[c], y.contacts.bridge[c]) << "step " << x.step;
    }
  }
  EXPECT_GE(compared, 3u);
}

std::map<std::string, std::vector<std::string>> energy_rows(const fs::path& csv) {
  std::ifstream in(csv);
  std::map<std::string, std::vector<std::string>> rows;
  std::string line;
  std::getline(in, line);  // header
  while (std::getline(in, line)) {
    std::vector<std::string> cells;
    std::stringstream s(line);
    for (std::string cell; std::getline(s, cell, ',');) cells.push_back(cell);
    rows[cells.at(0)] = cells;
  }
  return rows;
}

// energy.csv at the times both runs wrote, every column as printed.
void expect_same_energy(const fs::path& a, const fs::path& b) {
  const auto ra = energy_rows(a), rb = energy_rows(b);
  std::size_t compared = 0;
  for (const auto& [time, x] : ra) {
    if (!rb.contains(time)) continue;
    ++compared;
    EXPECT_EQ(x, rb.at(time)) << "t = " << time;
  }
  EXPECT_GE(compared, 3u);
}

void expect_same_run(const fs::path& a, const fs::path& b) {
  expect_same_checkpoint(a / "checkpoint.h5", b / "checkpoint.h5");
  expect_same_frames(a / "snapshots.h5", b / "snapshots.h5");
  expect_same_energy(a / "energy.csv", b / "energy.csv");
}

TEST(RankCount, WetDrumIsTheSameBitForBitOnOneTwoAndThreeRanks) {
  const fs::path dir = scratch("ranks");
  const fs::path scene = quick_wet_scene(dir, false);
  const std::string args = "run " + q(scene) + " --steps 4000 --threads 1 --out ";
  run_ok(0, args + q(dir / "one"), dir / "one.log");
  run_ok(2, args + q(dir / "two"), dir / "two.log");
  run_ok(3, args + q(dir / "three"), dir / "three.log");
  for (const char* run : {"two", "three"}) {
    SCOPED_TRACE(run);
    expect_same_run(dir / "one", dir / run);
    const nlohmann::json s = summary(dir / run);
    EXPECT_EQ(s["ranks"], std::string(run) == "two" ? 2 : 3);
    EXPECT_GT(s["decomposition"]["migrations"].get<int>(), 20)
        << "the test must move particles between ranks";
    EXPECT_GT(s["decomposition"]["ghosts"].get<int>(), 100);
    EXPECT_GT(s["decomposition"]["most_pairs"].get<int>(), 0);
    EXPECT_LT(s["decomposition"]["most_pairs"].get<int>(), s["decomposition"]["pairs"].get<int>());
    EXPECT_EQ(s["particles"], 2000);
  }
}

TEST(RankCount, SortedWetDrumIsTheSameBitForBitOnTwoRanksWithOneThreadEach) {
  const fs::path dir = scratch("sorted");
  const fs::path scene = quick_wet_scene(dir, true);
  run_ok(0, "run " + q(scene) + " --steps 3000 --threads 2 --out " + q(dir / "one"), dir / "one.log");
  run_ok(2, "run " + q(scene) + " --steps 3000 --threads 1 --out " + q(dir / "two"), dir / "two.log");
  expect_same_run(dir / "one", dir / "two");
  EXPECT_GT(summary(dir / "two")["spatial_sorts"].get<int>(), 10);
}

// A checkpoint is the whole system whatever the rank count: written by 2 ranks, it continues on 3
// and on a single process as the uninterrupted run does.
TEST(Restart, CheckpointOfTwoRanksContinuesOnThreeAndOnOne) {
  const fs::path dir = scratch("restart");
  const fs::path scene = quick_wet_scene(dir, false);
  run_ok(0, "run " + q(scene) + " --steps 3000 --threads 1 --out " + q(dir / "whole"), dir / "whole.log");
  run_ok(2, "run " + q(scene) + " --steps 1500 --threads 1 --out " + q(dir / "first"), dir / "first.log");
  for (const char* next : {"on_three", "on_one"}) {
    fs::copy(dir / "first", dir / next, fs::copy_options::recursive);
    const std::string args = "run " + q(scene) + " --steps 1500 --threads 1 --restart " +
                             q(dir / next / "checkpoint.h5") + " --out " + q(dir / next);
    run_ok(std::string(next) == "on_three" ? 3 : 0, args, dir / (std::string(next) + ".log"));
    SCOPED_TRACE(next);
    expect_same_run(dir / "whole", dir / next);
  }
}

// Four wet beads in a row, touching, glide along x through the cut between the two ranks' boxes
// while they spin the same way (so their surfaces slide against each other at each contact): their bridges
// and tangential springs cross with them, and every force stays what a single process computes.
std::string gliding_row() {
  std::ostringstream s;
  s.precision(17);
  s << "name = \"gliding-row\"\n[material]\nyoungs_modulus = 1e7\nsliding_friction = 0.5\n"
    << "rolling_model = \"none\"\n[particles]\n";
  const double r = 1e-3, spacing = 2 * r - 2e-6;
  for (int k = 0; k < 4; ++k)
    s << "[[particles.list]]\nposition = [" << (k - 1.5) * spacing
      << ", 0.0, 0.0]\nvelocity = [1.0, 0.0, 0.0]\n"
      << "angular_velocity = [0.0, 0.0, 200.0]\nradius = " << r << "\n";
  s << "[liquid]\nsurface_tension = 0.073\n[time]\nsettle = 0.0\nduration = "
       "0.008\n[output]\nsnapshot_interval = 0.0005\n";
  return s.str();
}

TEST(Migration, BridgedSpinningPairsCrossTheCutWithTheirHistories) {
  const fs::path dir = scratch("migration");
  std::ofstream(dir / "row.toml") << gliding_row();
  run_ok(0, "run " + q(dir / "row.toml") + " --out " + q(dir / "one"), dir / "one.log");
  run_ok(2, "run " + q(dir / "row.toml") + " --out " + q(dir / "two"), dir / "two.log");
  expect_same_run(dir / "one", dir / "two");
  const nlohmann::json s = summary(dir / "two");
  EXPECT_GE(s["decomposition"]["migrations"].get<int>(), 2);
  // The row is still held together by three bridges, each with a loaded tangential spring.
  const h5::File ck = h5::File::open(dir / "two" / "checkpoint.h5");
  const auto bridged = ck.group("pairs").read<double>("bridged").data;
  const auto springs = ck.group("pairs").read<double>("tangential").data;
  ASSERT_EQ(bridged.size(), 3u);
  for (std::size_t k = 0; k < 3; ++k) {
    EXPECT_EQ(bridged[k], 1.0);
    EXPECT_GT(std::hypot(springs[3 * k], springs[3 * k + 1], springs[3 * k + 2]), 0.0);
  }
}

// Four soft beads in a row; the second 0.1 mm from the first, or, with `closing`, 1.1 mm away and
// coming at 100 m/s.
std::string bead_row(bool closing) {
  std::ostringstream s;
  s << "name = \"row\"\n[material]\nyoungs_modulus = 1e7\n[particles]\n"
    << "[[particles.list]]\nposition = [0.0, 0.0, 0.0]\nradius = 1e-3\n"
    << "[[particles.list]]\nposition = [" << (closing ? "2.1e-3" : "1.0e-3") << ", 0.0, 0.0]\nradius = 1e-3\n"
    << (closing ? "velocity = [-100.0, 0.0, 0.0]\n" : "")
    << "[[particles.list]]\nposition = [5.0e-3, 0.0, 0.0]\nradius = 1e-3\n"
    << "[[particles.list]]\nposition = [8.0e-3, 0.0, 0.0]\nradius = 1e-3\n[time]\nduration = 0.01\n";
  return s.str();
}

TEST(Failure, AnUnstableRunStopsEveryRankWithOneMessageAndExit1) {
  const fs::path dir = scratch("unstable");
  std::ofstream(dir / "closing.toml") << bead_row(true);
  const fs::path log = dir / "log.txt";
  EXPECT_EQ(program::mpirun(2, "run " + q(dir / "closing.toml") + " --out " + q(dir / "run"), log), 1);
  const std::string text = program::read(log);
  const auto first = text.find("grainbridge: run failed: stopped: particle 0 overlap");
  ASSERT_NE(first, std::string::npos) << text;
  EXPECT_EQ(text.find("grainbridge:", first + 1), std::string::npos) << "one message\n" << text;
  EXPECT_NE(text.find("at step 1"), std::string::npos) << text;
  EXPECT_NE(text.find("(on rank 0)"), std::string::npos) << text;
  EXPECT_TRUE(fs::exists(dir / "run" / "summary.json"));
}

// Two beads placed a whole radius into each other: the placement, not a step, is at fault, and
// check says so too. It had run step 1
// and stopped there as "time step too large, or particles too fast or inserted overlapping", exit 1.
TEST(Failure, ParticlesPlacedOverlappingAreBadInputOnEveryRankBeforeAnyOutput) {
  const fs::path dir = scratch("placed_overlapping");
  std::ofstream(dir / "overlapping.toml") << bead_row(false);
  for (const auto& [ranks, command] : {std::pair{0, "run"}, std::pair{2, "run"}, std::pair{0, "check"}}) {
    const fs::path log = dir / ("log" + std::to_string(ranks) + command + ".txt");
    const std::string args = std::string(command) + " " + q(dir / "overlapping.toml") +
                             (std::string(command) == "run" ? " --out " + q(dir / "run") : "");
    EXPECT_EQ(ranks == 0 ? program::run(args, log) : program::mpirun(ranks, args, log), 2)
        << command << ranks;
    const std::string text = program::read(log);
    const auto first = text.find("grainbridge: error: " + (dir / "overlapping.toml").string() +
                                 ": key 'particles': particle 0 at (0, 0, 0) m overlaps 1 of the smaller "
                                 "radius as placed (t = 0), the most of any, beyond [guard] "
                                 "max_overlap_ratio 0.05 (derived)");
    ASSERT_NE(first, std::string::npos) << text;
    EXPECT_EQ(text.find("grainbridge:", first + 1), std::string::npos) << "one message\n" << text;
    EXPECT_FALSE(fs::exists(dir / "run")) << ranks;
  }
}

TEST(Failure, RankZeroUnableToWriteEndsEveryRank) {
  const fs::path dir = scratch("unwritable");
  const fs::path scene = quick_wet_scene(dir, false);
  fs::create_directories(dir / "run" / "snapshots.h5");  // rank 0's first snapshot cannot take its place
  const fs::path log = dir / "log.txt";
  EXPECT_EQ(program::mpirun(2, "run " + q(scene) + " --steps 10 --out " + q(dir / "run"), log), 1);
  EXPECT_NE(program::read(log).find("cannot move the new file into place"), std::string::npos)
      << program::read(log);
}

TEST(Failure, CommandsOtherThanRunRefuseMpirun) {
  const fs::path dir = scratch("commands");
  const fs::path scene = quick_wet_scene(dir, false);
  const fs::path log = dir / "log.txt";
  EXPECT_EQ(program::mpirun(2, "check " + q(scene), log), 2);
  EXPECT_NE(program::read(log).find("only `grainbridge run` is spread over the ranks"), std::string::npos);
}

}  // namespace
