#include "dem/io/snapshot_writer.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "common/snapshot_layout.hpp"
#include "tests/dem/snapshot_test_frames.hpp"

namespace grainbridge {
namespace {

namespace fs = std::filesystem;
namespace layout = snapshot_layout;

fs::path fresh_dir(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("grainbridge_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

std::vector<Frame> read_all(const fs::path& path) {
  const h5::Location file = layout::open_snapshots(path);
  std::vector<Frame> frames;
  for (std::size_t f = 0; f < layout::committed_frames(file); ++f)
    frames.push_back(layout::read_frame(file, f));
  return frames;
}

TEST(SnapshotWriter, FramesReadBackExactlyInIdOrderWithContacts) {
  const fs::path path = fresh_dir("snap_roundtrip") / "snapshots.h5";
  {
    dem::SnapshotWriter writer(path, "name = \"t\"\n", false);
    for (int s = 0; s < 5; ++s) writer.write(test::test_frame(10 * s, 50));
    EXPECT_EQ(writer.frames(), 5u);
  }
  const auto frames = read_all(path);
  ASSERT_EQ(frames.size(), 5u);
  for (int s = 0; s < 5; ++s)
    EXPECT_TRUE(test::same_frame(frames[s], test::sorted_by_id(test::test_frame(10 * s, 50))));
}

TEST(SnapshotWriter, FileHasTheDocumentedLayoutAndParameters) {
  const fs::path path = fresh_dir("snap_layout") / "snapshots.h5";
  { dem::SnapshotWriter(path, "name = \"layout\"\n", false).write(test::test_frame(3, 7)); }
  const h5::File file = h5::File::open(path);  // a completed run opens without SWMR flags
  EXPECT_EQ(file.group(layout::h5md).string_attribute("creator"), "grainbridge");
  EXPECT_EQ(file.group(layout::parameters).string_attribute(layout::scene_attribute), "name = \"layout\"\n");
  EXPECT_EQ(file.shape("/particles/all/position/value"), (h5::Dims{1, 7, 3}));
  EXPECT_EQ(file.shape("/particles/all/radius/value"), (h5::Dims{1, 7}));
  EXPECT_EQ(file.shape("/particles/all/id/step"), (h5::Dims{1}));
  EXPECT_EQ(file.shape("/contacts/pairs"), (h5::Dims{9, 2}));
  EXPECT_EQ(file.read<std::int64_t>("/contacts/frame_count").data, (std::vector<std::int64_t>{9}));
}

TEST(SnapshotWriter, AppendDropsFramesAfterTheRestartStep) {
  const fs::path path = fresh_dir("snap_append") / "snapshots.h5";
  {
    dem::SnapshotWriter writer(path, "", false);
    for (int s = 0; s < 6; ++s) writer.write(test::test_frame(s, 20));
  }
  {
    dem::SnapshotWriter writer(path, "resumed", true, 2);
    EXPECT_EQ(writer.frames(), 3u);  // steps 0, 1, 2 kept
    writer.write(test::test_frame(103, 20));
  }
  const auto frames = read_all(path);
  ASSERT_EQ(frames.size(), 4u);
  EXPECT_TRUE(test::same_frame(frames[2], test::sorted_by_id(test::test_frame(2, 20))));
  EXPECT_TRUE(test::same_frame(frames[3], test::sorted_by_id(test::test_frame(103, 20))));
  EXPECT_EQ(h5::File::open(path).group(layout::parameters).string_attribute(layout::scene_attribute),
            "resumed");
}

hsize_t storage_bytes(const fs::path& path, const std::string& dataset) {
  h5::Handle f(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose);
  h5::Handle d(H5Dopen2(f.id(), dataset.c_str(), H5P_DEFAULT), H5Dclose);
  return H5Dget_storage_size(d.id());
}

// Dry frames (no capillary forces, or all zero) leave their capillary rows unwritten: they read as
// zeros and take no space; a wet frame after them stores its own.
TEST(SnapshotWriter, DryContactsStoreZeroCapillaryForce) {
  const fs::path path = fresh_dir("snap_dry") / "snapshots.h5";
  const std::string capillary = layout::contact_vector("force_capillary");
  Frame zeros = test::test_frame(5, 10);
  std::fill(zeros.contacts.force_capillary.begin(), zeros.contacts.force_capillary.end(), Vec3::Zero());
  {
    dem::SnapshotWriter writer(path, "", false);
    writer.write(test::test_frame(4, 10, false));
    writer.write(zeros);
  }
  EXPECT_EQ(storage_bytes(path, capillary), 0u);
  { dem::SnapshotWriter(path, "", true).write(test::test_frame(6, 10)); }
  EXPECT_GT(storage_bytes(path, capillary), 0u);
  const auto frames = read_all(path);
  ASSERT_EQ(frames.size(), 3u);
  ASSERT_EQ(frames[0].contacts.size(), 12u);
  EXPECT_EQ(frames[0].contacts.force_capillary, std::vector<Vec3>(12, Vec3::Zero()));
  EXPECT_EQ(frames[1].contacts.force_capillary, std::vector<Vec3>(15, Vec3::Zero()));
  EXPECT_TRUE(test::same_frame(frames[2], test::sorted_by_id(test::test_frame(6, 10))));
}

// The particle values are compressed by the writer itself, chunk by chunk; a frame of more
// particles than a chunk holds ends in a padded chunk. HDF5 must read them back through the
// filters the datasets declare (shuffle, then deflate), as h5py and ParaView do.
TEST(SnapshotWriter, CompressedValuesOfSeveralChunksReadBackExactly) {
  const fs::path path = fresh_dir("snap_chunks") / "snapshots.h5";
  constexpr std::size_t particles = 65536 + 1000;  // two chunks per frame
  {
    dem::SnapshotWriter writer(path, "", false);
    for (int s = 0; s < 2; ++s) writer.write(test::test_frame(s, particles));
  }
  const auto frames = read_all(path);
  ASSERT_EQ(frames.size(), 2u);
  for (int s = 0; s < 2; ++s)
    EXPECT_TRUE(test::same_frame(frames[s], test::sorted_by_id(test::test_frame(s, particles)))) << s;
  h5::Handle f(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose);
  for (const std::string field : {"position", "id"}) {
    h5::Handle d(H5Dopen2(f.id(), layout::value(field).c_str(), H5P_DEFAULT), H5Dclose);
    h5::Handle dcpl(H5Dget_create_plist(d.id()), H5Pclose);
    ASSERT_EQ(H5Pget_nfilters(dcpl.id()), 2) << field;
    auto filter = [&](unsigned k) {
      unsigned flags = 0;
      std::size_t values = 0;  // none asked for
      return H5Pget_filter2(dcpl.id(), k, &flags, &values, nullptr, 0, nullptr, nullptr);
    };
    EXPECT_EQ(filter(0), H5Z_FILTER_SHUFFLE) << field;
    EXPECT_EQ(filter(1), H5Z_FILTER_DEFLATE) << field;
    const hsize_t width = field == "position" ? 3 : 1;
    EXPECT_LT(H5Dget_storage_size(d.id()), 2 * particles * width * sizeof(double)) << field;  // compressed
  }
}

// Only exact +0 rows go unstored: a -0 is a value, and reads back as -0.
TEST(SnapshotWriter, ANegativeZeroCapillaryForceIsStored) {
  const fs::path path = fresh_dir("snap_negative_zero") / "snapshots.h5";
  Frame f = test::test_frame(5, 10);
  std::fill(f.contacts.force_capillary.begin(), f.contacts.force_capillary.end(), Vec3::Zero());
  f.contacts.force_capillary[3].y() = -0.0;
  { dem::SnapshotWriter(path, "", false).write(f); }
  EXPECT_GT(storage_bytes(path, layout::contact_vector("force_capillary")), 0u);
  const Frame read = read_all(path).at(0);
  ASSERT_EQ(read.contacts.size(), 15u);
  EXPECT_TRUE(std::signbit(read.contacts.force_capillary[3].y()));
  EXPECT_FALSE(std::signbit(read.contacts.force_capillary[4].y()));
}

// A restart cuts the wet frames after its step off the capillary table; the zero rows of a dry
// frame written next, into the same chunk, are not stored and must read as zero, not as the rows
// that were cut.
TEST(SnapshotWriter, ZeroCapillaryRowsAfterARestartReadAsZero) {
  const fs::path path = fresh_dir("snap_cut") / "snapshots.h5";
  {
    dem::SnapshotWriter writer(path, "", false);
    for (int s = 0; s < 6; ++s) writer.write(test::test_frame(s, 10));  // frames of 0-15 contacts
  }
  {
    dem::SnapshotWriter writer(path, "", true, 2);  // keeps steps 0, 1, 2
    writer.write(test::test_frame(5, 10, false));
  }
  const auto frames = read_all(path);
  ASSERT_EQ(frames.size(), 4u);
  for (int s = 0; s < 3; ++s)
    EXPECT_TRUE(test::same_frame(frames[s], test::sorted_by_id(test::test_frame(s, 10))));
  ASSERT_EQ(frames[3].contacts.size(), 15u);
  EXPECT_EQ(frames[3].contacts.force_capillary, std::vector<Vec3>(15, Vec3::Zero()));
}

// A file written before the writer compressed its own chunks stores the particle values raw: a
// restart continues it through HDF5's write path, and every frame reads back exactly.
TEST(SnapshotWriter, AFileWithRawParticleValuesIsContinuedAsItIs) {
  const fs::path path = fresh_dir("snap_raw") / "snapshots.h5";
  {
    dem::SnapshotWriter writer(path, "", false);
    for (int s = 0; s < 2; ++s) writer.write(test::test_frame(s, 10));
  }
  {  // rewrite every value dataset raw, as the first files were
    h5::Handle f(H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT), H5Fclose);
    ASSERT_TRUE(f.valid());
    for (const std::string field :
         {"position", "velocity", "angular_velocity", "force", "radius", "mass", "id"}) {
      const std::string name = layout::value(field);
      h5::Handle d(H5Dopen2(f.id(), name.c_str(), H5P_DEFAULT), H5Dclose);
      h5::Handle type(H5Dget_type(d.id()), H5Tclose);
      h5::Handle space(H5Dget_space(d.id()), H5Sclose);
      std::vector<std::uint8_t> data(static_cast<std::size_t>(H5Sget_simple_extent_npoints(space.id())) *
                                     H5Tget_size(type.id()));
      ASSERT_GE(H5Dread(d.id(), type.id(), H5S_ALL, H5S_ALL, H5P_DEFAULT, data.data()), 0);
      h5::Handle dcpl(H5Dget_create_plist(d.id()), H5Pclose);
      ASSERT_GE(H5Premove_filter(dcpl.id(), H5Z_FILTER_ALL), 0);
      d = h5::Handle();
      ASSERT_GE(H5Ldelete(f.id(), name.c_str(), H5P_DEFAULT), 0);
      h5::Handle raw(
          H5Dcreate2(f.id(), name.c_str(), type.id(), space.id(), H5P_DEFAULT, dcpl.id(), H5P_DEFAULT),
          H5Dclose);
      ASSERT_TRUE(raw.valid()) << name;
      ASSERT_GE(H5Dwrite(raw.id(), type.id(), H5S_ALL, H5S_ALL, H5P_DEFAULT, data.data()), 0);
    }
  }
  { dem::SnapshotWriter(path, "", true).write(test::test_frame(2, 10)); }
  const auto frames = read_all(path);
  ASSERT_EQ(frames.size(), 3u);
  for (int s = 0; s < 3; ++s)
    EXPECT_TRUE(test::same_frame(frames[s], test::sorted_by_id(test::test_frame(s, 10)))) << s;
  h5::Handle f(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose);
  h5::Handle d(H5Dopen2(f.id(), layout::value("position").c_str(), H5P_DEFAULT), H5Dclose);
  h5::Handle dcpl(H5Dget_create_plist(d.id()), H5Pclose);
  EXPECT_EQ(H5Pget_nfilters(dcpl.id()), 0) << "the continued file keeps its raw layout";
}

TEST(SnapshotWriter, AFrameWithoutRecordedContactsReadsBackAsSuch) {
  const fs::path path = fresh_dir("snap_unrecorded") / "snapshots.h5";
  {
    dem::SnapshotWriter writer(path, "", false);
    for (int s = 0; s < 3; ++s) {
      Frame f = test::test_frame(s, 10);
      if (s == 1) f.contacts = FrameContacts{}, f.contacts_recorded = false;
      writer.write(f);
    }
    Frame wrong = test::test_frame(3, 10);
    wrong.contacts_recorded = false;  // but holds contacts
    EXPECT_THROW(writer.write(wrong), RunError);
  }
  const auto frames = read_all(path);
  ASSERT_EQ(frames.size(), 3u);
  EXPECT_TRUE(frames[0].contacts_recorded);
  EXPECT_FALSE(frames[1].contacts_recorded);
  EXPECT_EQ(frames[1].contacts.size(), 0u);
  EXPECT_TRUE(frames[2].contacts_recorded);
  EXPECT_TRUE(test::same_frame(frames[2], test::sorted_by_id(test::test_frame(2, 10))));
}

// A file from before frames could skip their contacts has no /contacts/recorded: every frame
// counts as recorded, and a restart that appends to it adds the dataset.
TEST(SnapshotWriter, AFileWithoutTheRecordedFlagsCountsEveryFrameAsRecorded) {
  const fs::path path = fresh_dir("snap_old_layout") / "snapshots.h5";
  {
    dem::SnapshotWriter writer(path, "", false);
    for (int s = 0; s < 3; ++s) writer.write(test::test_frame(s, 10));
  }
  {
    h5::Handle f(H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT), H5Fclose);
    ASSERT_TRUE(f.valid());
    ASSERT_GE(H5Ldelete(f.id(), layout::contact_recorded.c_str(), H5P_DEFAULT), 0);
  }
  for (const Frame& f : read_all(path)) EXPECT_TRUE(f.contacts_recorded);
  {
    dem::SnapshotWriter writer(path, "", true, 1);
    Frame f = test::test_frame(5, 10);
    f.contacts = FrameContacts{}, f.contacts_recorded = false;
    writer.write(f);
  }
  const auto frames = read_all(path);
  ASSERT_EQ(frames.size(), 3u);
  EXPECT_TRUE(frames[0].contacts_recorded);
  EXPECT_TRUE(frames[1].contacts_recorded);
  EXPECT_FALSE(frames[2].contacts_recorded);
}

TEST(SnapshotWriter, ChangingParticleCountIsARunError) {
  const fs::path path = fresh_dir("snap_count") / "snapshots.h5";
  dem::SnapshotWriter writer(path, "", false);
  writer.write(test::test_frame(0, 10));
  EXPECT_THROW(writer.write(test::test_frame(1, 11)), RunError);
}

}  // namespace
}  // namespace grainbridge
