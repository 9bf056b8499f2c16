// Bad command-line values are refused before any work, with exit status 2 and a message naming the
// option and what it takes: nan and inf as much as values outside the option's interval.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "program.hpp"

namespace fs = std::filesystem;

namespace {

class CliOptionChecks : public ::testing::Test {
 protected:
  void SetUp() override {
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    std::ofstream(dir_ / "fields.h5") << "";  // never opened: every case fails while parsing
  }
  void TearDown() override { fs::remove_all(dir_); }

  // Runs `grainbridge ARGS`; expects exit status 2 and a message with every one of `words`.
  void expect_refused(const std::string& args, const std::vector<std::string>& words) const {
    const int status = program::run(args, dir_ / "log.txt");
    const std::string log = program::read(dir_ / "log.txt");
    EXPECT_EQ(status, 2) << args << "\n" << log;
    for (const auto& w : words)
      EXPECT_NE(log.find(w), std::string::npos) << args << ": no '" << w << "'\n" << log;
  }

  std::string fields() const { return "'" + (dir_ / "fields.h5").string() + "'"; }
  std::string out(const char* name) const { return "'" + (dir_ / name).string() + "'"; }
  static std::string rheology() {
    return "'" + (fs::path(GRAINBRIDGE_SOURCE_DIR) / "cases" / "rheology" / "jop_glass_beads.toml").string() +
           "'";
  }

  fs::path dir_ = fs::temp_directory_path() / ("gb_cli_checks_" + std::to_string(::getpid()));
};

}  // namespace

TEST_F(CliOptionChecks, NanAndInfinityAreRefusedNamingTheOption) {
  expect_refused("numbers --rpm nan --surface-tension 0.073", {"--rpm", "expected a number >= 0, got nan"});
  expect_refused("numbers --rpm 15 --surface-tension inf", {"--surface-tension", "got inf"});
  expect_refused("numbers --rpm 15 --surface-tension 0.073 --lambda nan", {"--lambda", "got nan"});
  expect_refused("numbers --rpm 15 --surface-tension 0.073 --contact-angle-deg nan",
                 {"--contact-angle-deg", "expected a number in [0, 90), got nan"});
  expect_refused("analyze " + fields() + " --out " + out("a.json") + " --rpm 15 --surface-tension nan",
                 {"--surface-tension", "got nan"});
  expect_refused("analyze " + fields() + " --out " + out("a.json") + " --rpm 15 --to nan",
                 {"--to", "got nan"});
  expect_refused("coarse-grain " + fields() + " --out " + out("f.h5") + " --width nan",
                 {"--width", "got nan"});
  expect_refused("coarse-grain " + fields() + " --out " + out("f.h5") + " --line-origin nan 0",
                 {"--line-origin", "finite"});
  expect_refused("coarse-grain " + fields() + " --out " + out("f.h5") + " --surface-tension -inf",
                 {"--surface-tension", "expected a number >= 0"});
}

TEST_F(CliOptionChecks, PredictNamesRpmNotTheAngleItWouldGive) {
  expect_refused("predict --rheology " + rheology() + " --rpm nan --surface-tension 0.073 --out " + out("p"),
                 {"--rpm", "expected a number > 0, got nan"});
  expect_refused("predict --rheology " + rheology() +
                     " --rpm 15 --surface-tension 0.073 --theta-deg 90 --out " + out("p"),
                 {"--theta-deg", "expected a number in (0, 90), got 90"});
  expect_refused("predict --rheology " + rheology() + " --map --map-rpm 5 nan 3 --out " + out("p"),
                 {"--map-rpm", "got nan"});
  expect_refused("predict --rheology " + rheology() + " --map --map-rpm 5 30 1e8 --out " + out("p"),
                 {"--map-rpm", "N a whole number in [1, 1000]"});  // it had run without end
}

