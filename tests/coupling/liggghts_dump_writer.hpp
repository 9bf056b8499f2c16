#pragma once
// Test support: a frame written as a LIGGGHTS `dump custom` plus a pair `dump local` at %.17g,
// so that reading it back loses nothing against our own snapshot.
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <string>

#include "common/frame.hpp"

namespace grainbridge::test {

inline std::string g17(double v) {
  char s[40];
  std::snprintf(s, sizeof s, "%.17g", v);
  return s;
}

inline std::string dump_row(std::initializer_list<double> values) {
  std::string line;
  for (double v : values) line += (line.empty() ? "" : " ") + g17(v);
  return line + "\n";
}

// Columns in LIGGGHTS' usual order; the box bounds are nominal (coordinates are not scaled).
inline void write_liggghts(const Frame& f, const std::filesystem::path& atoms,
                           const std::filesystem::path& pairs) {
  std::ofstream a(atoms);
  a << "ITEM: TIMESTEP\n"
    << f.step << "\nITEM: NUMBER OF ATOMS\n"
    << f.size()
    << "\nITEM: BOX BOUNDS ff ff ff\n-2 2\n-2 2\n-2 2\n"
       "ITEM: ATOMS id type x y z vx vy vz fx fy fz omegax omegay omegaz radius mass\n";
  for (std::size_t i = 0; i < f.size(); ++i) {
    const Vec3 &x = f.position[i], &v = f.velocity[i], &F = f.force[i], &w = f.angular_velocity[i];
    a << dump_row({double(f.id[i]), 1, x.x(), x.y(), x.z(), v.x(), v.y(), v.z(), F.x(), F.y(), F.z(), w.x(),
                   w.y(), w.z(), f.radius[i], f.mass[i]});
  }
  std::ofstream p(pairs);
  const FrameContacts& c = f.contacts;
  p << "ITEM: TIMESTEP\n"
    << f.step << "\nITEM: NUMBER OF ENTRIES\n"
    << c.size() << "\nITEM: ENTRIES id1 id2 bx by bz fnx fny fnz ftx fty ftz fcx fcy fcz bridge\n";
  for (std::size_t k = 0; k < c.size(); ++k) {
    const Vec3 &b = c.branch[k], &n = c.force_normal[k], &t = c.force_tangential[k],
               &q = c.force_capillary[k];
    p << dump_row({double(c.pairs[k][0]), double(c.pairs[k][1]), b.x(), b.y(), b.z(), n.x(), n.y(), n.z(),
                   t.x(), t.y(), t.z(), q.x(), q.y(), q.z(), double(c.bridge[k])});
  }
}

}  // namespace grainbridge::test
