#include "coarse_grain/readers/pair_dump.hpp"

#include <algorithm>
#include <map>

#include "common/error.hpp"

namespace grainbridge::coarse_grain {

namespace {

using Names = std::vector<std::string>;
using Columns = std::optional<std::array<std::size_t, 3>>;

struct PairColumns {
  std::size_t id1;
  std::optional<std::size_t> id2, mesh_id;  // a wall dump has the mesh instead of a partner
  Columns force, normal, tangential, capillary, branch, x1, x2, contact_point;
  std::optional<std::size_t> bridge;
  // The partner of row r: its id, or for the wall of mesh m the wall id -1000 - m.
  std::int64_t partner(const DumpBlock& b, const TextLines& lines, std::size_t r) const {
    return id2 ? integer_at(b, lines, r, *id2) : -1000 - integer_at(b, lines, r, *mesh_id);
  }
};

[[noreturn]] void fail_at(const TextLines& lines, std::size_t line, const std::string& what) {
  throw InputError(lines.file() + ":" + std::to_string(line) + ": " + what);
}

Columns triple(const DumpBlock& b, const TextLines& lines, const std::string& what,
               const std::array<Names, 3>& names) {
  std::array<std::optional<std::size_t>, 3> c{find_column(b, names[0]), find_column(b, names[1]),
                                              find_column(b, names[2])};
  if (!c[0] && !c[1] && !c[2]) return std::nullopt;
  for (int d = 0; d < 3; ++d)
    if (!c[d])
      fail_at(lines, b.header_line, "ITEM: ENTRIES has no column '" + names[d].front() + "' of the " + what);
  return std::array<std::size_t, 3>{*c[0], *c[1], *c[2]};
}

std::array<Names, 3> components(const std::string& a, const std::string& b) {
  return {Names{a + "x", b + "_x"}, Names{a + "y", b + "_y"}, Names{a + "z", b + "_z"}};
}

PairColumns pair_columns(const DumpBlock& b, const TextLines& lines) {
  const auto id1 = find_column(b, {"id1", "id_i", "patom1", "atom1"});
  const auto id2 = find_column(b, {"id2", "id_j", "patom2", "atom2"});
  const auto mesh_id = find_column(b, {"mesh_id"});
  if (!id1 || (!id2 && !mesh_id)) {
    const bool unnamed = std::all_of(b.columns.begin(), b.columns.end(), [](const std::string& c) {
      return c.starts_with("c_") || c.starts_with("C_");
    });
    fail_at(
        lines, b.header_line,
        std::string("ITEM: ENTRIES has no column 'id1' and 'id2' (the partners' ids)") +
            (unnamed
                 ? "; the columns are unnamed compute outputs (c_ID[k]): for LIGGGHTS give the compute with "
                   "--contact-columns, e.g. 'pair/gran/local:id,force,delta'; in LAMMPS name them with "
                   "`dump_modify ID colname` (docs/snapshot-format.md)"
                 : ""));
  }
  PairColumns c{*id1, id2, mesh_id, {}, {}, {}, {}, {}, {}, {}, {}, {}};
  c.force =
      triple(b, lines, "force", {Names{"fx", "force_x"}, Names{"fy", "force_y"}, Names{"fz", "force_z"}});
  c.normal = triple(b, lines, "normal force", components("fn", "force_normal"));
  c.tangential = triple(b, lines, "tangential force", components("ft", "force_tangential"));
  c.capillary = triple(b, lines, "capillary force", components("fc", "force_capillary"));
  c.branch = triple(b, lines, "branch vector",
                    {Names{"bx", "branch_x"}, Names{"by", "branch_y"}, Names{"bz", "branch_z"}});
  c.x1 = triple(b, lines, "first position", {Names{"x1"}, Names{"y1"}, Names{"z1"}});
  c.x2 = triple(b, lines, "second position", {Names{"x2"}, Names{"y2"}, Names{"z2"}});
  c.contact_point = triple(b, lines, "contact point", components("cp", "contact_point"));
  c.bridge = find_column(b, {"bridge"});
  if (!c.force && !c.normal)
    fail_at(lines, b.header_line,
            "ITEM: ENTRIES has no force columns: expected 'fx fy fz' or 'fnx fny fnz' (with 'ftx fty ftz')");
  if (c.normal && !c.tangential && !c.force)
    fail_at(lines, b.header_line, "ITEM: ENTRIES has 'fnx fny fnz' but neither 'ftx fty ftz' nor 'fx fy fz'");
  return c;
}

// The columns to_contacts and branch_of read, for the check that their values are finite.
std::vector<std::size_t> used_columns(const PairColumns& c) {
  std::vector<std::size_t> used{c.id1, c.id2 ? *c.id2 : *c.mesh_id};
  const auto add = [&](const Columns& three) {
    if (three) used.insert(used.end(), three->begin(), three->end());
  };
  if (c.branch) {
    add(c.branch);
  } else if (c.x1 && c.x2) {
    add(c.x1), add(c.x2);
  } else {
    add(c.contact_point);
  }
  if (c.normal) {
    add(c.normal);
    add(c.tangential ? c.tangential : c.force);
  } else {
    add(c.force);
  }
  add(c.capillary);
  if (c.bridge) used.push_back(*c.bridge);
  return used;
}

Vec3 at3(const DumpBlock& b, std::size_t r, const std::array<std::size_t, 3>& c) {
  return Vec3(b.at(r, c[0]), b.at(r, c[1]), b.at(r, c[2]));
}

// Position of particle `id` in the frame (ids are sorted), if present.
const Vec3* position_of(const Frame& f, std::int64_t id) {
  const auto it = std::lower_bound(f.id.begin(), f.id.end(), id);
  return it != f.id.end() && *it == id ? &f.position[static_cast<std::size_t>(it - f.id.begin())] : nullptr;
}

Vec3 branch_of(const DumpBlock& b, const PairColumns& c, std::size_t r, const Frame& f,
               const TextLines& lines) {
  if (c.branch) return at3(b, r, *c.branch);
  if (c.x1 && c.x2) return at3(b, r, *c.x1) - at3(b, r, *c.x2);
  const std::int64_t i = integer_at(b, lines, r, c.id1), j = c.partner(b, lines, r);
  const Vec3* xi = position_of(f, i);
  if (!xi)
    fail_at(lines, b.first_row_line + r,
            "particle id " + std::to_string(i) + " is not in the particle dump at this TIMESTEP");
  if (const Vec3* xj = position_of(f, j)) return *xi - *xj;
  if (c.contact_point) return *xi - at3(b, r, *c.contact_point);
  fail_at(lines, b.first_row_line + r,
          "partner id " + std::to_string(j) +
              " is not a particle of this TIMESTEP and there is no contact point "
              "(cpx cpy cpz) to place the wall contact");
}

FrameContacts to_contacts(const DumpBlock& b, const Frame& f, const TextLines& lines) {
  const PairColumns c = pair_columns(b, lines);
  require_finite(b, lines, used_columns(c));
  FrameContacts out;
  for (std::size_t r = 0; r < b.rows; ++r) {
    out.pairs.push_back({integer_at(b, lines, r, c.id1), c.partner(b, lines, r)});
    const Vec3 branch = branch_of(b, c, r, f, lines);
    out.branch.push_back(branch);
    Vec3 fn, ft;
    if (c.normal) {
      fn = at3(b, r, *c.normal);
      ft = c.tangential ? at3(b, r, *c.tangential) : Vec3(at3(b, r, *c.force) - fn);
    } else {
      // Only the total force: split it along the line of centres.
      const Vec3 total = at3(b, r, *c.force);
      const Vec3 n = branch.norm() > 0 ? Vec3(branch.normalized()) : Vec3::Zero();
      fn = total.dot(n) * n;
      ft = total - fn;
    }
    out.force_normal.push_back(fn);
    out.force_tangential.push_back(ft);
    if (c.capillary) out.force_capillary.push_back(at3(b, r, *c.capillary));
    out.bridge.push_back(c.bridge && b.at(r, *c.bridge) != 0 ? 1 : 0);
  }
  return out;
}

std::vector<std::string> split(const std::string& text, char at) {
  std::vector<std::string> parts;
  std::size_t start = 0;
  for (std::size_t k = 0; k <= text.size(); ++k)
    if (k == text.size() || text[k] == at) parts.push_back(text.substr(start, k - start)), start = k + 1;
  return parts;
}

std::vector<std::string> numbered(const std::string& stem, std::size_t n) {
  std::vector<std::string> names;
  for (std::size_t k = 1; k <= n; ++k) names.push_back(stem + std::to_string(k));
  return names;
}

// Adds `more` to `contacts`; a capillary force one of them lacks is zero for its contacts.
void append(FrameContacts& contacts, FrameContacts more) {
  if (contacts.force_capillary.empty() != more.force_capillary.empty()) {
    if (contacts.force_capillary.empty()) contacts.force_capillary.assign(contacts.size(), Vec3::Zero());
    if (more.force_capillary.empty()) more.force_capillary.assign(more.size(), Vec3::Zero());
  }
  const auto extend = [](auto& to, auto& from) { to.insert(to.end(), from.begin(), from.end()); };
  extend(contacts.pairs, more.pairs);
  extend(contacts.branch, more.branch);
  extend(contacts.force_normal, more.force_normal);
  extend(contacts.force_tangential, more.force_tangential);
  extend(contacts.force_capillary, more.force_capillary);
  extend(contacts.bridge, more.bridge);
}

}  // namespace

std::vector<std::string> contact_column_names(const std::string& spec, std::size_t columns,
                                              const std::string& source) {
  const auto fail = [&](const std::string& what) {
    throw InputError(source + ": --contact-columns '" + spec + "': " + what);
  };
  const auto colon = spec.find(':');
  const std::string style = spec.substr(0, colon);
  if (style != "pair/gran/local" && style != "wall/gran/local")
    fail(
        "expected the compute style pair/gran/local or wall/gran/local, optionally with ':' and its "
        "keywords");
  const bool wall = style == "wall/gran/local";
  static const std::vector<std::string> order = {
      "pos",    "vel",     "id",          "force", "force_normal", "force_tangential",
      "torque", "history", "contactArea", "delta", "heatFlux"};
  std::vector<std::string> keywords = {"pos", "vel", "id", "force", "torque", "history", "contactArea"};
  if (colon != std::string::npos) keywords = split(spec.substr(colon + 1), ',');
  for (const auto& k : keywords)
    if (std::find(order.begin(), order.end(), k) == order.end())
      fail("unknown keyword '" + k +
           "'; LIGGGHTS 3.8 knows pos, vel, id, force, force_normal, force_tangential, "
           "torque, history, contactArea, delta, heatFlux");
  const auto has = [&](const std::string& k) {
    return std::find(keywords.begin(), keywords.end(), k) != keywords.end();
  };
  const std::map<std::string, std::vector<std::string>> names = {
      {"pos", wall ? std::vector<std::string>{"cpx", "cpy", "cpz", "x1", "y1", "z1"}
                   : std::vector<std::string>{"x1", "y1", "z1", "x2", "y2", "z2"}},
      {"vel", wall ? std::vector<std::string>{"wall_vx", "wall_vy", "wall_vz", "vx1", "vy1", "vz1"}
                   : std::vector<std::string>{"vx1", "vy1", "vz1", "vx2", "vy2", "vz2"}},
      {"id", wall ? std::vector<std::string>{"mesh_id", "triangle_id", "id1"}
                  : std::vector<std::string>{"id1", "id2", "periodic"}},
      {"force", {"fx", "fy", "fz"}},
      {"force_normal", {"fnx", "fny", "fnz"}},
      {"force_tangential", {"ftx", "fty", "ftz"}},
      {"torque", {"tqx", "tqy", "tqz"}},
      {"contactArea", {"contact_area"}},
      {"delta", {"delta"}},
      {"heatFlux", {"heat_flux"}}};
  std::size_t fixed = 0;
  for (const auto& k : order)
    if (has(k) && k != "history") fixed += names.at(k).size();
  if (columns < fixed || (!has("history") && columns != fixed))
    fail("the keywords give " + std::to_string(fixed) + " columns" +
         (has("history") ? " before the history" : "") + ", the dump has " + std::to_string(columns));
  std::vector<std::string> out;
  for (const auto& k : order) {
    if (!has(k)) continue;
    const auto add = k == "history" ? numbered("history", columns - fixed) : names.at(k);
    out.insert(out.end(), add.begin(), add.end());
  }
  return out;
}

PairDumpCursor::PairDumpCursor(const std::vector<std::filesystem::path>& paths,
                               const std::vector<std::string>& column_specs) {
  if (column_specs.size() > 1 && column_specs.size() != paths.size())
    throw InputError(
        "--contact-columns: expected one column map for every --contacts file or one per file, got " +
        std::to_string(column_specs.size()) + " for " + std::to_string(paths.size()) + " files");
  for (std::size_t k = 0; k < paths.size(); ++k) {
    if (!std::filesystem::is_regular_file(paths[k]))
      throw InputError(paths[k].string() + ": no such contact dump");
    Source s;
    s.path = paths[k];
    if (!column_specs.empty()) s.column_spec = column_specs[column_specs.size() == 1 ? 0 : k];
    s.lines = std::make_unique<TextLines>(paths[k]);
    sources_.push_back(std::move(s));
  }
}

PairDumpCursor::~PairDumpCursor() = default;

void PairDumpCursor::attach(Frame& frame) {
  if (sources_.empty()) return;
  bool found = false;
  for (auto& s : sources_) {
    while (!s.have_block || s.block.step < frame.step) {
      s.have_block = read_dump_block(*s.lines, "ENTRIES", s.block);
      if (!s.have_block) break;
    }
    if (!s.have_block || s.block.step != frame.step) continue;
    if (!s.column_spec.empty())
      s.block.columns = contact_column_names(s.column_spec, s.block.columns.size(), s.lines->file());
    append(frame.contacts, to_contacts(s.block, frame, *s.lines));
    s.have_block = false;
    found = true;
  }
  if (!found)
    throw InputError(sources_.front().path.string() +
                     (sources_.size() > 1 ? " (and the other contact dumps)" : "") +
                     ": no entries for TIMESTEP " + std::to_string(frame.step) + " of the particle dump");
}

}  // namespace grainbridge::coarse_grain