TEST_F(CliOptionChecks, CalibrateRefusesBadSpeedsAndSurfaceTensionsUpFront) {
  const std::string calibrate =
      "calibrate " + fields() + " --out " + out("r.toml") + " --mu-from " + rheology();
  // A nan or negative surface tension was taken as wet-but-not-quite and the case fitted as dry.
  expect_refused(calibrate + " --rpm 15 --surface-tension nan", {"--surface-tension", "got nan"});
  expect_refused(calibrate + " --rpm 15 --surface-tension -1",
                 {"--surface-tension", "expected a number >= 0"});
  expect_refused(calibrate + " --rpm 15 --surface-tension 0.01 nan", {"--surface-tension", "got nan"});
  // A speed of nan was accepted; 0 or -15 failed at the end on layer.mu_w.
  for (const char* rpm : {"nan", "0", "-15", "inf"})
    expect_refused(calibrate + " --surface-tension 0.0365 --rpm " + rpm,
                   {"--rpm", std::string("expected a number > 0, got ") + rpm});
  expect_refused(calibrate + " --surface-tension 0.0365 --rpm 15 --fill-fraction 1.5", {"--fill-fraction"});
  // 0.7 had passed and failed only after the fit, at the rheology file's bound, with a hint at --rpm.
  for (const std::string& command :
       {calibrate + " --surface-tension 0.0365 --rpm 15",
        "predict --rheology " + rheology() + " --rpm 15 --surface-tension 0 --out " + out("p")})
    expect_refused(command + " --fill-fraction 0.7",
                   {"--fill-fraction", "expected a number in (0, 0.5], got 0.7"});
  expect_refused(calibrate + " --surface-tension 0.0365 --rpm 15 --max-fit-iterations 2.5",
                 {"--max-fit-iterations", "expected a whole number in [1, 1000000], got 2.5"});
}

// Every case's run refused more steps than 1e13, after the sweep had accepted them (the spec
// file is never read: the option is refused while parsing).
TEST_F(CliOptionChecks, SweepRefusesMoreStepsThanRunTakes) {
  expect_refused("sweep " + rheology() + " --out " + out("s") + " --steps 100000000000000",
                 {"--steps", "expected a whole number in [1, 10000000000000]"});
}

// At 90 degrees cos(theta_C) is 6e-17, not 0: numbers gave We = 1.3e16 and calibrate a kappa_c of
// 2.2e15, exit 0. Every command takes the scenes' [0, 90).
TEST_F(CliOptionChecks, AContactAngleOf90DegreesIsRefusedByEveryCommand) {
  const std::string refused = "--contact-angle-deg: expected a number in [0, 90), got 90";
  expect_refused("numbers --rpm 15 --surface-tension 0.07 --contact-angle-deg 90", {refused});
  expect_refused("calibrate " + fields() + " --out " + out("r.toml") + " --mu-from " + rheology() +
                     " --rpm 10 --contact-angle-deg 90",
                 {refused});
  expect_refused("analyze " + fields() + " --out " + out("a.json") + " --rpm 15 --contact-angle-deg 90",
                 {refused});
  expect_refused("coarse-grain " + fields() + " --out " + out("f.h5") + " --contact-angle-deg 90", {refused});
}

TEST_F(CliOptionChecks, CountsAreWholeNumbersInTheirRange) {
  expect_refused(
      "predict --rheology " + rheology() + " --rpm 15 --surface-tension 0.073 --cells 2 --out " + out("p"),
      {"--cells", "expected a whole number in [4, 1000000], got 2"});
  expect_refused("run scene.toml --steps -1", {"--steps", "expected a whole number in [0, "});
  // Beyond int64 it was clamped to 2^63 - 1 steps and ran for ever; the scenes' own cap holds here too.
  expect_refused("run scene.toml --steps 99999999999999999999",
                 {"--steps", "expected a whole number in [0, 10000000000000], got 99999999999999999999"});
}

