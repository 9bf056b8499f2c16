#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <numbers>

#include "coarse_grain/fields/fields.hpp"

namespace cg = grainbridge::coarse_grain;
namespace fs = std::filesystem;

namespace {

int run(const std::string& arguments) {
  const int status =
      std::system((std::string(GRAINBRIDGE_BINARY) + " " + arguments + " >/dev/null 2>&1").c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

// Two frames of a 10 x 10 x 3 cubic lattice of 2 mm spheres in a LIGGGHTS dump.
fs::path write_dump(const fs::path& dir) {
  const fs::path path = dir / "lattice.liggghts";
  std::ofstream out(path);
  for (int step : {0, 1000}) {
    out << "ITEM: TIMESTEP\n"
        << step << "\nITEM: NUMBER OF ATOMS\n300\nITEM: BOX BOUNDS pp pp pp\n0 0.02\n0 0.02\n0 0.006\n"
        << "ITEM: ATOMS id type x y z vx vy vz radius\n";
    int id = 1;
    for (int k = 0; k < 3; ++k)
      for (int j = 0; j < 10; ++j)
        for (int i = 0; i < 10; ++i)
          out << id++ << " 1 " << (i + 0.5) * 2e-3 << " " << (j + 0.5) * 2e-3 << " " << (k + 0.5) * 2e-3
              << " 0.1 0 0 0.001\n";
  }
  return path;
}

}  // namespace

class CoarseGrainCommand : public ::testing::Test {
 protected:
  void SetUp() override {
    ASSERT_TRUE(fs::exists(GRAINBRIDGE_BINARY))
        << GRAINBRIDGE_BINARY << ": the program these tests run is missing";
    dir = fs::temp_directory_path() / ("grainbridge_cg_cli_" + std::to_string(::getpid()));
    fs::create_directories(dir);
    dump = write_dump(dir);
  }
  void TearDown() override { fs::remove_all(dir); }
  fs::path dir, dump;
};

TEST_F(CoarseGrainCommand, WritesBinnedFieldsThatHoldTheTotalMass) {
  const fs::path out = dir / "FIELDS.h5";
  ASSERT_EQ(run("coarse-grain " + dump.string() +
                " --density 2500 --time-step 1e-5 --kernel heaviside --fields "
                "density,velocity --out " +
                out.string() + " --vti " + (dir / "f.vti").string()),
            0);
  const auto fields = cg::read_fields(out);
  double mass = 0;
  for (std::size_t g = 0; g < fields.grid.size(); ++g) mass += fields.at("density").at(g);
  mass *= fields.grid.cell_volume();
  const double expected = 300 * 2500 * 4.0 / 3.0 * std::numbers::pi * 1e-9;
  EXPECT_NEAR(mass, expected, 1e-12 * expected);
  EXPECT_TRUE(fields.has("velocity_error"));
  EXPECT_FALSE(fields.has("stress_kinetic"));
  EXPECT_EQ(fields.parameters.at("frames"), 2);
  EXPECT_TRUE(fs::exists(dir / "f.vti"));
}

// The directories of --out and --vti are created when missing, as calibrate's and report's are:
// --vti's had failed after --out was written, --out's naming a temporary file.
TEST_F(CoarseGrainCommand, CreatesTheMissingDirectoriesOfBothOutputs) {
  const fs::path out = dir / "nd" / "sub" / "f.h5", vti = dir / "nv" / "sub" / "f.vti";
  ASSERT_EQ(run("coarse-grain " + dump.string() + " --density 2500 --time-step 1e-5 --fields density --out " +
                out.string() + " --vti " + vti.string()),
            0);
  EXPECT_TRUE(fs::is_regular_file(out));
  EXPECT_TRUE(fs::is_regular_file(vti));
}

TEST_F(CoarseGrainCommand, BadInputExitsWithStatusTwo) {
  const std::string out = " --out " + (dir / "x.h5").string();
  EXPECT_EQ(run("coarse-grain " + dump.string() + " --density 2500 --fields velocity,presure" + out), 2);
  EXPECT_EQ(run("coarse-grain " + dump.string() + " --density 2500 --kernel box" + out), 2);
  EXPECT_EQ(run("coarse-grain " + dump.string() + " --density 2500 --fields stress_contact" + out), 2);
  EXPECT_EQ(run("coarse-grain " + (dir / "missing.dump").string() + out), 2);
  std::ofstream(dir / "cg.toml") << "[coarse_grain]\nwidht = 1e-3\n";
  EXPECT_EQ(
      run("coarse-grain " + dump.string() + " --density 2500 --config " + (dir / "cg.toml").string() + out),
      2);
  EXPECT_FALSE(fs::exists(dir / "x.h5"));
}

// One dump given twice (or under another spelling of its path) would have counted each frame twice.
TEST_F(CoarseGrainCommand, AnInputGivenTwiceIsRefused) {
  const std::string again = (dump.parent_path() / "." / dump.filename()).string();
  const std::string rest =
      " --density 2500 --time-step 1e-5 --fields density --out " + (dir / "x.h5").string();
  EXPECT_EQ(run("coarse-grain " + dump.string() + " " + again + rest), 2);
  EXPECT_FALSE(fs::exists(dir / "x.h5"));
  EXPECT_EQ(run("coarse-grain " + dump.string() + rest), 0);
}
