// checkpoint.h5: a restart continues bit for bit.
#include "dem/io/checkpoint.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>

#include "common/error.hpp"
#include "common/hdf5.hpp"
#include "dem_test_support.hpp"

namespace grainbridge::dem {
namespace {

using namespace testing;

Scene rotating_drum() { return soft_drum_scene({0.02, 0.006, 4, 0.01, 40.0, 250, 3}); }

std::filesystem::path temp_file(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() / ("grainbridge_dem_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  return dir / name;
}

// Runs the scene straight through n steps and, separately, to n / 2, through a checkpoint file
// and on to n; the two end states must be bitwise equal.
void expect_restart_continues_bit_for_bit(const Scene& s, std::int64_t n, const std::string& file) {
  Simulation straight = make(s);
  straight.advance(n);
  ASSERT_FALSE(straight.instability());
  ASSERT_GT(straight.frame().contacts.size(), 50u);

  Simulation first = make(s);
  first.advance(n / 2);
  const auto path = temp_file(file);
  write_checkpoint(path, first);
  Simulation second = read_checkpoint(path, s);
  EXPECT_EQ(second.steps(), n / 2);
  second.advance(n - n / 2);

  const ParticleStore& a = straight.particles();
  const ParticleStore& b = second.particles();
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    ASSERT_EQ(a.position[i], b.position[i]) << i;
    ASSERT_EQ(a.velocity[i], b.velocity[i]) << i;
    ASSERT_EQ(a.angular_velocity[i], b.angular_velocity[i]) << i;
  }
  EXPECT_EQ(straight.clock().drum_angle, second.clock().drum_angle);
  EXPECT_EQ(straight.energy().dissipated, second.energy().dissipated);
  EXPECT_GT(straight.energy().losses.total(), 0.0);
  EXPECT_EQ(straight.energy().losses.total(), second.energy().losses.total());  // the losses travel too
  EXPECT_EQ(straight.energy().residual, second.energy().residual);
}

TEST(Checkpoint, RestartContinuesBitForBit) {
  expect_restart_continues_bit_for_bit(rotating_drum(), 2400, "checkpoint.h5");
}

// The bridges' constants and their birth/rupture state travel through the checkpoint too.
TEST(Checkpoint, AWetRestartContinuesBitForBit) {
  Scene s = rotating_drum();
  LiquidSettings wet;
  wet.properties.surface_tension = 0.073;
  s.liquid = wet;
  s.drum->walls.wall_bridges = true;
  expect_restart_continues_bit_for_bit(s, 2400, "wet_checkpoint.h5");
}

// With [neighbour] sort the particles are renumbered at rebuilds; the checkpoint keeps their order.
TEST(Checkpoint, ASortedWetRestartContinuesBitForBit) {
  Scene s = rotating_drum();
  LiquidSettings wet;
  wet.properties.surface_tension = 0.073;
  s.liquid = wet;
  s.spatial_sort = true;
  Simulation probe = make(s);
  probe.advance(2400);
  ASSERT_GT(probe.sorts(), 5);
  expect_restart_continues_bit_for_bit(s, 2400, "sorted_checkpoint.h5");
}

// A restart may change [neighbour]. Two beads listed 0.05 mm apart at the start touch, sliding,
// when the checkpoint is written. Under a skin of 1 nm the list at the saved build positions (2.05
// mm apart, beyond 2 r + skin) misses them, and their history had been refused ("a touching pair
// the neighbour list does not hold"); built at the particles' positions the list holds them, and
// the steps after match the run continued in memory to round-off.
TEST(Checkpoint, ARestartUnderAnotherSkinKeepsEveryTouchingPair) {
  const double r = 1e-3;
  Scene s = bare_scene(material(1e7, 0.25, 2460.0, 0.9, 0.5), 1e-5);
  s.particles.push_back(sphere(Vec3(-r - 2.5e-5, 0, 0), Vec3(0.05, 0.02, 0), r));
  s.particles.push_back(sphere(Vec3(r + 2.5e-5, 0, 0), Vec3(-0.05, -0.02, 0), r));
  Simulation first = make(s);
  first.advance(60);
  ASSERT_EQ(first.frame().contacts.size(), 1u);
  ASSERT_GT(first.neighbours().history(0).tangential.norm(), 0.0);
  const auto path = temp_file("skin_checkpoint.h5");
  write_checkpoint(path, first);
  Scene thin = s;
  thin.skin = 1e-9;
  thin.bin_size = 4.0 * r;
  Simulation second = read_checkpoint(path, thin);
  ASSERT_EQ(second.neighbours().pairs(), 1u);
  EXPECT_EQ(second.neighbours().history(0).tangential, first.neighbours().history(0).tangential);
  first.advance(50);
  second.advance(50);
  ASSERT_FALSE(second.instability());
  for (std::size_t i = 0; i < 2; ++i) {
    EXPECT_LT((first.particles().position[i] - second.particles().position[i]).norm(), 1e-15) << i;
    EXPECT_LT((first.particles().velocity[i] - second.particles().velocity[i]).norm(), 1e-12) << i;
  }
}

TEST(Checkpoint, ForeignFileIsAnInputError) {
  const auto path = temp_file("not_a_checkpoint.h5");
  std::ofstream(path) << "hello";
  EXPECT_THROW(read_checkpoint(path, rotating_drum()), InputError);
}

// A mass of 0 would make the inverse mass infinite; the reader names the particle instead.
TEST(Checkpoint, AParticleWithoutMassIsAnInputError) {
  Simulation sim = make(rotating_drum());
  sim.particles().mass[5] = 0.0;
  const auto path = temp_file("massless.h5");
  write_checkpoint(path, sim);
  try {
    read_checkpoint(path, rotating_drum());
    FAIL() << "read a particle of mass 0";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("particle 5: expected a positive, finite mass"), std::string::npos)
        << e.what();
  }
}

// A clock or a particle no run writes was continued: a nan drum angle ran to the end and was
// written on, a negative step ran on at a time that was not its own.
TEST(Checkpoint, ADamagedClockOrStateIsAnInputErrorNamingIt) {
  Simulation sim = make(rotating_drum());
  sim.advance(10);
  const auto path = temp_file("damaged.h5");
  const auto refused = [&](const std::function<void(const h5::File&)>& damage, const std::string& expected) {
    write_checkpoint(path, sim);
    damage(h5::File::open(path, true));
    try {
      read_checkpoint(path, rotating_drum());
      ADD_FAILURE() << "read a checkpoint with " << expected;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(expected), std::string::npos) << e.what();
    }
  };
  const double nan = std::numeric_limits<double>::quiet_NaN();
  refused([&](const h5::File& f) { f.set_attribute("drum_angle", nan); },
          "attribute 'drum_angle': expected a finite number");
  refused([&](const h5::File& f) { f.set_attribute("initial_energy", nan); },
          "attribute 'initial_energy': expected a finite number");
  refused([](const h5::File& f) { f.set_attribute("step", std::int64_t{-5}); },
          "attribute 'step': expected a step >= 0, got -5");
  refused([](const h5::File& f) { f.set_attribute("step", std::int64_t{11}); },
          "attribute 'time': expected step x time_step");
  refused(
      [&](const h5::File& f) {
        const auto g = f.group("particles");
        auto v = g.read<double>("velocity");
        v.data[7] = nan;
        ASSERT_GE(H5Ldelete(g.id(), "velocity", H5P_DEFAULT), 0);
        g.write("velocity", v.data.data(), v.dims);
      },
      "expected a finite position, velocity, spin, force and torque");
  write_checkpoint(path, sim);
  EXPECT_EQ(read_checkpoint(path, rotating_drum()).steps(), 10);  // the undamaged file reads
}

}  // namespace
}  // namespace grainbridge::dem
