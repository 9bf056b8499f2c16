#include "common/hdf5.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <string>
#include <utility>

#include "common/atomic_file.hpp"
#include "common/error.hpp"

using namespace grainbridge;

TEST(Hdf5, RoundTripsDatasetsAttributesAndAppends) {
  const auto path = std::filesystem::temp_directory_path() / "gb_hdf5_roundtrip.h5";
  {
    auto f = h5::File::create(path);
    const std::vector<double> a{1, 2, 3, 4, 5, 6};
    f.write("/g/a", a.data(), {2, 3});
    f.create_extendible<std::int64_t>("/t/value", {2}, 4);
    const std::int64_t row1[2] = {1, 2}, rows23[4] = {3, 4, 5, 6};
    f.append("/t/value", row1, 1);
    f.append("/t/value", rows23, 2);
    f.group("g").set_attribute("note", std::string("hello"));
    f.set_attribute("x", 2.5);
  }
  auto f = h5::File::open(path);
  const auto a = f.read<double>("/g/a");
  EXPECT_EQ(a.dims, (h5::Dims{2, 3}));
  EXPECT_DOUBLE_EQ(a.data[5], 6.0);
  const auto t = f.read<std::int64_t>("/t/value");
  EXPECT_EQ(t.dims, (h5::Dims{3, 2}));
  EXPECT_EQ(t.data[5], 6);
  EXPECT_EQ(f.read_rows<std::int64_t>("/t/value", 1, 1).data[1], 4);
  EXPECT_EQ(f.group("g").string_attribute("note"), "hello");
  EXPECT_DOUBLE_EQ(f.double_attribute("x"), 2.5);
  EXPECT_TRUE(f.exists("g/a"));
  EXPECT_FALSE(f.exists("g/b/c"));
  EXPECT_THROW(f.read<double>("/nope"), InputError);
}

TEST(Hdf5, ForeignAndTruncatedFilesGiveInputErrors) {
  const auto path = std::filesystem::temp_directory_path() / "gb_not_hdf5.h5";
  std::ofstream(path) << "this is not HDF5";
  EXPECT_THROW(h5::File::open(path), InputError);
  EXPECT_THROW(h5::File::open(path.string() + ".missing"), InputError);
}

// A symbolic link loop was a filesystem error (exit 1); a directory was "not an HDF5 file".
TEST(Hdf5, APathThatIsNoRegularFileSaysWhatIsThere) {
  const auto loop = std::filesystem::temp_directory_path() / "gb_hdf5_loop.h5";
  std::filesystem::remove(loop);
  std::filesystem::create_symlink(loop, loop);
  const std::pair<std::filesystem::path, std::string> cases[] = {
      {loop, "a symbolic link loop"}, {std::filesystem::temp_directory_path(), "a directory"}};
  for (const auto& [path, cause] : cases) {
    try {
      h5::File::open(path);
      ADD_FAILURE() << path << " opened";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(cause + ", not a regular file (an HDF5 file was expected)"),
                std::string::npos)
          << e.what();
    }
  }
  std::filesystem::remove(loop);
}

TEST(AtomicFile, ReplacesWholeFileAndLeavesOldOneOnFailure) {
  const auto path = std::filesystem::temp_directory_path() / "gb_atomic.txt";
  write_text_atomically(path, "first");
  EXPECT_THROW(write_atomically(path, [](const std::filesystem::path&) { throw RunError("boom"); }),
               RunError);
  std::ifstream in(path);
  std::string s;
  in >> s;
  EXPECT_EQ(s, "first");
}
