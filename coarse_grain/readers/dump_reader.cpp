#include "coarse_grain/readers/dump_reader.hpp"

#include <algorithm>
#include <cmath>
#include <iostream>
#include <numbers>
#include <numeric>
#include <sstream>

#include "coarse_grain/readers/dump_block.hpp"
#include "coarse_grain/readers/pair_dump.hpp"
#include "common/error.hpp"
#include "common/input_path.hpp"

namespace grainbridge::coarse_grain {

namespace {

using Names = std::vector<std::string>;

// Column names of `dump custom`, LIGGGHTS and LAMMPS spellings.
struct AtomColumns {
  std::size_t id;
  std::array<std::size_t, 3> x, v;
  std::optional<std::array<std::size_t, 3>> omega, f;
  std::optional<std::size_t> radius, diameter, mass;
  bool scaled = false;     // xs ys zs: fractions of the box
  bool unwrapped = false;  // xu yu zu or xsu ysu zsu: may lie periodic images away from the box
};

[[noreturn]] void missing(const DumpBlock& b, TextLines& lines, const std::string& what) {
  throw InputError(lines.file() + ":" + std::to_string(b.header_line) + ": ITEM: ATOMS has no column " +
                   what);
}

std::size_t require(const DumpBlock& b, TextLines& lines, const Names& names) {
  if (auto c = find_column(b, names)) return *c;
  missing(b, lines, "'" + names.front() + "'");
}

std::optional<std::array<std::size_t, 3>> triple(const DumpBlock& b, TextLines& lines,
                                                 const std::array<Names, 3>& names) {
  std::array<std::optional<std::size_t>, 3> c{find_column(b, names[0]), find_column(b, names[1]),
                                              find_column(b, names[2])};
  if (!c[0] && !c[1] && !c[2]) return std::nullopt;
  for (int d = 0; d < 3; ++d)
    if (!c[d]) missing(b, lines, "'" + names[d].front() + "' (the other components are there)");
  return std::array<std::size_t, 3>{*c[0], *c[1], *c[2]};
}

AtomColumns atom_columns(const DumpBlock& b, TextLines& lines) {
  AtomColumns c{};
  c.id = require(b, lines, {"id"});
  auto x = triple(b, lines, {Names{"x", "xu"}, Names{"y", "yu"}, Names{"z", "zu"}});
  if (!x) {
    x = triple(b, lines, {Names{"xs", "xsu"}, Names{"ys", "ysu"}, Names{"zs", "zsu"}});
    c.scaled = x.has_value();
  }
  if (!x) missing(b, lines, "'x' (positions x y z, xu yu zu or xs ys zs)");
  c.x = *x;
  if (c.scaled && !b.has_box)
    throw InputError(
        lines.file() + ":" + std::to_string(b.header_line) + ": columns '" + b.columns[c.x[0]] + " " +
        b.columns[c.x[1]] + " " + b.columns[c.x[2]] +
        "' are fractions of the box, but the block has no ITEM: BOX BOUNDS to map them to metres");
  c.unwrapped = b.columns[c.x[0]].ends_with('u') || b.columns[c.x[0]].ends_with('U');
  auto v = triple(b, lines, {Names{"vx"}, Names{"vy"}, Names{"vz"}});
  if (!v) missing(b, lines, "'vx' (velocities vx vy vz)");
  c.v = *v;
  c.omega = triple(b, lines, {Names{"omegax", "wx"}, Names{"omegay", "wy"}, Names{"omegaz", "wz"}});
  c.f = triple(b, lines, {Names{"fx"}, Names{"fy"}, Names{"fz"}});
  c.radius = find_column(b, {"radius"});
  c.diameter = find_column(b, {"diameter"});
  c.mass = find_column(b, {"mass"});
  if (!c.radius && !c.diameter) missing(b, lines, "'radius' (or 'diameter')");
  return c;
}

// The columns to_frame reads, for the check that their values are finite.
std::vector<std::size_t> used_columns(const AtomColumns& c) {
  std::vector<std::size_t> used{c.id};
  for (const auto& three : {std::optional(c.x), std::optional(c.v), c.omega, c.f})
    if (three) used.insert(used.end(), three->begin(), three->end());
  used.push_back(c.radius ? *c.radius : *c.diameter);
  if (c.mass) used.push_back(*c.mass);
  return used;
}

// A dump's positions lie inside its box, give or take the motion since the last reneighbouring
// (LAMMPS wraps periodic ones and drops atoms lost through fixed walls then); unwrapped ones only
// along the non-periodic axes. One that is off by more than the box's largest side is a broken
// dump, not a particle far away: 1e300 m, say, would stretch the grid over nothing.
void check_in_box(const DumpBlock& b, const AtomColumns& c, const TextLines& lines, std::size_t r,
                  const Vec3& x) {
  if (!b.has_box) return;
  double margin = 0.0;
  for (int d = 0; d < 3; ++d) margin = std::max(margin, b.box_hi[d] - b.box_lo[d]);
  for (int d = 0; d < 3; ++d) {
    if (c.unwrapped && b.periodic[d]) continue;
    if (x[d] >= b.box_lo[d] - margin && x[d] <= b.box_hi[d] + margin) continue;
    std::ostringstream what;
    what << "column '" << b.columns[c.x[d]] << "': the position " << x[d] << " m lies outside the box bounds "
         << b.box_lo[d] << " .. " << b.box_hi[d] << " m (line " << b.box_line + 1 + d
         << ") by more than the box's largest side, " << margin << " m";
    lines.fail_at(b.first_row_line + r, what.str());
  }
}

Vec3 row_vector(const DumpBlock& b, std::size_t r, const std::array<std::size_t, 3>& c) {
  return Vec3(b.at(r, c[0]), b.at(r, c[1]), b.at(r, c[2]));
}

double frame_time(const DumpBlock& b, const ReadOptions& options, const std::string& file) {
  if (options.time_step) return static_cast<double>(b.step) * *options.time_step;
  if (b.time) return *b.time;
  static bool told = false;
  if (!told) {
    std::clog << file << ": no time step given (--time-step) and no 'ITEM: TIME': time = TIMESTEP number\n";
    told = true;
  }
  return static_cast<double>(b.step);
}

Frame to_frame(const DumpBlock& b, TextLines& lines, const ReadOptions& options) {
  const AtomColumns c = atom_columns(b, lines);
  if (!c.mass && !options.density)
    missing(b, lines, "'mass', and no particle density was given (--density RHO) to compute it");
  require_finite(b, lines, used_columns(c));  // before the sort by id, which a NaN id would break
  std::vector<std::size_t> order(b.rows);
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::sort(order.begin(), order.end(),
            [&](std::size_t i, std::size_t j) { return b.at(i, c.id) < b.at(j, c.id); });
  Frame f;
  f.step = b.step;
  f.time = frame_time(b, options, lines.file());
  for (std::size_t r : order) {
    const std::int64_t id = integer_at(b, lines, r, c.id);
    if (!f.id.empty() && id == f.id.back())
      throw InputError(lines.file() + ":" + std::to_string(b.first_row_line + r) +
                       ": column 'id': duplicate id " + std::to_string(f.id.back()));
    f.id.push_back(id);
    Vec3 x = row_vector(b, r, c.x);
    if (c.scaled) {
      const auto unscaled = from_scaled(b, {x[0], x[1], x[2]});
      x = Vec3(unscaled[0], unscaled[1], unscaled[2]);
    }
    check_in_box(b, c, lines, r, x);
    f.position.push_back(x);
    f.velocity.push_back(row_vector(b, r, c.v));
    f.angular_velocity.push_back(c.omega ? row_vector(b, r, *c.omega) : Vec3::Zero());
    f.force.push_back(c.f ? row_vector(b, r, *c.f) : Vec3::Zero());
    const double radius = c.radius ? b.at(r, *c.radius) : 0.5 * b.at(r, *c.diameter);
    if (!(radius > 0))
      throw InputError(lines.file() + ":" + std::to_string(b.first_row_line + r) + ": column '" +
                       (c.radius ? "radius" : "diameter") + "': expected a positive value");
    f.radius.push_back(radius);
    if (c.mass && !(b.at(r, *c.mass) > 0))
      throw InputError(lines.file() + ":" + std::to_string(b.first_row_line + r) +
                       ": column 'mass': expected a positive value");
    f.mass.push_back(c.mass ? b.at(r, *c.mass)
                            : 4.0 / 3.0 * std::numbers::pi * radius * radius * radius * *options.density);
  }
  return f;
}

}  // namespace

bool looks_like_dump(const std::filesystem::path& path) {
  TextLines lines(path);
  std::string line;
  while (lines.next(line)) {
    if (split_words(line).empty()) continue;
    return line.starts_with("ITEM: TIMESTEP") || line == "ITEM: TIME" || line == "ITEM: UNITS";
  }
  return false;
}

void for_each_dump_frame(const std::filesystem::path& path, const ReadOptions& options,
                         const std::function<void(const Frame&)>& visit) {
  check_input_file(path, "a LIGGGHTS/LAMMPS dump");
  TextLines lines(path);
  PairDumpCursor contacts(options.contact_dumps, options.contact_columns);
  DumpBlock block;
  std::int64_t previous_step = std::numeric_limits<std::int64_t>::min();
  while (read_dump_block(lines, "ATOMS", block)) {
    if (block.step <= previous_step)
      throw InputError(path.string() + ":" + std::to_string(block.header_line) + ": TIMESTEP " +
                       std::to_string(block.step) + " does not increase");
    previous_step = block.step;
    Frame frame = to_frame(block, lines, options);
    if (frame.time < options.time_from || frame.time > options.time_to) continue;
    frame.contacts_recorded = !options.contact_dumps.empty();
    contacts.attach(frame);
    visit(frame);
  }
}

}  // namespace grainbridge::coarse_grain