// Every command's --threads is a whole number in [1, 1024]. 100000 crashed run and coarse-grain in
// libgomp (the team's start data overran the main stack); 0 and negative counts were taken as
// "all cores" by sweep and study and passed on to coarse-grain's OpenMP loops.
TEST_F(CliOptionChecks, ThreadsIsAWholeNumberFromOneTo1024InEveryCommand) {
  const std::string scene =
      "'" + (fs::path(GRAINBRIDGE_SOURCE_DIR) / "cases" / "drum_quick_dry.toml").string() + "'";
  const std::string expected = "--threads: expected a thread count, a whole number in [1, 1024], got ";
  for (const char* threads : {"100000", "0", "-1", "abc", "2.5"}) {
    const std::string t = threads;
    expect_refused("run " + scene + " --steps 1 --out " + out("run") + " --threads " + t, {expected + t});
    expect_refused("coarse-grain " + fields() + " --out " + out("f.h5") + " --threads " + t, {expected + t});
    expect_refused("sweep " + fields() + " --out " + out("sweep") + " --threads " + t, {expected + t});
    // --exe names no program, so that a demo let through stops before its first case.
    expect_refused("demo --out " + out("demo") + " --exe " + out("none") + " --threads " + t, {expected + t});
    expect_refused("study " + fields() + " --out " + out("study") + " --threads " + t, {expected + t});
  }
  EXPECT_FALSE(fs::exists(dir_ / "run"));  // refused before the run started
  // The limit prints as the number it is, not with the 300 digits of the largest double.
  const int status = program::run("run " + scene + " --threads 0", dir_ / "log.txt");
  EXPECT_EQ(status, 2);
  EXPECT_EQ(program::read(dir_ / "log.txt").find("179769"), std::string::npos)
      << program::read(dir_ / "log.txt");
}

// An output that is one of the command's inputs was written over it: coarse-grain --out on its own
// snapshots.h5 replaced the run's frames with fields, exit 0, and --vti on --out left a VTK file
// where the fields had been. Each is refused before anything is read.
TEST_F(CliOptionChecks, AnOutputThatIsAnInputOrTheOtherOutputIsRefused) {
  const std::string input = (dir_ / "fields.h5").string();
  const std::string same = " the same file as the input " + input + ", which writing it would destroy";
  fs::create_hard_link(dir_ / "fields.h5", dir_ / "hard_link.h5");
  expect_refused("coarse-grain " + fields() + " --out " + fields(), {"--out " + input + ":" + same});
  expect_refused("coarse-grain " + fields() + " --out " + out("hard_link.h5"), {same});
  expect_refused("coarse-grain " + fields() + " --out " + out("sub/../fields.h5"), {same});
  expect_refused("coarse-grain " + fields() + " --contacts " + out("c.dump") + " --out " + out("c.dump"),
                 {"the same file as the --contacts input"});
  expect_refused("coarse-grain " + fields() + " --out " + out("f.h5") + " --vti " + out("f.h5"),
                 {"--vti " + (dir_ / "f.h5").string() + ": the same file as --out"});
  expect_refused("analyze " + fields() + " --rpm 15 --out " + fields(), {"--out " + input + ":" + same});
  std::ofstream(dir_ / "frames.h5") << "";
  expect_refused(
      "analyze " + fields() + " --rpm 15 --frames " + out("frames.h5") + " --out " + out("frames.h5"),
      {"the same file as the --frames input"});
  const std::string calibrate = "calibrate " + fields() + " --rpm 15 --surface-tension 0.0365";
  expect_refused(calibrate + " --mu-from " + rheology() + " --out " + fields(), {same});
  fs::copy_file(fs::path(GRAINBRIDGE_SOURCE_DIR) / "cases" / "rheology" / "jop_glass_beads.toml",
                dir_ / "mu.toml");
  expect_refused(calibrate + " --mu-from " + out("mu.toml") + " --out " + out("mu.toml"),
                 {"the same file as the --mu-from input"});
  expect_refused(calibrate + " --mu-from " + rheology() + " --out " + out("r.toml") + " --json " + fields(),
                 {"--json " + input + ":" + same});
}

