// `grainbridge inspect FILE`: what a snapshots.h5, checkpoint, fields file or text dump holds.
#include <algorithm>
#include <filesystem>
#include <iostream>
#include <sstream>

#include "app/commands.hpp"
#include "coarse_grain/readers/dump_block.hpp"
#include "common/error.hpp"
#include "common/input_path.hpp"
#include "common/snapshot_layout.hpp"

namespace grainbridge::cli {

namespace {

namespace fs = std::filesystem;
namespace layout = snapshot_layout;

std::string shape_text(const h5::Dims& dims) {
  std::string s;
  for (hsize_t d : dims) s += "[" + std::to_string(d) + "]";
  return s.empty() ? "scalar" : s;
}

std::string attribute_text(const h5::Location& loc, const std::string& name) {
  h5::Handle a(H5Aopen(loc.id(), name.c_str(), H5P_DEFAULT), H5Aclose);
  h5::Handle type(H5Aget_type(a.id()), H5Tclose);
  switch (H5Tget_class(type.id())) {
    case H5T_STRING: {
      std::string v = loc.string_attribute(name);
      const auto lines = std::count(v.begin(), v.end(), '\n');
      if (v.size() > 60 || lines > 0)
        return "text, " + std::to_string(v.size()) + " characters, " + std::to_string(lines) + " lines";
      return "\"" + v + "\"";
    }
    case H5T_INTEGER:
      return std::to_string(loc.int_attribute(name));
    case H5T_FLOAT: {
      std::ostringstream s;
      s << loc.double_attribute(name);
      return s.str();
    }
    default:
      return "(other type)";
  }
}

std::vector<std::string> attribute_names(const h5::Location& loc) {
  std::vector<std::string> names;
  auto collect = [](hid_t, const char* name, const H5A_info_t*, void* out) -> herr_t {
    static_cast<std::vector<std::string>*>(out)->emplace_back(name);
    return 0;
  };
  hsize_t index = 0;
  H5Aiterate2(loc.id(), H5_INDEX_NAME, H5_ITER_INC, &index, collect, &names);
  return names;
}

bool is_group(const h5::Location& loc, const std::string& name) {
  h5::Handle g(H5Gopen2(loc.id(), name.c_str(), H5P_DEFAULT), H5Gclose);
  return g.valid();
}

// The object tree with shapes and attributes, for files of any layout.
void print_tree(std::ostream& out, const h5::Location& loc, const std::string& indent) {
  for (const auto& a : attribute_names(loc))
    out << indent << "@" << a << " = " << attribute_text(loc, a) << "\n";
  for (const auto& name : loc.children()) {
    if (is_group(loc, name)) {
      out << indent << name << "/\n";
      print_tree(out, loc.group(name), indent + "  ");
    } else {
      out << indent << name << " " << shape_text(loc.shape(name)) << "\n";
    }
  }
}

void describe_snapshots(std::ostream& out, const h5::Location& file) {
  const std::size_t frames = layout::committed_frames(file);
  const std::size_t rows = file.exists(layout::commit_step) ? file.shape(layout::commit_step).at(0) : 0;
  out << "kind: grainbridge snapshots\n";
  out << "frames: " << frames
      << (rows > frames ? "  (the last frame was interrupted and is not counted)" : "") << "\n";
  if (frames > 0) {
    const auto times = file.read_rows<double>(layout::time("position"), 0, frames).data;
    const auto steps = file.read_rows<std::int64_t>(layout::commit_step, 0, frames).data;
    out << "particles: " << file.shape(layout::value("id")).at(1) << "\n";
    out << "time: " << times.front() << " .. " << times.back() << " s\n";
    out << "steps: " << steps.front() << " .. " << steps.back() << "\n";
    const auto counts = file.read_rows<std::int64_t>(layout::contact_frame_count, 0, frames).data;
    std::vector<std::int64_t> recorded_counts;
    const std::vector<std::uint8_t> recorded =
        file.exists(layout::contact_recorded)
            ? file.read_rows<std::uint8_t>(layout::contact_recorded, 0, frames).data
            : std::vector<std::uint8_t>(frames, 1);
    for (std::size_t f = 0; f < frames; ++f)
      if (recorded[f]) recorded_counts.push_back(counts[f]);
    out << "contacts recorded in: " << recorded_counts.size() << " of " << frames << " frames\n";
    if (!recorded_counts.empty())
      out << "contacts per frame: " << *std::min_element(recorded_counts.begin(), recorded_counts.end())
          << " .. " << *std::max_element(recorded_counts.begin(), recorded_counts.end()) << "\n";
  }
}

bool is_snapshot_file(const h5::Location& file) {
  return file.exists(layout::h5md) && file.group(layout::h5md).has_attribute("creator") &&
         file.group(layout::h5md).string_attribute("creator") == layout::creator;
}

void describe_hdf5(std::ostream& out, const fs::path& path) {
  const h5::Location file = layout::open_snapshots(path);
  if (is_snapshot_file(file)) {
    describe_snapshots(out, file);
  } else if (file.exists("/fields")) {
    out << "kind: coarse-grained fields\n";
  } else {
    out << "kind: HDF5 file (" << (path.filename().string().starts_with("checkpoint") ? "checkpoint, " : "")
        << "listed generically)\n";
  }
  out << "contents:\n";
  print_tree(out, file, "  ");
}

// "ATOMS" for a particle dump, "ENTRIES" for a pair-local dump.
std::string dump_rows_item(const fs::path& path) {
  coarse_grain::TextLines lines(path);
  std::string line;
  while (lines.next(line) && lines.line_number() < 64) {
    if (line.starts_with("ITEM: ATOMS")) return "ATOMS";
    if (line.starts_with("ITEM: ENTRIES")) return "ENTRIES";
  }
  throw InputError(
      path.string() +
      ": not a snapshots.h5 (HDF5) nor a LIGGGHTS/LAMMPS text dump (no 'ITEM: ATOMS' or 'ITEM: ENTRIES' "
      "header near the start)");
}

void describe_dump(std::ostream& out, const fs::path& path) {
  const std::string item = dump_rows_item(path);
  coarse_grain::TextLines lines(path);
  coarse_grain::DumpBlock block, first;
  std::size_t frames = 0, min_rows = SIZE_MAX, max_rows = 0;
  std::int64_t last_step = 0;
  while (coarse_grain::read_dump_block(lines, item, block)) {
    if (frames++ == 0) first = block;
    last_step = block.step;
    min_rows = std::min(min_rows, block.rows);
    max_rows = std::max(max_rows, block.rows);
  }
  out << "kind: LIGGGHTS/LAMMPS "
      << (item == "ATOMS" ? "particle dump (dump custom)" : "pair dump (dump local)") << "\n";
  out << "frames: " << frames << "\n";
  if (frames == 0) return;
  out << (item == "ATOMS" ? "particles: " : "entries: ") << min_rows;
  if (max_rows != min_rows) out << " .. " << max_rows;
  out << "\n";
  out << "steps: " << first.step << " .. " << last_step
      << "  (times: TIMESTEP x the time step, give it with --time-step)\n";
  out << "columns:";
  for (const auto& c : first.columns) out << " " << c;
  out << "\n";
}

}  // namespace

void add_inspect_command(CLI::App& app, int& exit_code) {
  auto* sub = app.add_subcommand(
      "inspect", "Show what a snapshots.h5, checkpoint.h5, fields file or LIGGGHTS/LAMMPS dump holds");
  static std::string file;
  sub->add_option("FILE", file, "snapshots.h5, checkpoint.h5, a fields file or a text dump (.gz too)")
      ->required();
  sub->callback([&exit_code] {
    const fs::path path = file;
    check_input_file(path, "a snapshots.h5, checkpoint.h5, fields file or text dump");
    std::ostringstream out;
    out << "file: " << file << "\n";
    if (h5::is_hdf5(path)) {
      describe_hdf5(out, path);
    } else {
      describe_dump(out, path);
    }
    std::cout << out.str();
    exit_code = 0;
  });
}

}  // namespace grainbridge::cli
