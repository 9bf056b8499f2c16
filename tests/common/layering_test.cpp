// The module layering of README.md, "Layout", read from the sources: each folder includes only the
// folders below it, so coarse-graining and analysis run on other codes' output without the DEM, and
// the continuum model runs from a parameter file alone. TOML is parsed and edited in one place,
// common/toml_input: every scene, spec and rheology file gets the same checked errors.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <set>
#include <string>

namespace fs = std::filesystem;

namespace {

const std::map<std::string, std::set<std::string>> allowed = {
    {"common", {"common"}},
    {"dem", {"common", "dem"}},
    {"coarse_grain", {"common", "coarse_grain"}},
    {"analysis", {"common", "coarse_grain", "analysis"}},
    {"continuum", {"common", "continuum"}},
    {"coupling", {"common", "dem", "coarse_grain", "analysis", "continuum", "coupling"}},
    {"app", {"common", "dem", "coarse_grain", "analysis", "continuum", "coupling", "app"}},
};

// The project folder a quoted include names, or "" for a system or library header.
std::string included_module(const std::string& path) {
  const auto slash = path.find('/');
  if (slash == std::string::npos) return "";
  const std::string head = path.substr(0, slash);
  return allowed.count(head) ? head : "";
}

}  // namespace

TEST(Layering, EveryModuleIncludesOnlyTheModulesBelowIt) {
  const fs::path root = GRAINBRIDGE_SOURCE_DIR;
  const std::regex include_line(R"re(^\s*#\s*include\s+"([^"]+)")re");
  const std::regex toml_include(R"re(^\s*#\s*include\s+<toml\+\+/)re");
  std::size_t files = 0;
  for (const auto& [module, may_use] : allowed) {
    ASSERT_TRUE(fs::is_directory(root / module)) << module;
    for (const auto& entry : fs::recursive_directory_iterator(root / module)) {
      const auto ext = entry.path().extension();
      if (ext != ".cpp" && ext != ".hpp") continue;
      ++files;
      std::ifstream in(entry.path());
      std::string line;
      std::smatch m;
      const std::string name = fs::relative(entry.path(), root).string();
      const bool toml_owner = name.rfind("common/toml_input.", 0) == 0;
      while (std::getline(in, line)) {
        EXPECT_TRUE(toml_owner || !std::regex_search(line, toml_include))
            << name << " includes toml++ directly";
        if (std::regex_search(line, m, include_line)) {
          const std::string used = included_module(m[1]);
          EXPECT_TRUE(used.empty() || may_use.count(used))
              << fs::relative(entry.path(), root).string() << " includes " << m[1] << ": " << module
              << " may not use " << used;
        }
      }
    }
  }
  EXPECT_GT(files, 150u);
}