// An --out that cannot be what the command writes is bad input named as such, found before any
// work; it was an internal error (exit 1) from create_directories after the run or the fit.
TEST_F(CliOptionChecks, OutThatIsAFileWhereADirectoryMustBeIsRefused) {
  std::ofstream(dir_ / "afile") << "";
  fs::create_directories(dir_ / "adir");
  const std::string scene =
      "'" + (fs::path(GRAINBRIDGE_SOURCE_DIR) / "cases" / "drum_quick_dry.toml").string() + "'";
  const std::string file = (dir_ / "afile").string();
  expect_refused("run " + scene + " --threads 1 --steps 1 --out " + out("afile"),
                 {"--out " + file + ": exists and is not a directory"});
  expect_refused("run " + scene + " --threads 1 --steps 1 --out " + out("afile/run"),
                 {"--out " + file + "/run: " + file + " exists and is not a directory"});
  // calibrate's --out is the rheology file; its directory, and --json's, must be able to exist.
  const std::string calibrate =
      "calibrate " + fields() + " --rpm 15 --surface-tension 0.0365 --mu-from " + rheology();
  expect_refused(calibrate + " --out " + out("afile/r.toml"),
                 {"--out " + file + "/r.toml: " + file + " exists and is not a directory"});
  expect_refused(calibrate + " --out " + out("r.toml") + " --json " + out("afile/c.json"),
                 {"--json " + file + "/c.json: " + file + " exists and is not a directory"});
  expect_refused("calibrate " + fields() + " " + fields() +
                     " --rpm 15 15 --surface-tension 0.0365 0.0365 --mu-from " + rheology() + " --out " +
                     out("r.toml"),
                 {"given twice (cases 1 and 2)"});
  expect_refused(calibrate + " --out " + out("r.toml") + " --json " + out("r.toml"),
                 {"--json " + (dir_ / "r.toml").string() + ": the same file as --out"});
  expect_refused(calibrate + " --out " + out("adir"),
                 {"--out " + (dir_ / "adir").string() + ": is a directory"});
  expect_refused(
      "predict --rheology " + rheology() + " --rpm 15 --surface-tension 0.073 --out " + out("afile"),
      {"--out " + file + ": exists and is not a directory"});
  // The input (an empty file) is never opened: the outputs are checked first.
  const std::string adir = (dir_ / "adir").string();
  expect_refused("analyze " + fields() + " --rpm 15 --out " + out("adir"),
                 {"--out " + adir + ": is a directory"});
  expect_refused("analyze " + fields() + " --rpm 15 --out " + out("afile/a.json"),
                 {"--out " + file + "/a.json: " + file + " exists and is not a directory"});
  expect_refused("coarse-grain " + fields() + " --out " + out("adir"),
                 {"--out " + adir + ": is a directory"});
  expect_refused("coarse-grain " + fields() + " --out " + out("f.h5") + " --vti " + out("afile/f.vti"),
                 {"--vti " + file + "/f.vti: " + file + " exists and is not a directory"});
  expect_refused("report " + fields() + " --no-figures --out " + out("afile"),
                 {"--out " + file + ": exists and is not a directory"});
}

// analyze and coarse-grain create the missing directories of their outputs, as calibrate, predict
// and report do; a directory that cannot be created or written is refused before any work, naming
// the option and the path given. analyze had failed naming its temporary file, coarse-grain's
// --vti after writing --out, and run --out /proc/x with a raw filesystem error.
TEST_F(CliOptionChecks, OutputsInDirectoriesThatCannotBeMadeAreRefusedNamingTheOption) {
  expect_refused("analyze " + fields() + " --rpm 15 --out /proc/gb_no/a.json",
                 {"--out /proc/gb_no/a.json: cannot create the directory /proc/gb_no"});
  expect_refused("analyze " + fields() + " --rpm 15 --out /proc/gb_a.json",
                 {"--out /proc/gb_a.json: cannot write in the directory /proc"});
  expect_refused("coarse-grain " + fields() + " --out /proc/gb_no/f.h5",
                 {"--out /proc/gb_no/f.h5: cannot create the directory /proc/gb_no"});
  expect_refused("coarse-grain " + fields() + " --out " + out("f.h5") + " --vti /proc/gb_no/f.vti",
                 {"--vti /proc/gb_no/f.vti: cannot create the directory /proc/gb_no"});
  EXPECT_FALSE(fs::exists(dir_ / "f.h5"));
  const std::string scene =
      "'" + (fs::path(GRAINBRIDGE_SOURCE_DIR) / "cases" / "drum_quick_dry.toml").string() + "'";
  expect_refused("run " + scene + " --threads 1 --steps 1 --out /proc/gb_run",
                 {"--out /proc/gb_run: cannot create the directory"});
}

