// The three ways a frame reaches coarse-graining (our snapshot, a LIGGGHTS dump with a pair dump)
// agree, and `grainbridge inspect` reports what each file holds.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <vector>

#include "coarse_grain/readers/read_frames.hpp"
#include "common/error.hpp"
#include "common/hdf5.hpp"
#include "dem/io/snapshot_writer.hpp"
#include "tests/coupling/liggghts_dump_writer.hpp"
#include "tests/dem/snapshot_test_frames.hpp"

namespace grainbridge {
namespace {

namespace fs = std::filesystem;
using test::write_liggghts;
using testing::AllOf;
using testing::HasSubstr;

fs::path dir() {
  static const fs::path d = [] {
    const fs::path p = fs::temp_directory_path() / ("grainbridge_inspect_" + std::to_string(::getpid()));
    fs::remove_all(p);
    fs::create_directories(p);
    return p;
  }();
  return d;
}

TEST(Readers, SnapshotAndLiggghtsDumpOfOneFrameReadBackIdentical) {
  const Frame frame = test::test_frame(6, 40);  // step 6: 18 contacts, ids listed in reverse
  const fs::path snapshot = dir() / "same.h5", atoms = dir() / "same.dump", pairs = dir() / "same.pairs";
  { dem::SnapshotWriter(snapshot, "", false).write(frame); }
  write_liggghts(frame, atoms, pairs);
  coarse_grain::ReadOptions from_dump;
  from_dump.time_step = 1e-5;  // test_frame: time = 1e-5 * step
  from_dump.contact_dumps = {pairs};
  const auto a = coarse_grain::read_frames({snapshot}, {});
  const auto b = coarse_grain::read_frames({atoms}, from_dump);
  ASSERT_EQ(a.size(), 1u);
  ASSERT_EQ(b.size(), 1u);
  EXPECT_TRUE(test::same_frame(a[0], test::sorted_by_id(frame)));
  EXPECT_EQ(b[0].time, 6 * 1e-5);
  Frame b_same_time = b[0];
  b_same_time.time = a[0].time;  // 6 * 1e-5 and 1e-5 * 6 may differ in the last bit
  EXPECT_TRUE(test::same_frame(a[0], b_same_time));
}

TEST(Readers, SnapshotTimeWindowAndFormatOption) {
  const fs::path snapshot = dir() / "window.h5";
  {
    dem::SnapshotWriter writer(snapshot, "", false);
    for (int s = 0; s < 5; ++s) writer.write(test::test_frame(1000 * s, 4));  // t = 0, 0.01, ... 0.04 s
  }
  coarse_grain::ReadOptions o;
  o.format = coarse_grain::DumpFormat::grainbridge;
  o.time_from = 0.015;
  o.time_to = 0.035;
  const auto frames = coarse_grain::read_frames({snapshot}, o);
  ASSERT_EQ(frames.size(), 2u);
  EXPECT_EQ(frames[0].step, 2000);
  EXPECT_EQ(frames[1].step, 3000);
}

// A stored value the DEM cannot have written is refused naming the frame, the particle (by id) or
// the contact, and the dataset; frames outside --from/--to are not read, so they are not checked.
TEST(Readers, SnapshotFramesWithNonFiniteOrNonPositiveValuesAreRefused) {
  const auto refusal = [](const char* name, const std::function<void(Frame&)>& spoil) {
    const fs::path snapshot = dir() / (std::string("spoilt_") + name + ".h5");
    {
      dem::SnapshotWriter writer(snapshot, "", false);
      writer.write(test::test_frame(0, 40));
      Frame bad = test::test_frame(1000, 40);  // t = 0.01 s
      spoil(bad);
      writer.write(bad);
    }
    coarse_grain::ReadOptions first_only;
    first_only.time_to = 0.005;
    EXPECT_EQ(coarse_grain::read_frames({snapshot}, first_only).size(), 1u) << name;
    try {
      coarse_grain::read_frames({snapshot}, {});
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("read without an error");
  };
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  EXPECT_THAT(refusal("position", [&](Frame& f) { f.position[3].y() = nan; }),
              AllOf(HasSubstr("frame 1 (t = 0.01 s)"),
                    HasSubstr("particle id " + std::to_string(test::test_frame(1000, 40).id[3])),
                    HasSubstr("/particles/all/position/value' is not finite")));
  EXPECT_THAT(refusal("force", [&](Frame& f) { f.force[0].z() = -inf; }),
              HasSubstr("/particles/all/force/value' is not finite"));
  EXPECT_THAT(refusal("radius", [](Frame& f) { f.radius[5] = 0.0; }),
              AllOf(HasSubstr("/particles/all/radius/value' is 0"), HasSubstr("finite positive")));
  EXPECT_THAT(refusal("mass", [&](Frame& f) { f.mass[2] = inf; }),
              HasSubstr("/particles/all/mass/value' is inf"));
  EXPECT_THAT(
      refusal("contact", [&](Frame& f) { f.contacts.force_tangential.at(1).x() = nan; }),
      AllOf(HasSubstr("contact 1 of the frame"), HasSubstr("/contacts/force_tangential' is not finite")));
  // It had been refused only in the coarse-graining, with neither the file nor the frame.
  EXPECT_THAT(refusal("contact_id", [](Frame& f) { f.contacts.pairs.at(1)[1] = 999999; }),
              AllOf(HasSubstr("spoilt_contact_id.h5"),
                    HasSubstr("frame 1 (t = 0.01 s), contact 1 of the frame: names particle id 999999, "
                              "which is not in the frame")));
}

struct Output {
  int status;
  std::string text;
};

Output grainbridge(const std::string& args) {
  const std::string command = std::string(GRAINBRIDGE_BINARY) + " " + args + " 2>&1";
  FILE* pipe = ::popen(command.c_str(), "r");
  Output out{-1, ""};
  char buffer[4096];
  while (std::fgets(buffer, sizeof buffer, pipe)) out.text += buffer;
  const int status = ::pclose(pipe);
  out.status = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return out;
}

Output inspect(const fs::path& file) { return grainbridge("inspect '" + file.string() + "'"); }

TEST(Inspect, SnapshotSummaryNamesFramesParticlesTimesAndDatasets) {
  const fs::path snapshot = dir() / "inspect.h5";
  {
    dem::SnapshotWriter writer(snapshot, "name = \"x\"\n", false);
    for (int s = 1; s <= 3; ++s) {
      Frame f = test::test_frame(s, 12);
      if (s == 2) f.contacts = FrameContacts{}, f.contacts_recorded = false;  // contacts skipped
      writer.write(f);
    }
  }
  const Output out = inspect(snapshot);
  EXPECT_EQ(out.status, 0) << out.text;
  EXPECT_THAT(out.text, HasSubstr("kind: grainbridge snapshots"));
  EXPECT_THAT(out.text, HasSubstr("frames: 3\n"));
  EXPECT_THAT(out.text, HasSubstr("particles: 12\n"));
  EXPECT_THAT(out.text, HasSubstr("steps: 1 .. 3\n"));
  EXPECT_THAT(out.text, HasSubstr("contacts recorded in: 2 of 3 frames\n"));
  EXPECT_THAT(out.text, HasSubstr("contacts per frame: 3 .. 9\n"));  // of the recorded frames
  EXPECT_THAT(out.text, HasSubstr("value [3][12][3]"));
  EXPECT_THAT(out.text, HasSubstr("pairs [12][2]"));
}

TEST(Inspect, DumpSummaryAndGenericHdf5) {
  const Frame frame = test::test_frame(6, 40);
  write_liggghts(frame, dir() / "i.dump", dir() / "i.pairs");
  Output out = inspect(dir() / "i.dump");
  EXPECT_EQ(out.status, 0) << out.text;
  EXPECT_THAT(out.text, HasSubstr("particle dump (dump custom)\nframes: 1\nparticles: 40\nsteps: 6 .. 6"));
  out = inspect(dir() / "i.pairs");
  EXPECT_THAT(out.text, HasSubstr("pair dump (dump local)\nframes: 1\nentries: 18\n"));

  const fs::path other = dir() / "checkpoint.h5";
  {
    const h5::File f = h5::File::create(other);
    f.create_group("state").set_attribute("time", 2.5);
    f.write("state/x", std::vector<double>{1, 2, 3});
  }
  out = inspect(other);
  EXPECT_EQ(out.status, 0) << out.text;
  EXPECT_THAT(out.text, HasSubstr("checkpoint"));
  EXPECT_THAT(out.text, HasSubstr("state/\n    @time = 2.5\n    x [3]\n"));
}

// The writer runs in a process of its own, started afresh ("threadsafe" death-test style): a
// plain fork() would inherit this process's OpenMP pool without its threads, and the writer's
// parallel compression would wait for them forever. The child finds the path in its environment,
// as its own dir() names another directory.
TEST(Inspect, KilledRunIsReadableByTheReadersAndInspect) {
  constexpr const char* path_variable = "GRAINBRIDGE_TEST_KILLED_SNAPSHOT";
  const char* inherited = std::getenv(path_variable);
  const fs::path snapshot = inherited ? fs::path(inherited) : dir() / "killed.h5";
  ASSERT_EQ(::setenv(path_variable, snapshot.c_str(), 1), 0);
  GTEST_FLAG_SET(death_test_style, "threadsafe");
  EXPECT_EXIT(
      {
        dem::SnapshotWriter writer(snapshot, "", false);
        for (int s = 0; s < 3; ++s) writer.write(test::test_frame(s, 8));
        ::raise(SIGKILL);  // killed with the file still open for writing
      },
      testing::KilledBySignal(SIGKILL), "");
  ::unsetenv(path_variable);
  const auto frames = coarse_grain::read_frames({snapshot}, {});
  ASSERT_EQ(frames.size(), 3u);
  EXPECT_TRUE(test::same_frame(frames[2], test::sorted_by_id(test::test_frame(2, 8))));
  const Output out = inspect(snapshot);
  EXPECT_EQ(out.status, 0) << out.text;
  EXPECT_THAT(out.text, HasSubstr("frames: 3\n"));
}

TEST(Inspect, MissingOrForeignFileExitsWithStatus2) {
  EXPECT_EQ(inspect(dir() / "absent.h5").status, 2);
  std::ofstream(dir() / "notes.txt") << "hello\n";
  const Output out = inspect(dir() / "notes.txt");
  EXPECT_EQ(out.status, 2);
  EXPECT_THAT(out.text, HasSubstr("notes.txt"));
}

// A directory, a pipe and a device were each "no such file"; a symbolic link loop was a filesystem
// error with exit 1.
TEST(Inspect, APathThatIsNoRegularFileSaysWhatIsThere) {
  fs::create_directory(dir() / "a_directory");
  ASSERT_EQ(::mkfifo((dir() / "a_pipe").c_str(), 0600), 0);
  fs::create_symlink(dir() / "loop_b", dir() / "loop_a");
  fs::create_symlink(dir() / "loop_a", dir() / "loop_b");
  const std::pair<fs::path, std::string> cases[] = {
      {dir() / "a_directory", "a directory, not a regular file"},
      {dir() / "a_pipe", "a named pipe, not a regular file"},
      {"/dev/null", "a device, not a regular file"},
      {dir() / "loop_a", "a symbolic link loop"},
      {dir() / "absent.h5", "no such file"}};
  const std::string out = " --out '" + (dir() / "out.h5").string() + "'";
  for (const auto& [path, cause] : cases) {
    std::vector<Output> runs{inspect(path), grainbridge("coarse-grain '" + path.string() + "'" + out)};
    if (path != dir() / "a_directory")  // analyze reads a directory as a run's
      runs.push_back(grainbridge("analyze '" + path.string() + "' --rpm 10" + out));
    for (const Output& o : runs) {
      EXPECT_EQ(o.status, 2) << path << ": " << o.text;
      EXPECT_THAT(o.text, HasSubstr(path.string() + ": " + cause)) << path;
    }
  }
}

}  // namespace
}  // namespace grainbridge
