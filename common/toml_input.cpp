#include "common/toml_input.hpp"

#include <cmath>
#include <fstream>
#include <sstream>

#include "common/error.hpp"
#include "common/input_path.hpp"

namespace grainbridge {

std::string format_number(double x) {
  std::ostringstream s;
  s << x;
  return s.str();
}

bool Bounds::contains(double x) const {
  if (!std::isfinite(x)) return false;
  if (lo_open ? x <= lo : x < lo) return false;
  if (hi_open ? x >= hi : x > hi) return false;
  return true;
}

std::string Bounds::describe() const {
  const bool has_lo = std::isfinite(lo), has_hi = std::isfinite(hi);
  if (!has_lo && !has_hi) return "a finite number";
  if (has_lo && !has_hi) return std::string("a number ") + (lo_open ? "> " : ">= ") + format_number(lo);
  if (!has_lo) return std::string("a number ") + (hi_open ? "< " : "<= ") + format_number(hi);
  return std::string("a number in ") + (lo_open ? "(" : "[") + format_number(lo) + ", " + format_number(hi) +
         (hi_open ? ")" : "]");
}

TomlTable::TomlTable(const toml::table& table, std::shared_ptr<const std::string> file, std::string prefix)
    : table_(&table), file_(std::move(file)), prefix_(std::move(prefix)) {}

const toml::node* TomlTable::node(std::string_view key) const {
  used_.insert(std::string(key));
  return table_->get(key);
}

bool TomlTable::has(std::string_view key) const { return table_->contains(key); }

std::string TomlTable::where(std::string_view key) const {
  std::string out = *file_;
  const toml::node* n = table_->get(key);
  const auto line = n ? n->source().begin.line : table_->source().begin.line;
  if (line > 0) out += ":" + std::to_string(line);
  out += ": key '" + prefix_ + std::string(key) + "'";
  return out;
}

void TomlTable::fail(std::string_view key, std::string_view expected) const {
  throw KeyError(where(key), prefix_ + std::string(key), std::string(expected));
}

double TomlTable::to_number(std::string_view key, const toml::node& n, Bounds bounds) const {
  std::optional<double> value;
  if (n.is_floating_point()) value = n.as_floating_point()->get();
  if (n.is_integer()) value = static_cast<double>(n.as_integer()->get());
  if (!value) {
    std::ostringstream type;
    type << n.type();
    const std::string name = type.str();
    fail(key, bounds.describe() + ", got " + (name.find_first_of("aeiou") == 0 ? "an " : "a ") + name);
  }
  if (!bounds.contains(*value)) fail(key, bounds.describe() + ", got " + format_number(*value));
  return *value;
}

double TomlTable::number(std::string_view key, double fallback, Bounds bounds) const {
  const toml::node* n = node(key);
  return n ? to_number(key, *n, bounds) : fallback;
}

double TomlTable::required_number(std::string_view key, Bounds bounds) const {
  const toml::node* n = node(key);
  if (!n) fail(key, bounds.describe() + " (the key is required)");
  return to_number(key, *n, bounds);
}

std::optional<double> TomlTable::number_or_auto(std::string_view key, std::optional<double> fallback,
                                                Bounds bounds) const {
  const toml::node* n = node(key);
  if (!n) return fallback;
  if (n->is_string()) {
    if (n->as_string()->get() == "auto") return std::nullopt;
    fail(key, "\"auto\" or " + bounds.describe() + ", got \"" + n->as_string()->get() + "\"");
  }
  return to_number(key, *n, bounds);
}

std::int64_t TomlTable::integer(std::string_view key, std::int64_t fallback, std::int64_t lo,
                                std::int64_t hi) const {
  const toml::node* n = node(key);
  if (!n) return fallback;
  const std::string expected = "an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]";
  if (!n->is_integer()) fail(key, expected);
  const std::int64_t v = n->as_integer()->get();
  if (v < lo || v > hi) fail(key, expected + ", got " + std::to_string(v));
  return v;
}

bool TomlTable::boolean(std::string_view key, bool fallback) const {
  const toml::node* n = node(key);
  if (!n) return fallback;
  if (!n->is_boolean()) fail(key, "true or false");
  return n->as_boolean()->get();
}

std::string TomlTable::string(std::string_view key, std::string fallback) const {
  const toml::node* n = node(key);
  if (!n) return fallback;
  if (!n->is_string()) fail(key, "a string");
  return n->as_string()->get();
}

std::string TomlTable::choice(std::string_view key, std::string fallback,
                              const std::vector<std::string>& choices) const {
  const std::string v = string(key, std::move(fallback));
  for (const auto& c : choices)
    if (c == v) return v;
  std::string list;
  for (const auto& c : choices) list += (list.empty() ? "\"" : ", \"") + c + "\"";
  fail(key, "one of " + list + ", got \"" + v + "\"");
}

Eigen::Vector3d TomlTable::vector3(std::string_view key, Eigen::Vector3d fallback) const {
  const toml::node* n = node(key);
  if (!n) return fallback;
  const toml::array* a = n->as_array();
  if (!a || a->size() != 3) fail(key, "an array of 3 numbers");
  Eigen::Vector3d v;
  for (int k = 0; k < 3; ++k) {
    const toml::node& e = *a->get(k);
    if (e.is_floating_point())
      v[k] = e.as_floating_point()->get();
    else if (e.is_integer())
      v[k] = static_cast<double>(e.as_integer()->get());
    else
      fail(key, "an array of 3 numbers");
    if (!std::isfinite(v[k])) fail(key, "an array of 3 finite numbers");
  }
  return v;
}

Eigen::Vector3d TomlTable::required_vector3(std::string_view key) const {
  if (!has(key)) {
    used_.insert(std::string(key));
    fail(key, "an array of 3 numbers (the key is required)");
  }
  return vector3(key, Eigen::Vector3d::Zero());
}

std::vector<double> TomlTable::numbers(std::string_view key, Bounds bounds) const {
  const toml::node* n = node(key);
  if (!n) return {};
  const toml::array* a = n->as_array();
  if (!a) fail(key, "an array, each " + bounds.describe());
  std::vector<double> out;
  for (const auto& e : *a) {
    const auto v = e.value<double>();
    if (!v || !std::isfinite(*v) || !bounds.contains(*v)) {
      const auto line = e.source().begin.line;
      throw InputError(*file_ + (line > 0 ? ":" + std::to_string(line) : "") + ": key '" + prefix_ +
                       std::string(key) + "': expected an array, each " + bounds.describe());
    }
    out.push_back(*v);
  }
  return out;
}

bool TomlTable::is_array(std::string_view key) const {
  const toml::node* n = table_->get(key);
  return n && n->is_array();
}

std::vector<std::string> TomlTable::strings(std::string_view key) const {
  const toml::node* n = node(key);
  if (!n) return {};
  const toml::array* a = n->as_array();
  if (!a) fail(key, "an array of strings");
  std::vector<std::string> out;
  for (const auto& e : *a) {
    if (!e.is_string()) fail(key, "an array of strings");
    out.push_back(e.as_string()->get());
  }
  return out;
}

std::optional<TomlTable> TomlTable::table(std::string_view key) const {
  const toml::node* n = node(key);
  if (!n) return std::nullopt;
  if (!n->is_table()) fail(key, "a table [" + prefix_ + std::string(key) + "]");
  return TomlTable(*n->as_table(), file_, prefix_ + std::string(key) + ".");
}

std::vector<TomlTable> TomlTable::array_of_tables(std::string_view key) const {
  std::vector<TomlTable> out;
  const toml::node* n = node(key);
  if (!n) return out;
  const toml::array* a = n->as_array();
  if (!a) fail(key, "an array of tables [[" + prefix_ + std::string(key) + "]]");
  for (std::size_t k = 0; k < a->size(); ++k) {
    const toml::table* t = a->get(k)->as_table();
    if (!t) fail(key, "an array of tables [[" + prefix_ + std::string(key) + "]]");
    out.emplace_back(*t, file_, prefix_ + std::string(key) + "[" + std::to_string(k) + "].");
  }
  return out;
}

void TomlTable::finish() const {
  for (const auto& [k, v] : *table_) {
    const std::string_view key = k.str();
    if (!used_.contains(key)) {
      std::string line;
      if (v.source().begin.line > 0) line = ":" + std::to_string(v.source().begin.line);
      throw InputError(*file_ + line + ": unknown key '" + prefix_ + std::string(key) +
                       "' (check the spelling against the documented keys)");
    }
  }
}

TomlDocument TomlDocument::parse(std::string_view text, std::string name) {
  TomlDocument doc;
  doc.file_ = std::make_shared<const std::string>(name);
  try {
    doc.table_ = toml::parse(text, name);
  } catch (const toml::parse_error& e) {
    throw InputError(name + ":" + std::to_string(e.source().begin.line) +
                     ": not valid TOML: " + std::string(e.description()));
  }
  return doc;
}

TomlDocument TomlDocument::load(const std::filesystem::path& path) {
  check_input_file(path, "a TOML file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path.string() + ": cannot open the file");
  std::stringstream buffer;
  buffer << in.rdbuf();
  return parse(buffer.str(), path.string());
}

TomlTable TomlDocument::root() const { return TomlTable(table_, file_, ""); }

namespace {

void collect_leaves(const toml::table& table, const std::string& prefix,
                    std::map<std::string, std::string>& out) {
  for (const auto& [key, node] : table) {
    const std::string path = prefix + std::string(key.str());
    if (const auto* sub = node.as_table()) {
      collect_leaves(*sub, path + ".", out);
      continue;
    }
    std::ostringstream text;
    node.visit([&text](const auto& v) { text << v; });
    out[path] = text.str();
  }
}

}  // namespace

std::map<std::string, std::string> TomlDocument::leaves() const {
  std::map<std::string, std::string> out;
  collect_leaves(table_, "", out);
  return out;
}

TomlEditor TomlEditor::load(const std::filesystem::path& path) {
  TomlEditor e;
  e.table_ = TomlDocument::load(path).raw();
  return e;
}

bool TomlEditor::has_table(std::string_view name) const {
  return table_.get_as<toml::table>(name) != nullptr;
}

toml::table& TomlEditor::table(std::string_view name) {
  if (!has_table(name)) table_.insert_or_assign(name, toml::table{});
  return *table_.get_as<toml::table>(name);
}

void TomlEditor::set_number(std::string_view t, std::string_view key, double value) {
  table(t).insert_or_assign(key, value);
}

void TomlEditor::set_integer(std::string_view t, std::string_view key, std::int64_t value) {
  table(t).insert_or_assign(key, value);
}

void TomlEditor::set_bool(std::string_view t, std::string_view key, bool value) {
  table(t).insert_or_assign(key, value);
}

void TomlEditor::set_string(std::string_view t, std::string_view key, std::string_view value) {
  table(t).insert_or_assign(key, std::string(value));
}

void TomlEditor::erase_table(std::string_view name) { table_.erase(name); }

std::string TomlEditor::text() const {
  std::ostringstream out;
  out << toml::toml_formatter(table_);
  return out.str();
}

}  // namespace grainbridge