TEST_F(CliOptionChecks, AnalyzeCreatesTheMissingDirectoriesOfItsOutput) {
  const std::string input =
      "'" + (fs::path(GRAINBRIDGE_SOURCE_DIR) / "tests/data/quick/gamma0_rpm10/fields.h5").string() + "'";
  const fs::path json = dir_ / "new" / "sub" / "a.json";
  const int status = program::run(
      "analyze " + input + " --rpm 10 --drum-radius 0.04 --out '" + json.string() + "'", dir_ / "log.txt");
  EXPECT_EQ(status, 0) << program::read(dir_ / "log.txt");
  EXPECT_TRUE(fs::is_regular_file(json));
}

// Every option that names a file to read says what is there: CLI11's own check had said "File does
// not exist" for a symbolic link loop and "File is actually a directory" without saying what the
// option reads.
TEST_F(CliOptionChecks, AnInputFileOptionSaysWhatIsThereAndWhatItReads) {
  fs::create_symlink(dir_ / "loop_b", dir_ / "loop_a");
  fs::create_symlink(dir_ / "loop_a", dir_ / "loop_b");
  const std::string loop = out("loop_a"), folder = "'" + dir_.string() + "'";
  const std::string link_loop = "a symbolic link loop, not a regular file";
  expect_refused("predict --rheology " + loop + " --rpm 15 --surface-tension 0",
                 {"--rheology", link_loop, "(a rheology TOML file was expected)"});
  expect_refused("calibrate " + folder + " --out " + out("r.toml"),
                 {"a directory, not a regular file", "(a fields file was expected)"});
  expect_refused("calibrate " + fields() + " --dry " + loop + " --out " + out("r.toml"),
                 {"--dry", link_loop, "(a fields file was expected)"});
  expect_refused("calibrate " + fields() + " --mu-from " + out("none.toml") + " --out " + out("r.toml"),
                 {"--mu-from", "no such file (a rheology TOML file was expected)"});
  expect_refused("report " + fields() + " --fields " + loop + " --out " + out("rep"),
                 {"--fields", link_loop, "(a fields file was expected)"});
  expect_refused("sweep " + loop + " --out " + out("s"), {link_loop, "(a sweep spec (TOML) was expected)"});
  expect_refused("study " + loop + " --out " + out("s"), {link_loop, "(a study spec (TOML) was expected)"});
  expect_refused("demo --scene " + loop + " --out " + out("d"),
                 {"--scene", link_loop, "(a scene TOML file was expected)"});
  expect_refused("demo --rheology " + folder + " --out " + out("d"),
                 {"--rheology", "a directory, not a regular file (a rheology TOML file was expected)"});
}

// A line profile needs only its strip width: the message had asked for --line-origin and
// --line-direction too, which have defaults.
TEST_F(CliOptionChecks, ALineProfileWithoutAStripWidthAsksForThatAlone) {
  expect_refused("coarse-grain " + fields() + " --out " + out("f.h5") + " --coordinates line",
                 {"--coordinates line: expected --strip-width W > 0 (m; strip_width in a --config file)",
                  "defaults: --line-origin 0 0, --line-direction 0 1"});
}

// analyze's Bo, We and C_E take the surface tension given; for fields that record their own, another
// one would describe another liquid's drum, as calibrate already refused.
TEST_F(CliOptionChecks, AnalyzeRefusesASurfaceTensionTheFieldsContradict) {
  const std::string wet =
      "'" +
      (fs::path(GRAINBRIDGE_SOURCE_DIR) / "tests" / "data" / "quick" / "gamma0.0365_rpm10" / "fields.h5")
          .string() +
      "'";
  expect_refused(
      "analyze " + wet + " --out " + out("a.json") + " --rpm 10 --drum-radius 0.04 --surface-tension 0.073",
      {"coarse-grained with surface tension 0.0365 N/m", "--surface-tension gives 0.073 N/m"});
  EXPECT_FALSE(fs::exists(dir_ / "a.json"));
  EXPECT_EQ(program::run("analyze " + wet + " --out " + out("a.json") +
                             " --rpm 10 --drum-radius 0.04 --surface-tension 0.0365",
                         dir_ / "ok.txt"),
            0)
      << program::read(dir_ / "ok.txt");
}
