// scripts/examples/snapshot_histogram.py opens a snapshot written by our writer with h5py.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>

#include "dem/io/snapshot_writer.hpp"
#include "tests/dem/snapshot_test_frames.hpp"
#include "tests/png_image.hpp"

namespace grainbridge {
namespace {

namespace fs = std::filesystem;

TEST(H5pyExample, SpeedHistogramScriptWritesAPng) {
  // A test dependency (.ci/deps installs python3-h5py, python3-matplotlib, python3-numpy): missing is a
  // failure.
  ASSERT_EQ(std::system("/usr/bin/python3 -c 'import h5py, matplotlib, numpy' >/dev/null 2>&1"), 0)
      << "/usr/bin/python3 with h5py, matplotlib and numpy is needed by this test";
  const fs::path dir = fs::temp_directory_path() / ("grainbridge_h5py_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  {
    dem::SnapshotWriter writer(dir / "snapshots.h5", "", false);
    for (int s = 0; s < 3; ++s) writer.write(test::test_frame(s, 200));
  }
  const fs::path png = dir / "speeds.png";
  const std::string command = "/usr/bin/python3 " GRAINBRIDGE_SOURCE_DIR
                              "/scripts/examples/snapshot_histogram.py '" +
                              (dir / "snapshots.h5").string() + "' --out '" + png.string() + "' >/dev/null";
  ASSERT_EQ(std::system(command.c_str()), 0) << command;
  ASSERT_TRUE(fs::exists(png));
  EXPECT_TRUE(png_image::is_drawing(png));
  fs::remove_all(dir);
}

}  // namespace
}  // namespace grainbridge
