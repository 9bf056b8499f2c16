// Drum walls, neighbour list and thread-count independence.
#include <gtest/gtest.h>
#include <omp.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdlib>
#include <numbers>

#include "dem/contact/contact_lanes.hpp"
#include "dem/neighbour/sort_key.hpp"
#include "dem_test_support.hpp"

namespace grainbridge::dem {
namespace {

using namespace testing;

// A small drum of soft beads: long steps, a few hundred particles.
Scene small_drum(std::int64_t count, double rpm = 30.0) {
  return soft_drum_scene({0.025, 0.008, 6, 0.02, rpm, count, 7});
}

// Runs long enough for the packing to land (contacts with the mantle, lifters and neighbours).
std::vector<Vec3> positions_after(const Scene& s, std::int64_t steps, int threads) {
  omp_set_num_threads(threads);
  Simulation sim = make(s);
  sim.advance(steps);
  EXPECT_FALSE(sim.instability()) << sim.instability()->reason;
  EXPECT_GT(sim.frame().contacts.size(), s.packing->count / 20);
  omp_set_num_threads(omp_get_num_procs());
  return sim.particles().position;
}

// The small drum landing fast, so that few steps hold many contacts (thread start-up dominates
// on a loaded machine).
Scene landing_drum() {
  Scene s = small_drum(800);
  s.gravity *= 5.0;
  s.max_overlap_ratio = 0.2;
  s.time.settle = 0.005;
  return s;
}

// The landing drum after `steps` on `threads` threads, bit for bit as on one.
void expect_one_thread_states(std::int64_t steps, int threads) {
  const Scene s = landing_drum();
  const auto one = positions_after(s, steps, 1);
  const auto other = positions_after(s, steps, threads);
  ASSERT_EQ(one.size(), 800u);
  for (std::size_t i = 0; i < one.size(); ++i) ASSERT_EQ(one[i], other[i]) << "particle " << i;
}

TEST(Drum, OneAndTwoThreadsGiveBitwiseIdenticalStates) { expect_one_thread_states(700, 2); }

// Three threads on this two-core machine run unevenly, so the row partition is measured and cut
// again during the run (every RowPartition::steps_per_measurement steps): which thread computes
// a row must not change a bit.
TEST(Drum, ThreeThreadsAndTheirRecutRowsGiveTheOneThreadStates) { expect_one_thread_states(1000, 3); }

// The dry drum through the AVX pair kernel and through the scalar one: the same bits in every
// particle's state and in the losses it booked, on two threads with their recut rows.
TEST(Drum, PackedPairsGiveTheScalarKernelsStates) {
  if (!pack_kernel_available()) GTEST_SKIP() << "this processor has no AVX; runs take the scalar kernel";
  const Scene s = landing_drum();
  omp_set_num_threads(2);
  Simulation packed = make(s);
  Simulation scalar(s, scene_particles(s), SimulationOptions{.packed_pairs = false});
  packed.advance(3000);
  scalar.advance(3000);
  omp_set_num_threads(omp_get_num_procs());
  ASSERT_FALSE(packed.instability());
  EXPECT_GT(packed.frame().contacts.size(), 1000u) << "the drum should have landed";
  const ParticleStore &a = packed.particles(), &b = scalar.particles();
  ASSERT_EQ(a.size(), 800u);
  for (std::size_t i = 0; i < a.size(); ++i) {
    ASSERT_EQ(a.position[i], b.position[i]) << "particle " << i;
    ASSERT_EQ(a.velocity[i], b.velocity[i]) << "particle " << i;
    ASSERT_EQ(a.angular_velocity[i], b.angular_velocity[i]) << "particle " << i;
    ASSERT_EQ(packed.losses()[i].total(), scalar.losses()[i].total()) << "particle " << i;
  }
}

// GRAINBRIDGE_SCALAR_KERNEL=1 turns the lanes off, for a user who wants to compare both kernels.
TEST(Drum, TheScalarKernelCanBeAskedForFromTheEnvironment) {
  if (!pack_kernel_available()) GTEST_SKIP() << "this processor has no AVX; runs take the scalar kernel";
  const Scene s = landing_drum();
  ::setenv("GRAINBRIDGE_SCALAR_KERNEL", "1", 1);
  const bool asked = make(s).packed_pairs();
  ::unsetenv("GRAINBRIDGE_SCALAR_KERNEL");
  EXPECT_FALSE(asked);
  EXPECT_TRUE(make(s).packed_pairs());
}

// The same for the wet drum below: bridges born, pulling and breaking in the lanes.
// The wet drum (viscosity in Pa s, 0: no lubrication) packed against scalar: positions, velocities,
// spins and every loss, after 3,000 steps on two threads. With dry walls (no wall bridges) the
// wall contacts take the wall lanes too, while the scalar run computes them with the wet law.
void expect_packed_wet_drum_as_scalar(double viscosity, bool wall_bridges = true) {
  if (!pack_kernel_available()) GTEST_SKIP() << "this processor has no AVX; runs take the scalar kernel";
  Scene s = landing_drum();
  LiquidSettings wet;
  wet.properties.surface_tension = 0.073;
  wet.properties.viscosity = viscosity;
  s.liquid = wet;
  s.drum->walls.wall_bridges = wall_bridges;
  s.drum->walls.end_plate_bridges = false;
  omp_set_num_threads(2);
  Simulation packed = make(s);
  Simulation scalar(s, scene_particles(s), SimulationOptions{.packed_pairs = false});
  ASSERT_TRUE(packed.packed_pairs());
  ASSERT_FALSE(scalar.packed_pairs());
  ASSERT_EQ(packed.packed_walls(), !wall_bridges);
  ASSERT_FALSE(scalar.packed_walls());
  packed.advance(3000);
  scalar.advance(3000);
  omp_set_num_threads(omp_get_num_procs());
  ASSERT_FALSE(packed.instability());
  const FrameContacts contacts = packed.frame().contacts;
  std::size_t pulling = 0, on_walls = 0;
  for (const auto& f : contacts.force_capillary) pulling += f.squaredNorm() > 0.0;
  for (const auto& pair : contacts.pairs) on_walls += wall_id::is_wall(pair[1]);
  EXPECT_GT(pulling, 500u) << "the wet drum should hold many bridges";
  EXPECT_GT(on_walls, 50u) << "the packing should lie on the mantle and lifters";
  const ParticleStore &a = packed.particles(), &b = scalar.particles();
  for (std::size_t i = 0; i < a.size(); ++i) {
    ASSERT_EQ(a.position[i], b.position[i]) << "particle " << i;
    ASSERT_EQ(a.velocity[i], b.velocity[i]) << "particle " << i;
    ASSERT_EQ(a.angular_velocity[i], b.angular_velocity[i]) << "particle " << i;
    ASSERT_EQ(packed.losses()[i].total(), scalar.losses()[i].total()) << "particle " << i;
    ASSERT_EQ(packed.losses()[i].bridge_formation, scalar.losses()[i].bridge_formation) << "particle " << i;
    ASSERT_EQ(packed.losses()[i].lubrication, scalar.losses()[i].lubrication) << "particle " << i;
  }
  if (viscosity > 0.0) {
    double lubrication = 0.0;
    for (const ContactLosses& l : packed.losses()) lubrication += l.lubrication;
    EXPECT_GT(lubrication, 0.0) << "the lubrication should dissipate";
  }
}

TEST(Drum, PackedWetPairsGiveTheScalarKernelsStates) { expect_packed_wet_drum_as_scalar(0.0); }
TEST(Drum, PackedLubricatedPairsGiveTheScalarKernelsStates) { expect_packed_wet_drum_as_scalar(1e-3); }
TEST(Drum, PackedWetPairsAndDryWallsGiveTheScalarKernelsStates) {
  expect_packed_wet_drum_as_scalar(1e-3, false);
}

// The small drum landing fast and wet, with bridges to the walls.
std::size_t index_of(const ParticleStore& p, std::int64_t id) {
  return static_cast<std::size_t>(std::find(p.id.begin(), p.id.end(), id) - p.id.begin());
}

Scene wet_drum(bool sorted = false) {
  Scene s = landing_drum();
  LiquidSettings wet;
  wet.properties.surface_tension = 0.073;
  s.liquid = wet;
  s.drum->walls.wall_bridges = true;
  s.spatial_sort = sorted;
  return s;
}

// Bridges form as the packing lands and break as the drum turns it over; their births, ruptures
// and the wall bridges must not depend on which thread handled the pair.
TEST(Drum, OneAndTwoThreadsGiveBitwiseIdenticalWetStates) {
  const Scene s = wet_drum();
  const auto one = positions_after(s, 700, 1);
  omp_set_num_threads(2);
  Simulation two = make(s);
  two.advance(700);
  omp_set_num_threads(omp_get_num_procs());
  const auto frame = two.frame();
  std::size_t pulling = 0;
  for (const auto& f : frame.contacts.force_capillary) pulling += f.squaredNorm() > 0.0;
  EXPECT_GT(pulling, 100u) << "the wet drum should hold many bridges";
  ASSERT_EQ(one.size(), 800u);
  for (std::size_t i = 0; i < one.size(); ++i)
    ASSERT_EQ(one[i], two.particles().position[i]) << "particle " << i;
}

// The order is a function of the positions and ids: the same on one and two threads.
TEST(SpatialSort, OneAndTwoThreadsGiveBitwiseIdenticalWetStates) {
  const Scene s = wet_drum(true);
  const auto one = positions_after(s, 700, 1);
  const auto two = positions_after(s, 700, 2);
  ASSERT_EQ(one.size(), 800u);
  for (std::size_t i = 0; i < one.size(); ++i) ASSERT_EQ(one[i], two[i]) << "particle " << i;
}

// The pairs a list holds across row `middle` (owner before it, partner from it on): on two threads,
// the pairs whose data both threads touch.
std::size_t pairs_across(const NeighbourList& list, std::size_t middle) {
  std::size_t across = 0;
  for (std::size_t i = 0; i < middle; ++i)
    for (std::size_t k = list.begin(i); k < list.end(i); ++k) across += list.partner(k) >= middle;
  return across;
}

// A sort lays the rows out slab after slab across the longest extent of the bed (x, across the
// drum): keys ascend with the rows (SlabOrder's key of the positions the list was built from), and
// the rows split in two halves share far fewer pairs than the generator's numbering, layer by
// layer, gives the same bed.
TEST(SpatialSort, RowsRunInSlabsAcrossTheLongestExtent) {
  Scene sorted = wet_drum(true), plain = sorted;
  plain.spatial_sort = false;
  Simulation a = make(sorted), b = make(plain);
  a.advance(1000);
  b.advance(1000);
  ASSERT_GT(a.sorts(), 10);
  const ParticleStore& p = a.particles();
  const std::vector<Vec3>& x = a.neighbours().build_positions();
  Bounds box;
  for (const Vec3& xi : x) box.add(xi);
  const SlabOrder slabs = SlabOrder::of(box, a.sort_cell());
  ASSERT_EQ(slabs.axis[0], 0) << "the bed is widest across the drum";
  for (std::size_t i = 0; i + 1 < p.size(); ++i) {
    const std::uint64_t ka = slabs.key(x[i]), kb = slabs.key(x[i + 1]);
    ASSERT_TRUE(ka < kb || (ka == kb && p.id[i] < p.id[i + 1])) << "rows " << i << " and " << i + 1;
  }
  const std::size_t half = p.size() / 2;
  const std::size_t across_sorted = pairs_across(a.neighbours(), half);
  const std::size_t across_plain = pairs_across(b.neighbours(), half);
  // 55 against 78 on this small bed (the soft cross-code drum's: 158 against 416)
  EXPECT_LT(4 * across_sorted, 3 * across_plain) << across_sorted << " pairs across against " << across_plain;
}

// The key's axes by extent (ties by axis), its fields clamped and non-finite values set to 0.
TEST(SpatialSort, SlabKeysOrderAxesByExtentAndStayInTheirFields) {
  Bounds box;
  box.add(Vec3(0.0, 0.0, 0.0)), box.add(Vec3(1.0, 3.0, 2.0));
  EXPECT_EQ(SlabOrder::of(box, 0.1).axis, (std::array<int, 3>{1, 2, 0}));
  Bounds tied;
  tied.add(Vec3(0.0, 0.0, 0.0)), tied.add(Vec3(2.0, 2.0, 1.0));
  EXPECT_EQ(SlabOrder::of(tied, 0.1).axis, (std::array<int, 3>{0, 1, 2}));
  Bounds with_nan = box;
  with_nan.add(Vec3(std::nan(""), 0.5, 0.5));  // left out of the box
  EXPECT_EQ(with_nan.lo, box.lo);
  EXPECT_EQ(with_nan.hi, box.hi);
  const SlabOrder o = SlabOrder::of(box, 0.1);  // y slowest, then z, then x
  EXPECT_EQ(o.key(Vec3(0.25, 0.55, 0.05)), (5ull << 42) | (0ull << 21) | 2ull);
  const std::uint64_t far = o.key(Vec3(0.0, 1e12, 0.0));
  EXPECT_EQ(far >> 42, 2000000ull) << "clamped in its own field";
  EXPECT_EQ(far & ((1ull << 42) - 1), 0ull);
  EXPECT_EQ(o.key(Vec3(std::nan(""), 0.0, 0.0)), 0ull);
  EXPECT_EQ(o.key(Vec3(0.0, -5.0, 0.0)), 0ull) << "below the corner: index 0";
}

// Renumbering changes only the order of the sums: the sorted run follows the unsorted one to
// round-off, particle by particle (by id), while its springs and bridges change hands between
// list rows. A history lost or seen from the wrong side at a renumbering shows at once.
TEST(SpatialSort, ARenumberedRunFollowsTheUnsortedOneToRoundOff) {
  Scene sorted = wet_drum(true);
  Scene plain = sorted;
  plain.spatial_sort = false;
  Simulation a = make(sorted), b = make(plain);
  a.advance(1000);  // round-off differences grow by e every ~40 steps once the beads collide
  b.advance(1000);
  ASSERT_FALSE(a.instability());
  ASSERT_FALSE(b.instability());
  EXPECT_GT(a.sorts(), 10);
  std::size_t moved = 0;
  for (std::size_t i = 0; i < a.particles().size(); ++i)
    moved += a.particles().id[i] != static_cast<std::int64_t>(i);
  EXPECT_GT(moved, 400u) << "the sort should renumber most particles";
  const Frame frame = a.frame();  // frames stay in id order, whatever the memory order
  EXPECT_TRUE(std::is_sorted(frame.id.begin(), frame.id.end()));
  EXPECT_EQ(frame.position.at(5), a.particles().position[index_of(a.particles(), 5)]);
  std::vector<std::size_t> index(a.particles().size());
  for (std::size_t i = 0; i < index.size(); ++i) index[static_cast<std::size_t>(a.particles().id[i])] = i;
  double worst = 0.0, scale = 0.0;
  for (std::size_t i = 0; i < index.size(); ++i) {
    const Vec3& va = a.particles().velocity[index[i]];
    const Vec3& vb = b.particles().velocity[i];
    worst = std::max(worst, (va - vb).norm());
    scale = std::max(scale, vb.norm());
  }
  EXPECT_LT(worst, 1e-9 * scale) << "largest velocity difference " << worst << " m/s of " << scale;
  EXPECT_NEAR(a.energy().bridge, b.energy().bridge, 1e-9 * std::abs(b.energy().bridge));
  EXPECT_LT(b.energy().bridge, 0.0);
}

TEST(NeighbourList, ForcesDoNotDependOnSkinOrBinSizeN2) {
  Scene a = small_drum(300);
  Scene b = a;
  a.skin = 0.1 * 2e-3;
  b.skin = 0.25 * 2e-3;
  b.bin_size = 3.3e-3;
  const auto pa = positions_after(a, 1500, 1);
  const auto pb = positions_after(b, 1500, 1);
  for (std::size_t i = 0; i < pa.size(); ++i) ASSERT_EQ(pa[i], pb[i]) << "particle " << i;
}

// Two beads 10 um apart with scant liquid: the films meet (14 um) but a bridge ruptures beyond
// 7.5 um. It had formed from beyond its rupture distance when the list (cut off at the rupture
// distance + skin) held the pair, and not with a skin of 1 um: the result depended on the skin.
TEST(NeighbourList, ABridgeTooShortForItsBirthGapFormsForNoSkin) {
  Scene s = bare_scene(material(1e7, 0.25, 2460, 0.9, 0.5), 1e-6);
  s.particles.push_back(sphere(Vec3(-1.005e-3, 0, 0), Vec3::Zero(), 1e-3));
  s.particles.push_back(sphere(Vec3(1.005e-3, 0, 0), Vec3::Zero(), 1e-3));
  LiquidSettings liquid;
  liquid.properties.surface_tension = 1.0;
  liquid.properties.volume_fraction = 1e-6;
  s.liquid = liquid;
  Scene tight = s;
  tight.skin = 1e-6;
  s.skin = 2e-4;
  const auto after = [](const Scene& scene) {
    Simulation sim = make(scene);
    sim.advance(2000);
    EXPECT_EQ(sim.frame().contacts.size(), 0u);  // no bridge, no contact
    return sim.particles().position;
  };
  const auto wide_list = after(s);
  const auto tight_list = after(tight);
  EXPECT_EQ(wide_list[0], tight_list[0]);
  EXPECT_EQ(wide_list[1], tight_list[1]);
  EXPECT_EQ(wide_list[1].x() - wide_list[0].x(), 2.0 * 1.005e-3);  // nothing pulled them together
}

// The list against every pair counted by hand: row i holds, in ascending order, each j > i closer
// than r_i + r_j + reach + skin, except the pairs of two ghosts; whatever the cell size and the
// thread count.
TEST(NeighbourList, ListsExactlyThePairsWithinTheCutOff) {
  ParticleStore p;
  std::srand(7);
  const auto uniform = [] { return static_cast<double>(std::rand()) / RAND_MAX; };
  for (int n = 0; n < 1500; ++n) {
    const Vec3 x(0.03 * uniform(), 0.02 * uniform(), 0.01 * uniform());
    p.add(n, x, Vec3::Zero(), Vec3::Zero(), 1e-3 * (0.95 + 0.1 * uniform()), 2460.0, false);
  }
  p.owned = p.size();
  p.ghost.assign(p.size(), 0);
  for (std::size_t i = 0; i < p.size(); i += 3) p.ghost[i] = 1;
  const NeighbourSettings base{2e-4, 1.5e-4, 0.0};
  std::vector<std::vector<std::uint32_t>> expected(p.size());
  std::size_t listed = 0;
  for (std::size_t i = 0; i < p.size(); ++i)
    for (std::size_t j = i + 1; j < p.size(); ++j) {
      const double cut = p.radius[i] + p.radius[j] + base.reach + base.skin;
      if ((p.position[i] - p.position[j]).squaredNorm() < cut * cut && !(p.is_ghost(i) && p.is_ghost(j)))
        expected[i].push_back(static_cast<std::uint32_t>(j)), ++listed;
    }
  ASSERT_GT(listed, p.size());  // a cloud dense enough that most particles have partners
  const int threads = omp_get_max_threads();
  for (const double bin : {0.0, 1.3e-3, 5e-3})
    for (const int team : {1, 2}) {
      omp_set_num_threads(team);
      NeighbourSettings s = base;
      s.bin_size = bin;
      NeighbourList list;
      list.build(p, s);
      for (std::size_t i = 0; i < p.size(); ++i) {
        std::vector<std::uint32_t> row;
        for (std::size_t k = list.begin(i); k < list.end(i); ++k) row.push_back(list.partner(k));
        ASSERT_EQ(row, expected[i]) << "row " << i << ", bin " << bin << " m, " << team << " threads";
      }
    }
  omp_set_num_threads(threads);
}

TEST(NeighbourList, RebuildsOnTheFirstStepBeyondHalfTheSkinN1) {
  Scene s = bare_scene(material(6e10, 0.25, 2460, 0.9), 1e-7);
  s.skin = 1e-4;
  s.particles.push_back(sphere(Vec3::Zero(), Vec3(123.0, 0, 0), 1e-3));
  s.particles.push_back(sphere(Vec3(0, 0.5, 0), Vec3::Zero(), 1e-3));
  Simulation sim = make(s);
  int rebuilds = 0;
  for (int n = 0; n < 20000; ++n) {
    const Vec3 built = sim.neighbours().build_positions()[0];
    const std::int64_t before = sim.neighbours().builds();
    sim.step();
    const bool beyond = (sim.particles().position[0] - built).squaredNorm() > 0.25 * 1e-4 * 1e-4;
    ASSERT_EQ(sim.neighbours().builds() - before, beyond ? 1 : 0) << "step " << n;
    rebuilds += beyond;
  }
  EXPECT_GT(rebuilds, 10);
}

TEST(NeighbourList, CutOffCoversTheRuptureDistanceN3) {
  Scene s = bare_scene(material(6e10, 0.25, 2460, 0.9), 1e-8);
  LiquidSettings wet;
  wet.properties.surface_tension = 0.073;
  s.liquid = wet;
  s.skin = 1e-9;
  const double r = 1.05e-3;
  const double gap = 0.99 * max_rupture_distance(r, wet.properties);
  s.particles.push_back(sphere(Vec3::Zero(), Vec3::Zero(), r));
  s.particles.push_back(sphere(Vec3(2 * r + gap, 0, 0), Vec3::Zero(), r));
  Simulation sim = make(s);
  EXPECT_NE(sim.neighbours().find(0, 1), NeighbourList::npos);
}

TEST(NeighbourList, HistorySurvivesRebuildsKeyedByPartnerId) {
  Scene s = small_drum(300, 0.0);
  Simulation sim = make(s);
  sim.advance(1500);
  NeighbourList& list = sim.neighbours();
  std::vector<std::pair<std::size_t, Vec3>> springs;
  for (std::size_t i = 0; i < sim.particles().size(); ++i)
    for (std::size_t k = list.begin(i); k < list.end(i); ++k)
      if (list.history(k).tangential.norm() > 0.0)
        springs.emplace_back(i * 100000 + list.partner(k), list.history(k).tangential);
  ASSERT_GT(springs.size(), 10u);
  list.build(sim.particles(), sim.neighbour_settings());
  for (const auto& [key, xi] : springs) {
    const std::size_t k = list.find(key / 100000, key % 100000);
    ASSERT_NE(k, NeighbourList::npos);
    EXPECT_EQ(list.history(k).tangential, xi);
  }
}

TEST(Drum, GeneratedPackingHasNoOverlapAndLiesInside) {
  Scene s = small_drum(800);
  const ParticleStore p = scene_particles(s);
  ASSERT_EQ(p.size(), 800u);
  const Walls walls(s.drum->walls, {});
  for (std::size_t i = 0; i < p.size(); ++i) {
    EXPECT_LE(p.radius[i], 1.05e-3 + 1e-15);
    EXPECT_GE(p.radius[i], 0.95e-3 - 1e-15);
    EXPECT_FALSE(walls.outside(p.position[i], WallState{}));
    walls.near(p.position[i], p.radius[i], 0.0, WallState{},
               [&](const WallTouch&) { ADD_FAILURE() << "wall overlap " << i; });
    for (std::size_t j = i + 1; j < p.size(); ++j)
      ASSERT_GT((p.position[i] - p.position[j]).norm(), p.radius[i] + p.radius[j]) << i << " " << j;
  }
  const ParticleStore again = scene_particles(s);
  EXPECT_EQ(again.position, p.position);  // the seed fixes the packing
}

TEST(Drum, SphereOnRotatingMantlePicksUpTheWallSpeed) {
  const double R = 0.05, r = 1e-3, rpm = 10.0;
  Scene s = bare_scene(material(1e7, 0.25, 2460, 0.9, 0.5), 0.0);
  s.time.step.reset();
  s.time.rayleigh_fraction = 0.2;
  s.gravity = Vec3(0, -9.81, 0);
  DrumSettings d;
  d.walls.radius = R;
  d.walls.depth = 0.01;
  d.speed_rpm = rpm;
  s.drum = d;
  s.particles.push_back(sphere(Vec3(0, -(R - r), 0.005), Vec3::Zero(), r));
  Simulation sim = make(s);
  sim.advance(static_cast<std::int64_t>(0.05 / sim.time_step()));
  ASSERT_FALSE(sim.instability());
  const auto& p = sim.particles();
  const Vec3 x = p.position[0];
  const Vec3 outward(x.x(), x.y(), 0.0);
  const Vec3 n = -outward.normalized();  // wall -> particle
  const Vec3 point = R * outward.normalized() + Vec3(0, 0, x.z());
  const Vec3 contact_velocity = p.velocity[0] + p.angular_velocity[0].cross(-r * n);
  const double omega = rpm * 2 * std::numbers::pi / 60;
  const Vec3 wall_velocity(-omega * point.y(), omega * point.x(), 0.0);
  EXPECT_GT(wall_velocity.norm(), 0.05);
  EXPECT_LT((contact_velocity - wall_velocity).norm(), 1e-3 * wall_velocity.norm());
  EXPECT_GT(x.x(), 0.0);  // carried up on the rising (+x) side of an anticlockwise drum
}

TEST(Drum, LiftersRotateWithTheDrum) {
  DrumWalls d;
  d.radius = 0.05;
  d.depth = 0.01;
  d.lifters = 4;
  d.lifter_diameter = 2e-3;
  const Walls walls(d, {});
  auto lifter_touches = [&](const Vec3& x, double angle) {
    int hits = 0;
    walls.near(x, 1e-3, 0.0, WallState{angle, 0.0, 0.0},
               [&](const WallTouch& t) { hits += t.frame_id == wall_id::lifter; });
    return hits;
  };
  // A sphere resting on the first lifter (at the bottom) in the drum's frame, carried round.
  for (double angle : {0.0, 0.3, 1.0, 2.5}) {
    const double phi = -0.5 * std::numbers::pi + angle;
    const Vec3 beside(0.049 * std::cos(phi) - 1.5e-3 * std::sin(phi),
                      0.049 * std::sin(phi) + 1.5e-3 * std::cos(phi), 0.005);
    EXPECT_EQ(lifter_touches(beside, angle), 1) << angle;
    EXPECT_EQ(lifter_touches(beside, angle + 0.2), 0) << angle;
  }
  // and the simulation advances the angle at omega after settling
  Scene s = small_drum(10, 60.0);
  Simulation sim = make(s);
  sim.advance(static_cast<std::int64_t>(0.1 / sim.time_step()));
  EXPECT_NEAR(sim.clock().drum_angle, 2 * std::numbers::pi * (sim.time() - s.time.settle),
              2 * std::numbers::pi * sim.time_step());
}

TEST(Drum, WetKernelWithoutSurfaceTensionOrViscosityGivesTheDryTrajectory) {
  Scene dry = small_drum(300);
  Scene wet = dry;
  LiquidSettings liquid;
  liquid.properties.surface_tension = 0.0;
  liquid.properties.viscosity = 0.0;
  wet.liquid = liquid;
  Simulation a = make(dry);
  Simulation b(wet, scene_particles(wet), SimulationOptions{true});
  a.advance(1500);
  b.advance(1500);
  ASSERT_TRUE(b.effects()[5].on);
  for (std::size_t i = 0; i < a.particles().size(); ++i) {
    EXPECT_NEAR((a.particles().position[i] - b.particles().position[i]).norm(), 0.0, 1e-15) << i;
    EXPECT_NEAR((a.particles().velocity[i] - b.particles().velocity[i]).norm(), 0.0, 1e-12) << i;
  }
}

}  // namespace
}  // namespace grainbridge::dem
