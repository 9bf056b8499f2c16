// Contact dumps that LIGGGHTS 3.8 writes with unnamed c_ID[k] columns (tests/data/liggghts/),
// named by the compute and its keywords: every contact's force must be the force its particle
// feels (each bead here has one contact), and its branch the line to the partner or the contact point.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <filesystem>

#include "coarse_grain/readers/pair_dump.hpp"
#include "coarse_grain/readers/read_frames.hpp"
#include "common/error.hpp"

namespace grainbridge::coarse_grain {
namespace {

namespace fs = std::filesystem;
const fs::path data = fs::path(GRAINBRIDGE_SOURCE_DIR) / "tests" / "data" / "liggghts";

Frame read_with(const std::string& atoms, const std::string& contacts, const std::string& columns) {
  ReadOptions o;
  o.format = DumpFormat::liggghts;
  o.contact_dumps = {data / contacts};
  if (!columns.empty()) o.contact_columns = {columns};
  const auto frames = read_frames({data / atoms}, o);
  EXPECT_EQ(frames.size(), 1u);
  return frames.front();
}

// The force on particle `id` in the particle dump (printed to 6 digits by LIGGGHTS' default format).
Vec3 particle_force(const Frame& f, std::int64_t id) {
  for (std::size_t i = 0; i < f.size(); ++i)
    if (f.id[i] == id) return f.force[i];
  ADD_FAILURE() << "no particle " << id;
  return Vec3::Zero();
}

void expect_close(const Vec3& a, const Vec3& b) {
  EXPECT_LT((a - b).norm(), 1e-5 * b.norm()) << a.transpose() << " vs " << b.transpose();
}

TEST(LiggghtsLocalDump, PairGranLocalWithoutKeywordsSplitsTheForceAlongTheLineOfCentres) {
  const Frame f = read_with("atoms.dump", "pairs_default.dump", "pair/gran/local");
  const auto& c = f.contacts;
  ASSERT_EQ(c.size(), 1u);
  EXPECT_EQ(c.pairs[0][0], 2);
  EXPECT_EQ(c.pairs[0][1], 3);
  expect_close(c.branch[0], Vec3(0.003 - 0.00499, 0.0, 0.0));
  expect_close(c.force_normal[0] + c.force_tangential[0], particle_force(f, 2));
  EXPECT_NEAR(c.force_normal[0].cross(c.branch[0]).norm(), 0.0, 1e-20);  // normal along the branch
}

TEST(LiggghtsLocalDump, KeywordsInAnyOrderNameTheColumnsInLiggghtsOrder) {
  const Frame f = read_with("atoms_keywords.dump", "pairs_keywords.dump",
                            "pair/gran/local:delta,force_tangential,id,force_normal,force");
  const auto& c = f.contacts;
  ASSERT_EQ(c.size(), 1u);
  expect_close(c.force_normal[0], Vec3(particle_force(f, 2).x(), 0.0, 0.0));
  expect_close(c.force_tangential[0], Vec3(0.0, particle_force(f, 2).y(), 0.0));
}

TEST(LiggghtsLocalDump, WallGranLocalPlacesTheContactAtItsPointAndNamesTheMesh) {
  const Frame f = read_with("atoms.dump", "walls_default.dump", "wall/gran/local");
  const auto& c = f.contacts;
  ASSERT_EQ(c.size(), 1u);
  EXPECT_EQ(c.pairs[0][0], 1);
  EXPECT_EQ(c.pairs[0][1], -1000);                     // the wall of mesh 0
  expect_close(c.branch[0], Vec3(0.0, 0.0, 0.00099));  // from the contact point on z = 0
  expect_close(c.force_normal[0] + c.force_tangential[0], particle_force(f, 1));
  EXPECT_GT(c.force_normal[0].z(), 0.0);  // the plane pushes the bead up
}

// The pair and the wall dump of one LIGGGHTS run, each with its own map, give both contacts.
TEST(LiggghtsLocalDump, APairAndAWallDumpEachWithItsMapAddUp) {
  ReadOptions o;
  o.format = DumpFormat::liggghts;
  o.contact_dumps = {data / "pairs_default.dump", data / "walls_default.dump"};
  o.contact_columns = {"pair/gran/local", "wall/gran/local"};
  const auto frames = read_frames({data / "atoms.dump"}, o);
  ASSERT_EQ(frames.size(), 1u);
  const auto& c = frames[0].contacts;
  ASSERT_EQ(c.size(), 2u);
  EXPECT_EQ(c.pairs[0], (std::array<std::int64_t, 2>{2, 3}));
  EXPECT_EQ(c.pairs[1], (std::array<std::int64_t, 2>{1, -1000}));
  expect_close(c.force_normal[1] + c.force_tangential[1], particle_force(frames[0], 1));
  o.contact_columns = {"pair/gran/local", "wall/gran/local", "pair/gran/local"};
  try {
    read_frames({data / "atoms.dump"}, o);
    ADD_FAILURE() << "three maps for two files accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("--contact-columns: expected one column map for every --contacts "
                                         "file or one per file, got 3 for 2 files"),
              std::string::npos)
        << e.what();
  }
}

TEST(LiggghtsLocalDump, AColumnMapThatDoesNotFitIsAnInputErrorNamingTheCounts) {
  try {
    read_with("atoms.dump", "pairs_default.dump", "pair/gran/local:id,force");
    FAIL() << "a 25-column dump read as 6 columns";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("the keywords give 6 columns, the dump has 25"), std::string::npos)
        << e.what();
  }
  EXPECT_THROW(read_with("atoms.dump", "pairs_default.dump", "pair/local"), InputError);
  EXPECT_THROW(read_with("atoms.dump", "pairs_default.dump", "pair/gran/local:id,forces"), InputError);
  // Without a map the unnamed columns are refused, and the message says how to name them.
  try {
    read_with("atoms.dump", "pairs_default.dump", "");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("--contact-columns"), std::string::npos) << e.what();
  }
}

// A triclinic box's BOX BOUNDS line holds its bounding box and tilt factors; scaled positions are
// fractions along the tilted edges. Both dumps (tests/data/README.md) hold the same four beads.
TEST(LiggghtsDump, ScaledPositionsInATriclinicBoxLandWhereLiggghtsPutTheBeads) {
  ReadOptions o;
  o.format = DumpFormat::liggghts;
  o.time_step = 1e-7;
  const auto scaled = read_frames({data / "triclinic_scaled.dump"}, o);
  const auto plain = read_frames({data / "triclinic.dump"}, o);
  ASSERT_EQ(scaled.size(), 1u);
  ASSERT_EQ(plain.size(), 1u);
  ASSERT_EQ(scaled[0].size(), 4u);
  for (std::size_t i = 0; i < 4; ++i) {
    EXPECT_EQ(scaled[0].id[i], plain[0].id[i]);
    // 6 printed digits of fractions of a 0.02 m box
    EXPECT_LT((scaled[0].position[i] - plain[0].position[i]).norm(), 1e-8)
        << "bead " << plain[0].id[i] << ": " << scaled[0].position[i].transpose() << " vs "
        << plain[0].position[i].transpose();
  }
}

}  // namespace
}  // namespace grainbridge::coarse_grain
