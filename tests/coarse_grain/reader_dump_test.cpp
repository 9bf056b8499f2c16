#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <zlib.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>

#include "coarse_grain/readers/read_frames.hpp"
#include "common/error.hpp"

namespace grainbridge::coarse_grain {
namespace {

namespace fs = std::filesystem;
using testing::HasSubstr;

fs::path dir() {
  static const fs::path d = [] {
    const fs::path p = fs::temp_directory_path() / ("grainbridge_reader_" + std::to_string(::getpid()));
    fs::remove_all(p);
    fs::create_directories(p);
    return p;
  }();
  return d;
}

fs::path write_file(const std::string& name, const std::string& text) {
  const fs::path p = dir() / name;
  std::ofstream(p) << text;
  return p;
}

// Columns shuffled, LAMMPS' wx names, diameter instead of radius, ids out of order.
const std::string two_steps =
    "ITEM: TIMESTEP\n1000\nITEM: NUMBER OF ATOMS\n2\nITEM: BOX BOUNDS pp pp ff\n-1 1\n-1 1\n0 0.5\n"
    "ITEM: ATOMS vz type fx wx id x vy z vx y wy fz wz fy diameter mass\n"
    "0.3 1 10 4 7 0.01 0.2 0.03 0.1 0.02 5 30 6 20 0.002 4e-6\n"
    "-0.3 1 -10 -4 2 -0.01 -0.2 -0.03 -0.1 -0.02 -5 -30 -6 -20 0.004 3e-5\n"
    "ITEM: TIMESTEP\n2000\nITEM: NUMBER OF ATOMS\n1\nITEM: BOX BOUNDS pp pp ff\n-1 1\n-1 1\n0 0.5\n"
    "ITEM: ATOMS vz type fx wx id x vy z vx y wy fz wz fy diameter mass\n"
    "0.5 1 1 2 9 0.5 0.25 0.125 0.75 0.375 3 4 5 6 0.001 1e-6\n";

ReadOptions with_step(double dt) {
  ReadOptions o;
  o.time_step = dt;
  return o;
}

TEST(DumpReader, ShuffledColumnsAndSeveralTimestepsReadInIdOrder) {
  const auto frames = read_frames({write_file("two.dump", two_steps)}, with_step(1e-5));
  ASSERT_EQ(frames.size(), 2u);
  const Frame& f = frames[0];
  EXPECT_EQ(f.step, 1000);
  EXPECT_DOUBLE_EQ(f.time, 1000 * 1e-5);
  ASSERT_EQ(f.id, (std::vector<std::int64_t>{2, 7}));
  EXPECT_EQ(f.position[1], Vec3(0.01, 0.02, 0.03));
  EXPECT_EQ(f.velocity[1], Vec3(0.1, 0.2, 0.3));
  EXPECT_EQ(f.angular_velocity[1], Vec3(4, 5, 6));
  EXPECT_EQ(f.force[1], Vec3(10, 20, 30));
  EXPECT_EQ(f.radius, (std::vector<double>{0.002, 0.001}));
  EXPECT_EQ(f.mass, (std::vector<double>{3e-5, 4e-6}));
  EXPECT_EQ(f.position[0], Vec3(-0.01, -0.02, -0.03));
  EXPECT_EQ(frames[1].id, (std::vector<std::int64_t>{9}));
  EXPECT_EQ(frames[1].velocity[0], Vec3(0.75, 0.25, 0.5));
}

TEST(DumpReader, GzipDumpReadsLikeThePlainOne) {
  const fs::path gz = dir() / "two.dump.gz";
  gzFile out = gzopen(gz.c_str(), "wb");
  gzwrite(out, two_steps.data(), static_cast<unsigned>(two_steps.size()));
  gzclose(out);
  const auto plain = read_frames({write_file("plain.dump", two_steps)}, with_step(1e-5));
  const auto zipped = read_frames({gz}, with_step(1e-5));
  ASSERT_EQ(zipped.size(), 2u);
  EXPECT_EQ(zipped[1].position, plain[1].position);
  EXPECT_EQ(zipped[0].mass, plain[0].mass);
}

TEST(DumpReader, MassFromDensityWhenThereIsNoMassColumn) {
  const auto path =
      write_file("nomass.dump",
                 "ITEM: TIMESTEP\n5\nITEM: NUMBER OF ATOMS\n1\nITEM: ATOMS id x y z vx vy vz radius\n"
                 "1 0 0 0 0 0 0 0.001\n");
  ReadOptions o;
  o.density = 2500.0;
  const auto frames = read_frames({path}, o);
  EXPECT_DOUBLE_EQ(frames.at(0).mass.at(0), 4.0 / 3.0 * std::numbers::pi * 1e-9 * 2500.0);
  EXPECT_EQ(frames[0].time, 5.0);  // no time step: time is the TIMESTEP number
  EXPECT_EQ(frames[0].angular_velocity[0], Vec3::Zero());
}

TEST(DumpReader, TimeWindowSelectsFrames) {
  ReadOptions o = with_step(1e-3);
  o.time_from = 1.5;
  o.time_to = 2.5;
  const auto frames = read_frames({write_file("window.dump", two_steps)}, o);
  ASSERT_EQ(frames.size(), 1u);
  EXPECT_EQ(frames[0].step, 2000);
}

TEST(DumpReader, ScaledCoordinatesUseTheBox) {
  const auto path =
      write_file("scaled.dump",
                 "ITEM: TIMESTEP\n0\nITEM: NUMBER OF ATOMS\n1\nITEM: BOX BOUNDS ff ff ff\n-1 1\n0 2\n0 4\n"
                 "ITEM: ATOMS id xs ys zs vx vy vz radius mass\n1 0.25 0.5 0.75 0 0 0 1e-3 1e-6\n");
  EXPECT_EQ(read_frames({path}, {}).at(0).position[0], Vec3(-0.5, 1.0, 3.0));
}

TEST(PairDumpReader, ContactsAttachByTimestepAndTotalForceSplitsAlongTheBranch) {
  const auto atoms =
      write_file("pair_atoms.dump",
                 "ITEM: TIMESTEP\n10\nITEM: NUMBER OF ATOMS\n2\nITEM: ATOMS id x y z vx vy vz radius mass\n"
                 "1 0 0 0 0 0 0 1e-3 1e-6\n2 0.002 0 0 0 0 0 1e-3 1e-6\n"
                 "ITEM: TIMESTEP\n20\nITEM: NUMBER OF ATOMS\n2\nITEM: ATOMS id x y z vx vy vz radius mass\n"
                 "1 0 0 0 0 0 0 1e-3 1e-6\n2 0 0.002 0 0 0 0 1e-3 1e-6\n");
  const auto pairs =
      write_file("pairs.dump",
                 "ITEM: TIMESTEP\n10\nITEM: NUMBER OF ENTRIES\n1\nITEM: BOX BOUNDS ff ff ff\n0 1\n0 1\n0 1\n"
                 "ITEM: ENTRIES fz id2 fx fy id1\n0 2 -3 4 1\n"
                 "ITEM: TIMESTEP\n20\nITEM: NUMBER OF ENTRIES\n1\n"
                 "ITEM: ENTRIES id1 id2 fnx fny fnz ftx fty ftz cpx cpy cpz\n1 2 0 -5 0 1 0 0 0 0.001 0\n");
  ReadOptions o;
  o.contact_dumps = {pairs};
  const auto frames = read_frames({atoms}, o);
  ASSERT_EQ(frames.size(), 2u);
  const FrameContacts& c = frames[0].contacts;
  ASSERT_EQ(c.size(), 1u);
  EXPECT_EQ(c.pairs[0], (std::array<std::int64_t, 2>{1, 2}));
  EXPECT_EQ(c.branch[0], Vec3(-0.002, 0, 0));  // x_1 - x_2
  EXPECT_EQ(c.force_normal[0], Vec3(-3, 0, 0));
  EXPECT_EQ(c.force_tangential[0], Vec3(0, 4, 0));
  EXPECT_EQ(frames[1].contacts.force_normal[0], Vec3(0, -5, 0));
  EXPECT_EQ(frames[1].contacts.force_tangential[0], Vec3(1, 0, 0));
}

// The message names the file, the line and the column.
void expect_input_error(const std::string& name, const std::string& text, const std::string& needle,
                        ReadOptions options = with_step(1.0)) {
  const auto path = write_file(name, text);
  try {
    read_frames({path}, options);
    ADD_FAILURE() << "no error for " << name;
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr(path.string())) << e.what();
    EXPECT_THAT(e.what(), HasSubstr(needle)) << e.what();
  }
}

const std::string header = "ITEM: TIMESTEP\n0\nITEM: NUMBER OF ATOMS\n1\n";

TEST(DumpReader, MissingColumnNamesHeaderLineAndColumn) {
  expect_input_error("novz.dump", header + "ITEM: ATOMS id x y z vx vy radius mass\n1 0 0 0 0 0 1 1\n",
                     ":5: ITEM: ATOMS has no column 'vz'");
  expect_input_error("noradius.dump", header + "ITEM: ATOMS id x y z vx vy vz mass\n1 0 0 0 0 0 0 1\n",
                     ":5: ITEM: ATOMS has no column 'radius'");
  expect_input_error("noid.dump", header + "ITEM: ATOMS x y z vx vy vz radius mass\n0 0 0 0 0 0 1 1\n",
                     "no column 'id'");
}

TEST(DumpReader, MissingMassAndDensityIsAnError) {
  expect_input_error("nodensity.dump", header + "ITEM: ATOMS id x y z vx vy vz radius\n1 0 0 0 0 0 0 1\n",
                     "--density");
}

TEST(DumpReader, BadValuesNameTheRowLine) {
  expect_input_error("nan.dump", header + "ITEM: ATOMS id x y z vx vy vz radius mass\n1 0 0 zero 0 0 0 1 1\n",
                     ":6: column 'z': expected a number, found 'zero'");
  expect_input_error("short.dump", header + "ITEM: ATOMS id x y z vx vy vz radius mass\n1 0 0 0 0 0 1 1\n",
                     ":6: expected 9 columns");
  expect_input_error("negative.dump",
                     header + "ITEM: ATOMS id x y z vx vy vz radius mass\n1 0 0 0 0 0 0 -1 1\n",
                     ":6: column 'radius': expected a positive value");
  // A mass of zero or below had been coarse-grained into a density of zero or below.
  expect_input_error("zero_mass.dump",
                     header + "ITEM: ATOMS id x y z vx vy vz radius mass\n1 0 0 0 0 0 0 1 0\n",
                     ":6: column 'mass': expected a positive value");
  expect_input_error("negative_mass.dump",
                     header + "ITEM: ATOMS id x y z vx vy vz radius mass\n1 0 0 0 0 0 0 1 -2e-6\n",
                     ":6: column 'mass': expected a positive value");
  expect_input_error("truncated.dump", header + "ITEM: ATOMS id x y z vx vy vz radius mass\n", "truncated");
  expect_input_error(
      "duplicate.dump",
      "ITEM: TIMESTEP\n0\nITEM: NUMBER OF ATOMS\n2\nITEM: ATOMS id x y z vx vy vz radius mass\n"
      "1 0 0 0 0 0 0 1 1\n1 0 0 0 0 0 0 1 1\n",
      "duplicate id 1");
  expect_input_error("garbage.dump", "ITEM: TIMESTEP\nabc\n", ":2: ITEM: TIMESTEP: expected a number");
  expect_input_error("backwards.dump",
                     header + "ITEM: ATOMS id x y z vx vy vz radius mass\n1 0 0 0 0 0 0 1 1\n" + header +
                         "ITEM: ATOMS id x y z vx vy vz radius mass\n1 0 0 0 0 0 0 1 1\n",
                     "does not increase");
}

// A count the file does not hold is reported when the rows run out, with the count's line; it is
// never reserved up front (99999999999 rows of 9 columns: a failed allocation of 7 TB).
TEST(DumpReader, HugeRowCountIsAnErrorWhenTheRowsRunOut) {
  const std::string columns = "ITEM: ATOMS id x y z vx vy vz radius mass\n";
  const std::string row = "1 0 0 0 0 0 0 1 1\n";
  const std::string huge = "ITEM: TIMESTEP\n0\nITEM: NUMBER OF ATOMS\n99999999999\n";
  expect_input_error("count_huge.dump", huge + columns + row,
                     ":6: the file ends: the block has 1 of the 99999999999 rows that 'ITEM: NUMBER OF' on "
                     "line 4 announces");
  expect_input_error("count_next.dump", huge + columns + row + header + columns + row,
                     ":7: found 'ITEM: TIMESTEP': the block has 1 of the 99999999999 rows");
  expect_input_error(
      "count_int64.dump", "ITEM: TIMESTEP\n0\nITEM: NUMBER OF ATOMS\n99999999999999999999\n" + columns + row,
      ":4: ITEM: NUMBER OF ATOMS: expected one non-negative integer, found '99999999999999999999', "
      "which is too large");
  expect_input_error("count_1e30.dump", "ITEM: TIMESTEP\n0\nITEM: NUMBER OF ATOMS\n1e30\n" + columns + row,
                     ":4: ITEM: NUMBER OF ATOMS: expected one non-negative integer");
  expect_input_error("step_1e30.dump", "ITEM: TIMESTEP\n1e30\n",
                     ":2: ITEM: TIMESTEP: expected one non-negative");
  const auto frames = read_frames(
      {write_file("count_1e0.dump", "ITEM: TIMESTEP\n0\nITEM: NUMBER OF ATOMS\n1e0\n" + columns + row)},
      with_step(1.0));
  EXPECT_EQ(frames.at(0).size(), 1u);  // a count written as a float still reads
}

// nan and inf parse as numbers: in a column the reader uses they are an error naming the line and
// the column; in one it ignores (here 'type') they are left alone.
TEST(DumpReader, NonFiniteValuesInUsedColumnsAreErrors) {
  const std::string columns = "ITEM: ATOMS id type x y z vx vy vz wx wy wz fx fy fz radius mass\n";
  const auto with = [&](const std::string& row) { return header + columns + row + "\n"; };
  expect_input_error("nan_x.dump", with("1 1 nan 0 0 0 0 0 0 0 0 0 0 0 1 1"),
                     ":6: column 'x': expected a finite number, found nan");
  expect_input_error("inf_z.dump", with("1 1 0 0 inf 0 0 0 0 0 0 0 0 0 1 1"),
                     ":6: column 'z': expected a finite number, found inf");
  expect_input_error("inf_vy.dump", with("1 1 0 0 0 0 -inf 0 0 0 0 0 0 0 1 1"),
                     ":6: column 'vy': expected a finite number, found -inf");
  expect_input_error("nan_wz.dump", with("1 1 0 0 0 0 0 0 0 0 NaN 0 0 0 1 1"), ":6: column 'wz'");
  expect_input_error("inf_fx.dump", with("1 1 0 0 0 0 0 0 0 0 0 infinity 0 0 1 1"), ":6: column 'fx'");
  expect_input_error("inf_radius.dump", with("1 1 0 0 0 0 0 0 0 0 0 0 0 0 inf 1"),
                     ":6: column 'radius': expected a finite");
  expect_input_error("nan_mass.dump", with("1 1 0 0 0 0 0 0 0 0 0 0 0 0 1 nan"),
                     ":6: column 'mass': expected a finite");
  expect_input_error("nan_id.dump",
                     "ITEM: TIMESTEP\n0\nITEM: NUMBER OF ATOMS\n2\n" + columns +
                         "1 1 0 0 0 0 0 0 0 0 0 0 0 0 1 1\nnan 1 0 0 0 0 0 0 0 0 0 0 0 0 1 1\n",
                     ":7: column 'id': expected a finite number, found nan");
  expect_input_error("huge_id.dump", with("1e300 1 0 0 0 0 0 0 0 0 0 0 0 0 1 1"),
                     ":6: column 'id': expected an integer");
  const auto frames =
      read_frames({write_file("nan_type.dump", with("1 nan 0 0 0 0 0 0 0 0 0 0 0 0 1 1"))}, with_step(1.0));
  EXPECT_EQ(frames.at(0).size(), 1u);
}

// Positions more than the box's largest side outside BOX BOUNDS are refused: wrapped coordinates
// on every axis, unwrapped ones on the non-periodic axes only (periodic images lie any number of
// boxes away). Without BOX BOUNDS nothing is known, and positions are taken as they are.
TEST(DumpReader, PositionsFarOutsideTheBoxAreErrors) {
  const auto block = [](const std::string& flags, const std::string& columns, const std::string& row) {
    return "ITEM: TIMESTEP\n0\nITEM: NUMBER OF ATOMS\n1\nITEM: BOX BOUNDS " + flags +
           "\n-1 1\n-1 1\n0 0.5\nITEM: ATOMS id " + columns + " vx vy vz radius mass\n1 " + row +
           " 0 0 0 1e-3 1e-6\n";
  };
  expect_input_error(
      "huge_x.dump", block("ff ff ff", "x y z", "1e300 0 0"),
      ":10: column 'x': the position 1e+300 m lies outside the box bounds -1 .. 1 m (line 6) by "
      "more than the box's largest side, 2 m");
  expect_input_error("far_z.dump", block("pp pp ff", "x y z", "0 0 -2.6"),
                     ":10: column 'z': the position -2.6 m");
  expect_input_error("far_zu.dump", block("pp pp ff", "xu yu zu", "0 0 2.6"), ":10: column 'zu'");
  expect_input_error("far_xs.dump", block("ff ff ff", "xs ys zs", "0.5 0.5 1e300"), ":10: column 'zs'");
  expect_input_error(
      "far_x_triclinic.dump",
      "ITEM: TIMESTEP\n0\nITEM: NUMBER OF ATOMS\n1\nITEM: BOX BOUNDS xy xz yz ff pp pp\n"
      "-1 1 0.1\n-1 1 0\n0 0.5 0\nITEM: ATOMS id x y z vx vy vz radius mass\n1 3.5 0 0 0 0 0 1e-3 1e-6\n",
      ":10: column 'x'");
  expect_input_error("triclinic_no_tilt.dump", block("xy xz yz ff pp pp", "x y z", "0 0 0"),
                     ":6: ITEM: BOX BOUNDS xy xz yz: expected 'lo hi tilt' on each of three lines");
  // Inside the margin, an unwrapped periodic image far away, a box without flags (maybe periodic)
  // for unwrapped positions, and no box at all: all read.
  const std::vector<std::pair<std::string, std::string>> fine = {
      {block("ff ff ff", "x y z", "2.9 -2.9 2.4"), "inside_margin"},
      {block("pp pp ff", "xu yu zu", "1e6 -1e6 0.1"), "unwrapped_image"},
      {block("", "xu yu zu", "0 0 1e6"), "unwrapped_no_flags"},
      {header + "ITEM: ATOMS id x y z vx vy vz radius mass\n1 1e6 0 0 0 0 0 1e-3 1e-6\n", "no_box"}};
  for (const auto& [text, name] : fine)
    EXPECT_EQ(read_frames({write_file(name + ".dump", text)}, with_step(1.0)).at(0).size(), 1u) << name;
}

TEST(DumpReader, BoxBoundsMustBeFiniteAndOrdered) {
  const std::string rest = "0 1\n0 1\nITEM: ATOMS id x y z vx vy vz radius mass\n1 0 0 0 0 0 0 1 1\n";
  expect_input_error("box_inf.dump", header + "ITEM: BOX BOUNDS ff ff ff\n-inf 1\n" + rest,
                     ":6: ITEM: BOX BOUNDS: expected finite bounds");
  expect_input_error("box_nan.dump", header + "ITEM: BOX BOUNDS ff ff ff\n0 nan\n" + rest,
                     ":6: ITEM: BOX BOUNDS: expected finite bounds");
  expect_input_error("box_backwards.dump", header + "ITEM: BOX BOUNDS ff ff ff\n1 0\n" + rest,
                     ":6: ITEM: BOX BOUNDS: expected finite bounds 'lo hi' with lo <= hi");
}

TEST(DumpReader, ScaledCoordinatesWithoutABoxAreAnError) {
  expect_input_error(
      "nobox_scaled.dump",
      header + "ITEM: ATOMS id type xs ys zs vx vy vz radius mass\n1 1 0.2 0.5 0.7 0 0 0 1e-3 1e-5\n",
      ":5: columns 'xs ys zs' are fractions of the box, but the block has no ITEM: BOX BOUNDS");
}

TEST(DumpReader, DuplicateColumnNamesAreAnError) {
  expect_input_error("two_x.dump",
                     header + "ITEM: ATOMS id x y z x vx vy vz radius mass\n1 0 0 0 5 0 0 0 1 1\n",
                     ":5: 'ITEM: ATOMS' names the column 'x' twice (columns 2 and 5)");
  expect_input_error("two_mass.dump",
                     header + "ITEM: ATOMS id x y z vx vy vz radius mass MASS\n1 0 0 0 0 0 0 1 1 2\n",
                     ":5: 'ITEM: ATOMS' names the column 'MASS' twice (columns 9 and 10)");
}

TEST(DumpReader, UnknownFormatIsAnError) {
  expect_input_error("notes.txt", "hello\n", "unknown format");
  EXPECT_THROW(read_frames({dir() / "absent.dump"}, {}), InputError);
  EXPECT_THROW(parse_dump_format("xyz"), InputError);
  EXPECT_EQ(parse_dump_format("lammps"), DumpFormat::lammps);
}

// Every contact dump's block of a frame's step is attached. A second file had been read only after
// the first one ended, so a wall dump beside a pair dump was dropped with exit 0.
TEST(PairDumpReader, TheBlocksOfAStepFromEveryFileAddUp) {
  const auto atoms =
      write_file("two_files_atoms.dump",
                 "ITEM: TIMESTEP\n10\nITEM: NUMBER OF ATOMS\n2\nITEM: ATOMS id x y z vx vy vz radius mass\n"
                 "1 0 0 0 0 0 0 1e-3 1e-6\n2 0.002 0 0 0 0 0 1e-3 1e-6\n"
                 "ITEM: TIMESTEP\n20\nITEM: NUMBER OF ATOMS\n2\nITEM: ATOMS id x y z vx vy vz radius mass\n"
                 "1 0 0 0 0 0 0 1e-3 1e-6\n2 0.002 0 0 0 0 0 1e-3 1e-6\n");
  const std::string entries = "ITEM: NUMBER OF ENTRIES\n1\nITEM: ENTRIES ";
  const auto pairs =
      write_file("two_files.pairs",
                 "ITEM: TIMESTEP\n10\n" + entries + "id1 id2 fx fy fz fcx fcy fcz\n1 2 -3 0 0 -1 0 0\n" +
                     "ITEM: TIMESTEP\n20\n" + entries + "id1 id2 fx fy fz fcx fcy fcz\n1 2 -4 0 0 -2 0 0\n");
  const auto walls =
      write_file("two_files.walls", "ITEM: TIMESTEP\n10\n" + entries +
                                        "id1 id2 fx fy fz cpx cpy cpz\n2 -1000 0 5 0 0.002 -0.001 0\n");
  ReadOptions o;
  o.contact_dumps = {pairs, walls};
  const auto frames = read_frames({atoms}, o);
  ASSERT_EQ(frames.size(), 2u);
  const FrameContacts& c = frames[0].contacts;
  ASSERT_EQ(c.size(), 2u);
  EXPECT_EQ(c.pairs[0], (std::array<std::int64_t, 2>{1, 2}));
  EXPECT_EQ(c.pairs[1], (std::array<std::int64_t, 2>{2, -1000}));
  EXPECT_EQ(c.branch[1], Vec3(0, 0.001, 0));  // from the contact point
  ASSERT_EQ(c.force_capillary.size(), 2u);
  EXPECT_EQ(c.force_capillary[0], Vec3(-1, 0, 0));
  EXPECT_EQ(c.force_capillary[1], Vec3::Zero());  // the wall dump has none
  ASSERT_EQ(frames[1].contacts.size(), 1u);       // the wall dump has no block of step 20
  EXPECT_EQ(frames[1].contacts.force_normal[0], Vec3(-4, 0, 0));
  // A dump split in time over two files gives each frame the block of its step.
  const auto early =
      write_file("early.pairs", "ITEM: TIMESTEP\n10\n" + entries + "id1 id2 fx fy fz\n1 2 -3 0 0\n");
  const auto late =
      write_file("late.pairs", "ITEM: TIMESTEP\n20\n" + entries + "id1 id2 fx fy fz\n1 2 -4 0 0\n");
  o.contact_dumps = {early, late};
  const auto split = read_frames({atoms}, o);
  ASSERT_EQ(split.size(), 2u);
  ASSERT_EQ(split[0].contacts.size(), 1u);
  ASSERT_EQ(split[1].contacts.size(), 1u);
  EXPECT_EQ(split[1].contacts.force_normal[0], Vec3(-4, 0, 0));
}

TEST(PairDumpReader, ErrorsNameFileLineAndColumns) {
  const std::string atoms = header + "ITEM: ATOMS id x y z vx vy vz radius mass\n1 0 0 0 0 0 0 1 1\n";
  auto contacts_error = [&](const std::string& name, const std::string& pair_text,
                            const std::string& needle) {
    ReadOptions o = with_step(1.0);
    o.contact_dumps = {write_file(name, pair_text)};
    try {
      read_frames({write_file(name + ".atoms", atoms)}, o);
      ADD_FAILURE() << "no error for " << name;
    } catch (const InputError& e) {
      EXPECT_THAT(e.what(), HasSubstr(name)) << e.what();
      EXPECT_THAT(e.what(), HasSubstr(needle)) << e.what();
    }
  };
  const std::string pair_header = "ITEM: TIMESTEP\n0\nITEM: NUMBER OF ENTRIES\n1\n";
  contacts_error("unnamed.pairs", pair_header + "ITEM: ENTRIES c_pl[1] c_pl[2] c_pl[3]\n1 2 3\n", "colname");
  contacts_error("noforce.pairs", pair_header + "ITEM: ENTRIES id1 id2\n1 2\n",
                 ":5: ITEM: ENTRIES has no force columns");
  contacts_error("halfforce.pairs", pair_header + "ITEM: ENTRIES id1 id2 fx fy\n1 2 0 0\n", "no column 'fz'");
  contacts_error("wall.pairs", pair_header + "ITEM: ENTRIES id1 id2 fx fy fz\n1 -1 0 0 1\n",
                 ":6: partner id -1");
  contacts_error("count_huge.pairs",
                 "ITEM: TIMESTEP\n0\nITEM: NUMBER OF ENTRIES\n99999999999\nITEM: ENTRIES id1 id2 fx fy fz\n"
                 "1 2 0 0 1\n",
                 ":6: the file ends: the block has 1 of the 99999999999 rows");
  contacts_error("nan_fx.pairs", pair_header + "ITEM: ENTRIES id1 id2 fx fy fz bx by bz\n1 2 nan 0 1 0 0 1\n",
                 ":6: column 'fx': expected a finite number, found nan");
  contacts_error("inf_fz.pairs", pair_header + "ITEM: ENTRIES id1 id2 fx fy fz bx by bz\n1 2 0 0 inf 0 0 1\n",
                 ":6: column 'fz': expected a finite number, found inf");
  contacts_error(
      "inf_ft.pairs",
      pair_header + "ITEM: ENTRIES id1 id2 fnx fny fnz ftx fty ftz bx by bz\n1 2 0 0 1 0 -inf 0 0 0 1\n",
      ":6: column 'fty': expected a finite number, found -inf");
  contacts_error("nan_bz.pairs", pair_header + "ITEM: ENTRIES id1 id2 fx fy fz bx by bz\n1 2 0 0 1 0 0 nan\n",
                 ":6: column 'bz'");
  contacts_error("nan_id2.pairs", pair_header + "ITEM: ENTRIES id1 id2 fx fy fz\n1 nan 0 0 1\n",
                 ":6: column 'id2'");
  contacts_error("two_fx.pairs",
                 pair_header + "ITEM: ENTRIES id1 id2 fx fy fz fx bx by bz\n1 2 0 0 1 3 0 0 1\n",
                 ":5: 'ITEM: ENTRIES' names the column 'fx' twice (columns 3 and 6)");
  contacts_error("otherstep.pairs",
                 "ITEM: TIMESTEP\n5\nITEM: NUMBER OF ENTRIES\n0\nITEM: ENTRIES id1 id2 fx fy fz\n",
                 "no entries for TIMESTEP 0");
  // Ids are whole numbers: 1.5 had been truncated to particle 1, 1e300 cast to an undefined integer.
  contacts_error("half_id1.pairs",
                 pair_header + "ITEM: ENTRIES id1 id2 fx fy fz bx by bz\n1.5 2 0 0 1 0 0 1\n",
                 ":6: column 'id1': not an integer");
  contacts_error("huge_id2.pairs",
                 pair_header + "ITEM: ENTRIES id1 id2 fx fy fz bx by bz\n1 1e300 0 0 1 0 0 1\n",
                 ":6: column 'id2': expected an integer of magnitude at most 2^53");
  contacts_error("half_id2_no_branch.pairs", pair_header + "ITEM: ENTRIES id1 id2 fx fy fz\n1 2.5 0 0 1\n",
                 ":6: column 'id2': not an integer");
  contacts_error("half_mesh.pairs",
                 pair_header + "ITEM: ENTRIES id1 mesh_id fx fy fz cpx cpy cpz\n1 0.5 0 0 1 0 0 0\n",
                 ":6: column 'mesh_id': not an integer");
}

TEST(DumpReader, IdsMustBeWholeNumbersWithinTwoToThe53) {
  expect_input_error("half_id.dump",
                     header + "ITEM: ATOMS id x y z vx vy vz radius mass\n1.5 0 0 0 0 0 0 1 1\n",
                     ":6: column 'id': not an integer");
  expect_input_error("huge_id.dump",
                     header + "ITEM: ATOMS id x y z vx vy vz radius mass\n1e17 0 0 0 0 0 0 1 1\n",
                     ":6: column 'id': expected an integer of magnitude at most 2^53");
}

}  // namespace
}  // namespace grainbridge::coarse_grain
