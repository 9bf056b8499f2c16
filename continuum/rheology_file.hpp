#pragma once
// The rheology file (docs/continuum.md, "Rheology file"): the
// rheology, the layer closure and the drum it describes, plus the theta-vs-C_E fit. Every key is
// checked; unknown keys and bad values are InputError with file:line: key.
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "common/toml_input.hpp"
#include "continuum/drum_layer_model.hpp"

namespace grainbridge::continuum {

// theta = intercept + slope C_E, C_E = Bo^(1/2) + lambda Fr.
struct ThetaFit {
  double intercept_deg = 0.0;
  double slope_deg = 0.0;  // per unit C_E
  double lambda = 12.0;
  double theta_deg(double C_E) const { return intercept_deg + slope_deg * C_E; }
};

// [drum] fill_fraction, and every option that gives one (predict's, calibrate's): above one half
// the flat-surface layer model has a critical point.
inline constexpr Bounds fill_fraction_bounds{0.0, 0.5, true, false};

struct RheologyFile {
  LayerProblem problem;  // everything but omega, surface tension and theta
  std::optional<ThetaFit> theta_fit;
  std::string model;  // the [rheology] model name as written
};

RheologyFile read_rheology_file(const std::filesystem::path& path);
RheologyFile parse_rheology_file(std::string_view text, std::string name);

// Comments the writer puts in the file: `header` lines at the top, and one per table ("drum") or
// key ("rheology.mu_s"), written after it on its line.
struct RheologyFileNotes {
  std::vector<std::string> header;
  std::map<std::string, std::string, std::less<>> comments;
};

// The file as read_rheology_file reads it back, every key written out: numbers in the shortest
// form that reads back to the same double, so parse_rheology_file(rheology_file_text(f)) == f.
std::string rheology_file_text(const RheologyFile& file, const RheologyFileNotes& notes = {});

}  // namespace grainbridge::continuum
