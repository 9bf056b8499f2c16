// One frame with particle and wall contacts, written as our snapshots.h5 and as a LIGGGHTS
// `dump custom` + pair `dump local` (at %.17g), read back through coarse_grain::for_each_frame
// and coarse-grained with the same settings, gives the same fields from both sources.
#include <gtest/gtest.h>
#include <unistd.h>

#include <Eigen/Geometry>
#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include "coarse_grain/coarse_grainer.hpp"
#include "coarse_grain/readers/read_frames.hpp"
#include "coarse_grain/settings.hpp"
#include "dem/io/snapshot_writer.hpp"
#include "tests/coupling/liggghts_dump_writer.hpp"

namespace grainbridge {
namespace {

namespace fs = std::filesystem;
using test::write_liggghts;
namespace cg = coarse_grain;

fs::path dir() {
  static const fs::path d = [] {
    const fs::path p = fs::temp_directory_path() / ("grainbridge_cg_formats_" + std::to_string(::getpid()));
    fs::remove_all(p);
    fs::create_directories(p);
    return p;
  }();
  return d;
}

// A disordered 6 x 5 x 3 block of touching beads (d = 2 mm) on a floor plane (wall id
// first_plane) with a drum-mantle contact on each bead of the left column: particle contacts
// between lattice neighbours (normal along the branch, tangential, capillary share), random
// velocities and spins, ids listed out of order.
Frame contact_frame() {
  const double r = 1e-3, density = 2500.0;
  const int nx = 6, ny = 5, nz = 3;
  std::mt19937 gen(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Frame f;
  f.step = 7;
  f.time = 7 * 1e-5;
  std::vector<int> index(nx * ny * nz);
  std::vector<Vec3> lattice;
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) lattice.push_back(Vec3((2 * i + 1) * r, (2 * j + 1) * r, (2 * k + 1) * r));
  const int n = static_cast<int>(lattice.size());
  for (int q = 0; q < n; ++q) {
    const int p = (q * 37) % n;  // a permutation (37 is prime to 90): ids out of order
    const double radius = r * (1.0 + 0.03 * u(gen));
    f.id.push_back(p);
    f.position.push_back(lattice[p] + 0.02 * r * Vec3(u(gen), u(gen), u(gen)));
    f.velocity.push_back(0.1 * Vec3(u(gen), u(gen), u(gen)));
    f.angular_velocity.push_back(10.0 * Vec3(u(gen), u(gen), u(gen)));
    f.force.push_back(1e-4 * Vec3(u(gen), u(gen), u(gen)));
    f.radius.push_back(radius);
    f.mass.push_back(density * 4.0 / 3.0 * std::numbers::pi * radius * radius * radius);
  }
  std::vector<int> slot(n);
  for (int q = 0; q < n; ++q) slot[f.id[q]] = q;
  auto add = [&](std::int64_t i, std::int64_t j, const Vec3& branch) {
    const Vec3 normal = branch.normalized();
    const double fn = 1e-3 * (1.0 + 0.5 * u(gen));
    Vec3 tangent = normal.cross(Vec3(u(gen), u(gen), u(gen))).normalized();
    const Vec3 capillary = u(gen) > 0.0 ? Vec3(-2e-5 * (1.0 + 0.2 * u(gen)) * normal) : Vec3::Zero();
    f.contacts.pairs.push_back({i, j});
    f.contacts.branch.push_back(branch);
    f.contacts.force_normal.push_back(fn * normal + capillary);
    f.contacts.force_tangential.push_back(0.3 * fn * u(gen) * tangent);
    f.contacts.force_capillary.push_back(capillary);
    f.contacts.bridge.push_back(capillary.squaredNorm() > 0.0 ? 1 : 0);
  };
  auto at = [&](int i, int j, int k) { return (k * ny + j) * nx + i; };
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) {
        const int p = at(i, j, k);
        const Vec3& xp = f.position[slot[p]];
        for (const auto& [di, dj, dk] : {std::array{1, 0, 0}, std::array{0, 1, 0}, std::array{0, 0, 1}}) {
          if (i + di >= nx || j + dj >= ny || k + dk >= nz) continue;
          const int q = at(i + di, j + dj, k + dk);
          add(q, p, f.position[slot[q]] - xp);  // branch x_i - x_j
        }
        if (j == 0) add(p, wall_id::first_plane, Vec3(0.0, xp.y(), 0.0));  // floor plane y = 0
        if (i == 0) add(p, wall_id::drum_mantle, Vec3(xp.x() + 0.1 * r, 0.3 * r, 0.0));
      }
  return f;
}

bool same_value(double a, double b) {
  if (std::isnan(a) || std::isnan(b)) return std::isnan(a) && std::isnan(b);
  return std::abs(a - b) <= 1e-12 * std::max(std::abs(a), std::abs(b));
}

cg::Fields coarse_grain_file(const fs::path& input, const cg::ReadOptions& options,
                             const cg::CoarseGrainSettings& settings, std::size_t& contacts) {
  cg::FrameSummary summary;
  cg::for_each_frame({input}, options, [&](const Frame& frame) { summary.add(frame); });
  cg::CoarseGrainer grainer(cg::resolve(settings, summary));
  contacts = 0;
  cg::for_each_frame({input}, options, [&](const Frame& frame) {
    contacts += frame.contacts.size();
    grainer.add(frame);
  });
  return grainer.finish();
}

TEST(CoarseGrainFormats, SnapshotAndLiggghtsDumpsGiveTheSameFields) {
  const Frame frame = contact_frame();
  std::size_t wall_contacts = 0;
  for (const auto& pair : frame.contacts.pairs) wall_contacts += wall_id::is_wall(pair[1]) ? 1 : 0;
  ASSERT_GT(wall_contacts, 0u);
  const fs::path snapshot = dir() / "frame.h5", atoms = dir() / "frame.dump", pairs = dir() / "frame.pairs";
  { dem::SnapshotWriter(snapshot, "", false).write(frame); }
  write_liggghts(frame, atoms, pairs);

  for (const cg::KernelType kernel : {cg::KernelType::gauss, cg::KernelType::lucy}) {
    cg::CoarseGrainSettings settings;
    settings.kernel = kernel;
    settings.width_d = kernel == cg::KernelType::gauss ? 0.75 : 1.7;
    settings.spacing_d = 0.5;
    settings.depth = 6e-3;
    cg::ReadOptions from_snapshot, from_dump;
    from_dump.time_step = 1e-5;
    from_dump.contact_dumps = {pairs};
    std::size_t contacts_a = 0, contacts_b = 0;
    const cg::Fields a = coarse_grain_file(snapshot, from_snapshot, settings, contacts_a);
    const cg::Fields b = coarse_grain_file(atoms, from_dump, settings, contacts_b);
    EXPECT_EQ(contacts_a, frame.contacts.size());
    EXPECT_EQ(contacts_b, frame.contacts.size());

    ASSERT_EQ(a.grid.n, b.grid.n);
    EXPECT_EQ(a.grid.origin, b.grid.origin);
    EXPECT_EQ(a.grid.spacing, b.grid.spacing);
    for (const char* name : {"density", "velocity", "stress_kinetic", "stress_contact", "stress_capillary",
                             "stress", "boundary_force", "boundary_force_planes", "boundary_force_mantle"}) {
      EXPECT_TRUE(a.has(name)) << name;
      EXPECT_TRUE(b.has(name)) << name;
    }
    ASSERT_EQ(a.arrays.size(), b.arrays.size());
    for (const auto& [name, array] : a.arrays) {
      ASSERT_TRUE(b.has(name)) << name;
      const cg::FieldArray& other = b.at(name);
      ASSERT_EQ(array.components, other.components) << name;
      ASSERT_EQ(array.values.size(), other.values.size()) << name;
      std::size_t differing = 0, nonzero = 0;
      for (std::size_t v = 0; v < array.values.size(); ++v) {
        if (!same_value(array.values[v], other.values[v])) ++differing;
        if (array.values[v] != 0.0 && !std::isnan(array.values[v])) ++nonzero;
      }
      EXPECT_EQ(differing, 0u) << name << " differs at " << differing << " of " << array.values.size()
                               << " values";
      if (name == "density" || name == "stress_contact" || name == "boundary_force") {
        EXPECT_GT(nonzero, 0u) << name;
      }
    }
  }
}

}  // namespace
}  // namespace grainbridge
