#pragma once
// Checked reading of TOML input files (scenes, rheology files, coarse-graining tables).
// Every error names the file, the line, the dotted key and what was expected; keys that no
// reader asked for are reported by finish(), so a typo never silently falls back to a default.
#include <toml++/toml.h>

#include <Eigen/Core>
#include <cstdint>
#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <string_view>
#include <vector>

namespace grainbridge {

// A number as error messages print it (6 significant digits: "0.001", "1e+300", "nan").
std::string format_number(double x);

// An interval of allowed values, with the words used in error messages.
struct Bounds {
  double lo = -std::numeric_limits<double>::infinity();
  double hi = std::numeric_limits<double>::infinity();
  bool lo_open = false;
  bool hi_open = false;
  bool contains(double x) const;
  std::string describe() const;
  static Bounds any() { return {}; }
  static Bounds positive() { return {0.0, std::numeric_limits<double>::infinity(), true, false}; }
  static Bounds non_negative() { return {0.0, std::numeric_limits<double>::infinity(), false, false}; }
  static Bounds closed(double lo, double hi) { return {lo, hi, false, false}; }
  static Bounds open(double lo, double hi) { return {lo, hi, true, true}; }
  static Bounds open_closed(double lo, double hi) { return {lo, hi, true, false}; }
};

class TomlTable {
 public:
  TomlTable(const toml::table& table, std::shared_ptr<const std::string> file, std::string prefix);

  bool has(std::string_view key) const;
  double number(std::string_view key, double fallback, Bounds bounds = Bounds::any()) const;
  double required_number(std::string_view key, Bounds bounds = Bounds::any()) const;
  std::int64_t integer(std::string_view key, std::int64_t fallback, std::int64_t lo, std::int64_t hi) const;
  bool boolean(std::string_view key, bool fallback) const;
  std::string string(std::string_view key, std::string fallback) const;
  // A string that must be one of `choices`.
  std::string choice(std::string_view key, std::string fallback,
                     const std::vector<std::string>& choices) const;
  Eigen::Vector3d vector3(std::string_view key, Eigen::Vector3d fallback) const;
  Eigen::Vector3d required_vector3(std::string_view key) const;
  // An array of numbers, each within `bounds`; empty when the key is absent.
  std::vector<double> numbers(std::string_view key, Bounds bounds = Bounds::any()) const;
  bool is_array(std::string_view key) const;
  // An array of strings; empty when the key is absent.
  std::vector<std::string> strings(std::string_view key) const;
  // "auto" or a number: returns nullopt for "auto".
  std::optional<double> number_or_auto(std::string_view key, std::optional<double> fallback,
                                       Bounds bounds) const;

  std::optional<TomlTable> table(std::string_view key) const;
  std::vector<TomlTable> array_of_tables(std::string_view key) const;

  // Throws InputError for every key present in this table that was never read.
  void finish() const;

  [[noreturn]] void fail(std::string_view key, std::string_view expected) const;
  std::string where(std::string_view key) const;  // "file:line: key 'a.b'"
  const std::string& file() const { return *file_; }

 private:
  const toml::node* node(std::string_view key) const;
  double to_number(std::string_view key, const toml::node& n, Bounds bounds) const;

  const toml::table* table_;
  std::shared_ptr<const std::string> file_;
  std::string prefix_;
  mutable std::set<std::string, std::less<>> used_;
};

// A parsed TOML file that owns its data; root() reads its top-level table.
class TomlDocument {
 public:
  static TomlDocument load(const std::filesystem::path& path);  // InputError on syntax errors
  static TomlDocument parse(std::string_view text, std::string name);
  TomlTable root() const;
  const toml::table& raw() const { return table_; }
  // Every value that is not a table, as "table.key" -> its TOML text; arrays (also arrays of
  // tables) are single values.
  std::map<std::string, std::string> leaves() const;

 private:
  toml::table table_;
  std::shared_ptr<const std::string> file_;
};

// A TOML file rewritten with some values replaced (the pipeline's derived scenes). Code outside
// common/ changes TOML only through this; it reads TOML only through TomlDocument.
class TomlEditor {
 public:
  static TomlEditor load(const std::filesystem::path& path);  // InputError on syntax errors

  bool has_table(std::string_view table) const;
  // table.key = value, creating the table when it is missing.
  void set_number(std::string_view table, std::string_view key, double value);
  void set_integer(std::string_view table, std::string_view key, std::int64_t value);
  void set_bool(std::string_view table, std::string_view key, bool value);
  void set_string(std::string_view table, std::string_view key, std::string_view value);
  void erase_table(std::string_view table);
  std::string text() const;  // TOML

 private:
  toml::table& table(std::string_view name);
  toml::table table_;
};

}  // namespace grainbridge
