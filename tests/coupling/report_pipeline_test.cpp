// analyze -> report through the executable and the library, on a synthetic fields file whose
// surface, interface and flow depth are known.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <numbers>
#include <string>
#include <tuple>
#include <vector>

#include "analysis/plane_fields.hpp"
#include "coarse_grain/fields/fields.hpp"
#include "common/error.hpp"
#include "common/hdf5.hpp"
#include "coupling/report/run_report.hpp"
#include "dem/io/snapshot_writer.hpp"
#include "dem/scene/scene.hpp"
#include "tests/coupling/liggghts_dump_writer.hpp"
#include "tests/png_image.hpp"

namespace fs = std::filesystem;
using namespace grainbridge;

namespace {

constexpr double d = 2.0e-3, spacing = 1.0e-3;
constexpr int nx = 160, ny = 160;
const double slope_deg = 32.0, depth = 9 * d;  // interface parallel to the surface, 9 d below it

struct Run {
  std::string output;
  int status = -1;
};

Run run(const std::string& arguments) {
  Run out;
  FILE* pipe = popen((std::string(GRAINBRIDGE_BINARY) + " " + arguments + " 2>&1").c_str(), "r");
  std::array<char, 4096> buffer{};
  while (fgets(buffer.data(), buffer.size(), pipe)) out.output += buffer.data();
  const int status = pclose(pipe);
  out.status = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return out;
}

// One scratch directory per test program, removed when it ends.
struct ScratchDirectory {
  fs::path dir = fs::temp_directory_path() / ("grainbridge_report_test_" + std::to_string(::getpid()));
  ScratchDirectory() { fs::create_directories(dir); }
  ~ScratchDirectory() { fs::remove_all(dir); }
};

fs::path scratch(const std::string& name) {
  static ScratchDirectory scratch_directory;
  return scratch_directory.dir / name;
}

// A tilted bed (solid fraction 0.6 with a 4-cell ramp) sheared parallel to its surface above an
// interface 9 d deep: gamma_dot / 2 grows linearly upwards from 10 omega on the interface. The lab
// frame sees (gamma_dot / 2) cos 2 theta of it.
struct TiltedBed {
  double slope_deg = 32.0;
  bool invariant = true, lab = true;  // which shear datasets the file holds
  double omega = 2 * std::numbers::pi * 20 / 60;
};

void write_fields(const fs::path& path, const TiltedBed& bed = {}) {
  std::vector<double> x(nx), y(ny), phi(nx * ny), gamma_dot(nx * ny), eps_lab(nx * ny);
  for (int i = 0; i < nx; ++i) x[i] = -0.08 + (i + 0.5) * spacing;
  for (int j = 0; j < ny; ++j) y[j] = -0.08 + (j + 0.5) * spacing;
  const double angle = bed.slope_deg * std::numbers::pi / 180.0;
  const double t = std::tan(angle), drop = depth / std::cos(angle);
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      const double s = t * x[i];
      const double half_rate = std::max(0.0, 10 * bed.omega * (1.0 + (y[j] - (s - drop)) / (2 * d)));
      phi[j * nx + i] = 0.6 * std::clamp(0.5 - (y[j] - s) / (4 * spacing), 0.0, 1.0);
      gamma_dot[j * nx + i] = 2 * half_rate;
      eps_lab[j * nx + i] = half_rate * std::cos(2 * angle);
    }
  const auto file = h5::File::create(path);
  const auto fields = file.create_group("fields");
  fields.create_group("grid").write("x", x);
  fields.group("grid").write("y", y);
  fields.write("solid_fraction", phi.data(), h5::Dims{ny, nx});
  if (bed.invariant) fields.write("shear_rate", gamma_dot.data(), h5::Dims{ny, nx});
  if (bed.lab) fields.write("shear_strain_rate_paper", eps_lab.data(), h5::Dims{ny, nx});
  fields.set_attribute("mean_diameter", d);
}

nlohmann::json read_json(const fs::path& path) {
  std::ifstream in(path);
  return nlohmann::json::parse(in);
}

}  // namespace

TEST(AnalyzeCommand, MeasuresAngleAndFlowDepthOfAKnownFieldsFile) {
  const auto fields = scratch("tilted.h5"), out = scratch("tilted.json");
  write_fields(fields);
  const auto result =
      run("analyze " + fields.string() + " --out " + out.string() + " --rpm 20 --surface-tension 0.073");
  ASSERT_EQ(result.status, 0) << result.output;
  const auto json = read_json(out);
  EXPECT_NEAR(json.at("repose_angle_deg").get<double>(), slope_deg, 0.1);
  EXPECT_NEAR(json.at("surface_slope_deg").get<double>(), slope_deg, 0.1);
  EXPECT_NEAR(json.at("h_max").get<double>(), depth, 0.1 * d);
  EXPECT_NEAR(json.at("h_max_d").get<double>(), depth / d, 0.1);
  EXPECT_GT(json.at("surface").size(), 100u);
  EXPECT_GT(json.at("interface").size(), 50u);
  EXPECT_EQ(json.at("flow_depth").at(0).size(), 2u);
  EXPECT_NEAR(json.at("C_E").get<double>(), 4.22,
              0.02);                        // d = 2 mm: r_p = 1 mm, close to the paper's 1.01 mm
  EXPECT_FALSE(json.contains("clusters"));  // no frames given
  // The threshold halved and doubled: the ramp crosses 5 omega 1 d lower and 20 omega 2 d higher in
  // y, cos(theta) of that along the interface normal.
  const auto& rows = json.at("interface_sensitivity");
  ASSERT_EQ(rows.size(), 3u);
  const double c = std::cos(slope_deg * std::numbers::pi / 180.0);
  EXPECT_NEAR(rows[0].at("h_max").get<double>(), depth + d * c, 0.1 * d);
  EXPECT_DOUBLE_EQ(rows[1].at("h_max").get<double>(), json.at("h_max").get<double>());
  EXPECT_NEAR(rows[2].at("h_max").get<double>(), depth - 2 * d * c, 0.1 * d);
}

// A run directory: the drum state comes from its scene as `run` reads it. The quick wet drum's
// [liquid] gives 0.0365 N/m and its [drum] 15 rpm and R = 0.04 m; nothing is given on the line.
TEST(AnalyzeCommand, ARunDirectoryTakesTheDrumStateFromItsScene) {
  const auto dir = scratch("run_directory");
  fs::create_directories(dir);
  write_fields(dir / "fields.h5");
  fs::copy_file(fs::path(GRAINBRIDGE_SOURCE_DIR) / "cases" / "drum_quick_wet.toml", dir / "resolved.toml",
                fs::copy_options::overwrite_existing);
  const auto out = scratch("run_directory.json");
  const auto result = run("analyze " + dir.string() + " --out " + out.string());
  ASSERT_EQ(result.status, 0) << result.output;
  const auto json = read_json(out);
  EXPECT_DOUBLE_EQ(json.at("omega_rpm").get<double>(), 15.0);
  EXPECT_DOUBLE_EQ(json.at("surface_tension").get<double>(), 0.0365);
  EXPECT_DOUBLE_EQ(json.at("drum").at("drum_radius").get<double>(), 0.04);
}

// In the lab frame the interface sits where (gamma_dot / 2) cos 2 theta = 10 omega: the ramp rises by
// 2 d (1 / cos 2 theta - 1) in y, the layer thins by that times cos theta. On a 45 degree slope the lab
// frame sees no shear at all.
TEST(AnalyzeCommand, LabFrameSeesTheShearTimesCosTwoTheta) {
  for (const double slope : {32.0, 45.0}) {
    const auto fields = scratch("frames.h5"), out = scratch("frames.json");
    write_fields(fields, {.slope_deg = slope});
    const auto invariant = run("analyze " + fields.string() + " --out " + out.string() + " --rpm 20");
    ASSERT_EQ(invariant.status, 0) << invariant.output;
    EXPECT_NEAR(read_json(out).at("h_max").get<double>(), depth, 0.1 * d) << slope;
    EXPECT_EQ(read_json(out).at("parameters").at("shear_frame"), "invariant");
    const auto lab =
        run("analyze " + fields.string() + " --out " + out.string() + " --rpm 20 --shear-frame lab");
    ASSERT_EQ(lab.status, 0) << lab.output;
    const auto json = read_json(out);
    EXPECT_EQ(json.at("parameters").at("shear_frame"), "lab");
    const double c = std::cos(2 * slope * std::numbers::pi / 180.0);
    if (slope == 45.0) {
      EXPECT_TRUE(json.at("interface").empty());
      EXPECT_EQ(json.at("h_max").get<double>(), 0.0);
    } else {
      EXPECT_NEAR(json.at("h_max").get<double>(),
                  depth - 2 * d * (1 / c - 1) * std::cos(slope * std::numbers::pi / 180.0), 0.1 * d);
    }
  }
  const auto fields = scratch("frames.h5"), out = scratch("frames.json");
  const auto bad =
      run("analyze " + fields.string() + " --out " + out.string() + " --rpm 20 --shear-frame lap");
  EXPECT_EQ(bad.status, 2) << bad.output;
  EXPECT_NE(bad.output.find("--shear-frame"), std::string::npos) << bad.output;
}

TEST(AnalyzeCommand, NamesTheMissingDatasetAndTheMissingRate) {
  const auto fields = scratch("no_shear.h5"), out = scratch("no_shear.json");
  write_fields(fields, {.invariant = false, .lab = false});
  const auto missing = run("analyze " + fields.string() + " --out " + out.string() + " --rpm 20");
  EXPECT_EQ(missing.status, 2);
  EXPECT_NE(missing.output.find("'shear_rate'"), std::string::npos) << missing.output;
  EXPECT_FALSE(fs::exists(out));
  const auto missing_lab =
      run("analyze " + fields.string() + " --out " + out.string() + " --rpm 20 --shear-frame lab");
  EXPECT_EQ(missing_lab.status, 2);
  EXPECT_NE(missing_lab.output.find("shear_strain_rate_paper"), std::string::npos) << missing_lab.output;
  for (const auto frame : {analysis::ShearFrame::invariant, analysis::ShearFrame::lab})
    EXPECT_THROW(analysis::read_plane_fields(fields, frame), InputError);

  const auto good = scratch("good.h5");
  write_fields(good);
  const auto no_rate = run("analyze " + good.string() + " --out " + out.string());
  EXPECT_EQ(no_rate.status, 2);
  EXPECT_NE(no_rate.output.find("--rpm"), std::string::npos) << no_rate.output;
}

TEST(ReportCommand, TabulatesRunsAndFitsThetaAgainstCE) {
  // Three analysis files on the line theta = 20 + 3 C_E.
  std::vector<std::string> files;
  for (int k = 0; k < 3; ++k) {
    const double c_e = 2.0 + k;
    const nlohmann::json analysis = {{"repose_angle_deg", 20 + 3 * c_e},
                                     {"h_max", 0.01 + 0.002 * k},
                                     {"h_max_d", 5.0 + k},
                                     {"C_E", c_e},
                                     {"Bo", 1.0},
                                     {"Fr", 0.1 * k},
                                     {"omega_rpm", 15.0},
                                     {"surface_tension", 0.073},
                                     {"alpha", 2.0 + 0.1 * k}};
    const auto path = scratch("run" + std::to_string(k) + ".json");
    std::ofstream(path) << analysis.dump();
    files.push_back(path.string());
  }
  const auto dir = scratch("report");
  const auto result = run("report " + files[0] + " " + files[1] + " " + files[2] + " --out " + dir.string() +
                          " --no-figures");
  ASSERT_EQ(result.status, 0) << result.output;
  const auto json = read_json(dir / "report.json");
  ASSERT_EQ(json.at("runs").size(), 3u);
  const auto& line = json.at("fits").at("theta_vs_C_E");
  EXPECT_NEAR(line.at("slope").get<double>(), 3.0, 1e-9);
  EXPECT_NEAR(line.at("intercept").get<double>(), 20.0, 1e-9);
  EXPECT_NEAR(json.at("fits").at("pearson_h_max_alpha").get<double>(), 1.0, 1e-9);
  std::ifstream csv(dir / "report.csv");
  std::string header;
  std::getline(csv, header);
  EXPECT_EQ(header, "run,omega_rpm,gamma,Fr,Bo,We,We_paper,C_E,theta,h_max,h_max_d,alpha");
}

TEST(ReportCommand, RejectsAFileThatIsNotAnAnalysis) {
  const auto path = scratch("not_analysis.json");
  std::ofstream(path) << R"({"h_max": 0.01})";
  const auto result = run("report " + path.string() + " --out " + scratch("bad_report").string());
  EXPECT_EQ(result.status, 2);
  EXPECT_NE(result.output.find("repose_angle_deg"), std::string::npos) << result.output;
}

// Inputs that would enter the fits as garbage are refused naming the file and key: a run given
// twice, values no drum analysis gives, a --fields file that is not one.
TEST(ReportCommand, RefusesRepeatedRunsImpossibleValuesAndABadFieldsFile) {
  const nlohmann::json good = {{"repose_angle_deg", 35.0},
                               {"h_max", 0.01},
                               {"h_max_d", 5.0},
                               {"omega_rpm", 15.0},
                               {"surface_tension", 0.073}};
  const auto write = [](const std::string& name, const nlohmann::json& j) {
    const auto path = scratch(name);
    std::ofstream(path) << j.dump();
    return path.string();
  };
  const std::string a = write("good_a.json", good),
                    out = " --no-figures --out " + scratch("refused").string();
  auto twice = run("report " + a + " " + a + out);
  EXPECT_EQ(twice.status, 2);
  EXPECT_NE(twice.output.find("given twice (runs 1 and 2)"), std::string::npos) << twice.output;
  auto steep = good;
  steep["repose_angle_deg"] = 1e300;
  auto impossible = run("report " + write("steep.json", steep) + out);
  EXPECT_EQ(impossible.status, 2);
  EXPECT_NE(impossible.output.find("key 'repose_angle_deg' = 1e+300: expected an angle in [0, 90] deg"),
            std::string::npos)
      << impossible.output;
  auto negative = good;
  negative["surface_tension"] = -1.0;
  EXPECT_NE(run("report " + write("negative.json", negative) + out).output.find("key 'surface_tension' = -1"),
            std::string::npos);
  const auto junk = scratch("junk_fields.h5");
  std::ofstream(junk) << "junk";
  auto fields =
      run("report " + a + " --out " + scratch("refused_fields").string() + " --fields " + junk.string());
  EXPECT_EQ(fields.status, 2) << fields.output;
  EXPECT_FALSE(fs::exists(scratch("refused_fields") / "report.json"));
}

// The eps_dot_s map is drawn over (x, y): fields of xyz or of a line had died in the figure script
// with a traceback, and report had exited 0 with "figures skipped".
TEST(ReportCommand, RefusesAFieldsFileThatIsNotXy) {
  const nlohmann::json analysis = {{"repose_angle_deg", 35.0},
                                   {"h_max", 0.01},
                                   {"h_max_d", 5.0},
                                   {"omega_rpm", 15.0},
                                   {"surface_tension", 0.073}};
  const auto a = scratch("not_xy_analysis.json");
  std::ofstream(a) << analysis.dump();
  for (const auto& [coordinates, n, dimensions] :
       {std::tuple{"xyz", std::array{4, 4, 4}, 3}, std::tuple{"line", std::array{8, 1, 1}, 1}}) {
    coarse_grain::Fields fields;
    fields.grid.n = n;
    fields.grid.spacing = Vec3::Constant(d);
    fields.grid.resolved_dimensions = dimensions;
    fields.labels["coordinates"] = coordinates;
    fields.parameters["mean_diameter"] = d;
    fields.arrays["shear_rate"].values.assign(fields.grid.size(), 1.0);
    const auto path = scratch(std::string(coordinates) + "_fields.h5");
    coarse_grain::write_fields(fields, path);
    const auto out = scratch(std::string("refused_") + coordinates);
    const auto refused =
        run("report " + a.string() + " --out " + out.string() + " --fields " + path.string());
    EXPECT_EQ(refused.status, 2) << refused.output;
    EXPECT_NE(refused.output.find("option --fields: " + path.string() + " holds " + coordinates + " fields"),
              std::string::npos)
        << refused.output;
    EXPECT_FALSE(fs::exists(out / "report.json"));
  }
}

TEST(ReportCommand, DrawsThePapersFiguresOrSaysWhyNot) {
  const auto fields = scratch("figure_fields.h5"), analysis = scratch("figure_analysis.json");
  write_fields(fields);
  ASSERT_EQ(
      run("analyze " + fields.string() + " --out " + analysis.string() + " --rpm 20 --surface-tension 0.073")
          .status,
      0);
  const auto without = scratch("report_without_python");
  const auto skipped =
      run("report " + analysis.string() + " --out " + without.string() + " --python /nonexistent/python3");
  EXPECT_EQ(skipped.status, 0) << skipped.output;
  EXPECT_NE(skipped.output.find("figures skipped"), std::string::npos) << skipped.output;
  EXPECT_TRUE(fs::exists(without / "report.csv"));

  // matplotlib is a test dependency (the CI installs it): the figures must be drawn, and drawn.
  const auto with = scratch("report_with_figures");
  const auto drawn =
      run("report " + analysis.string() + " --out " + with.string() + " --fields " + fields.string());
  ASSERT_EQ(drawn.status, 0) << drawn.output;
  EXPECT_EQ(drawn.output.find("figures skipped"), std::string::npos) << drawn.output;
  for (const char* png : {"surface_profiles.png", "theta_vs_C_E.png", "flow_depth.png", "eps_field.png"})
    EXPECT_TRUE(png_image::is_drawing(with / png)) << png << "\n" << drawn.output;
}

namespace {

// 99 frames of steady flow without contacts, then one frame where chains of particles with
// strong contacts move with a common fluctuation: the planted clusters.
void write_snapshots(const fs::path& path, const std::vector<int>& chain_sizes) {
  const Vec3 flow(0.05, 0.02, 0.0);
  const double t = std::tan(slope_deg * std::numbers::pi / 180.0);
  Frame frame;
  for (std::size_t c = 0; c < chain_sizes.size(); ++c)
    for (int k = 0; k < chain_sizes[c]; ++k) {
      const double x = -0.06 + 0.005 * static_cast<double>(c) + 0.0004 * k;
      frame.id.push_back(static_cast<std::int64_t>(frame.id.size()));
      frame.position.push_back(Vec3(x, t * x - 3 * d, 0.01));
      frame.velocity.push_back(flow);
      frame.angular_velocity.push_back(Vec3::Zero());
      frame.force.push_back(Vec3::Zero());
      frame.radius.push_back(0.5 * d);
      frame.mass.push_back(1e-5);
    }
  dem::SnapshotWriter writer(path, "", false);
  for (int step = 0; step < 99; ++step) {
    frame.step = step, frame.time = 1e-3 * step;
    writer.write(frame);
  }
  std::int64_t first = 0;
  for (std::size_t c = 0; c < chain_sizes.size(); ++c) {
    const double angle = 2.0 * static_cast<double>(c);  // radians: neighbouring chains differ
    for (int k = 0; k < chain_sizes[c]; ++k) {
      frame.velocity[first + k] = flow + 0.05 * Vec3(std::cos(angle), std::sin(angle), 0.0);
      if (k == 0) continue;
      frame.contacts.pairs.push_back({first + k - 1, first + k});
      frame.contacts.branch.push_back(Vec3(-0.0004, 0.0, 0.0));
      frame.contacts.force_normal.push_back(Vec3(0.0, 20 * 0.073 * 0.5 * d, 0.0));  // 20 gamma r_p
      frame.contacts.force_tangential.push_back(Vec3::Zero());
      frame.contacts.force_capillary.push_back(Vec3::Zero());
      frame.contacts.bridge.push_back(1);
    }
    first += chain_sizes[c];
  }
  frame.step = 99, frame.time = 0.099;
  writer.write(frame);
}

}  // namespace

TEST(AnalyzeCommand, FindsThePlantedClustersInSnapshotsAndFitsTheirSizes) {
  const std::vector<int> planted{2, 2, 2, 2, 2, 2, 2, 2, 2, 3, 3, 3, 3, 3, 4, 4, 5, 6, 8, 11};
  const auto fields = scratch("cluster_fields.h5"), snapshots = scratch("snapshots.h5"),
             out = scratch("clusters.json");
  write_fields(fields);
  write_snapshots(snapshots, planted);
  const auto result = run("analyze " + fields.string() + " --out " + out.string() +
                          " --rpm 20 --surface-tension 0.073 --frames " + snapshots.string());
  ASSERT_EQ(result.status, 0) << result.output;
  const auto json = read_json(out);
  auto sizes = json.at("clusters").at("sizes").get<std::vector<int>>();
  std::sort(sizes.begin(), sizes.end());
  EXPECT_EQ(sizes, planted);
  EXPECT_EQ(json.at("clusters").at("frames_averaged").get<int>(), 100);
  EXPECT_NEAR(json.at("clusters").at("mean_depth_below_surface").get<double>(), 3 * d, 1e-9);
  // |eps| is largest at the surface in these fields, so there is no plug: the shear band (above half
  // the column maximum) reaches the surface and holds every cluster.
  EXPECT_EQ(json.at("clusters").at("in_shear_band_fraction").get<double>(), 1.0);
  ASSERT_FALSE(json.at("alpha").is_null());
  EXPECT_LT(json.at("alpha_interval").at(0).get<double>(), json.at("alpha").get<double>());
  EXPECT_GT(json.at("alpha_interval").at(1).get<double>(), json.at("alpha").get<double>());
}

namespace {

// A square lattice of particles (spacing d, one layer) filling the drum section below a 30 degree
// surface, sheared at eps_dot_s = 40 omega above an interface 6 d (normal) below the surface.
Frame lattice_bed(double omega) {
  const double t = std::tan(30.0 * std::numbers::pi / 180.0),
               drop = 6 * d / std::cos(30.0 * std::numbers::pi / 180.0);
  Frame frame;
  for (int i = -30; i <= 30; ++i)
    for (int j = -40; j <= 40; ++j) {
      const double x = i * d, y = j * d;
      if (y > t * x) continue;
      const double above_interface = std::max(0.0, y - (t * x - drop));
      frame.id.push_back(static_cast<std::int64_t>(frame.id.size()));
      frame.position.push_back(Vec3(x, y, 0.5 * d));
      frame.velocity.push_back(Vec3(80 * omega * above_interface, 0.0, 0.0));  // eps_dot_s = 40 omega
      frame.angular_velocity.push_back(Vec3::Zero());
      frame.force.push_back(Vec3::Zero());
      frame.radius.push_back(0.5 * d);
      frame.mass.push_back(2460 * std::numbers::pi / 6 * d * d * d);
    }
  return frame;
}

void write_lattice_bed(const fs::path& path, double omega, const std::string& scene_toml = "") {
  Frame frame = lattice_bed(omega);
  dem::SnapshotWriter writer(path, scene_toml, false);
  for (int step = 0; step < 3; ++step) {
    frame.step = step, frame.time = 0.01 * step;
    writer.write(frame);
  }
}

}  // namespace

TEST(AnalyzeCommand, CoarseGrainsSnapshotsItselfAndSaysWhyThereAreNoClusters) {
  const auto snapshots = scratch("lattice.h5"), out = scratch("lattice.json");
  write_lattice_bed(snapshots, 2 * std::numbers::pi * 20 / 60);
  const auto result =
      run("analyze " + snapshots.string() + " --out " + out.string() + " --rpm 20 --surface-tension 0.073");
  ASSERT_EQ(result.status, 0) << result.output;
  const auto json = read_json(out);
  EXPECT_NEAR(json.at("surface_slope_deg").get<double>(), 30.0,
              1.0);  // a staircase of particles, not a plane
  // The maximum of local slopes over +-2.5 d picks up the staircase of 1 d lattice steps.
  EXPECT_GE(json.at("repose_angle_deg").get<double>(), json.at("surface_slope_deg").get<double>());
  EXPECT_LT(json.at("repose_angle_deg").get<double>(), 30.0 + 4.0);
  EXPECT_NEAR(json.at("h_max_d").get<double>(), 6.5, 1.5);  // smoothing by w = 0.58 d widens the layer
  EXPECT_TRUE(json.contains("clusters_skipped"));           // three frames, no contacts
}

// A snapshots.h5 given itself: the drum state comes from the scene it records, as a run directory's
// from its resolved.toml. The quick wet drum's gives 15 rpm, 0.0365 N/m and R = 0.04 m.
TEST(AnalyzeCommand, ASnapshotsFileTakesTheDrumStateFromTheSceneItRecords) {
  const auto snapshots = scratch("recorded.h5"), out = scratch("recorded.json");
  const auto scene = dem::parse_scene(fs::path(GRAINBRIDGE_SOURCE_DIR) / "cases" / "drum_quick_wet.toml");
  write_lattice_bed(snapshots, 2 * std::numbers::pi * 15 / 60, dem::resolved_toml(scene));
  const auto result = run("analyze " + snapshots.string() + " --out " + out.string());
  ASSERT_EQ(result.status, 0) << result.output;
  const auto json = read_json(out);
  EXPECT_DOUBLE_EQ(json.at("omega_rpm").get<double>(), 15.0);
  EXPECT_DOUBLE_EQ(json.at("surface_tension").get<double>(), 0.0365);
  EXPECT_DOUBLE_EQ(json.at("drum").at("drum_radius").get<double>(), 0.04);
  const auto given = run("analyze " + snapshots.string() + " --out " + out.string() + " --rpm 20");
  ASSERT_EQ(given.status, 0) << given.output;
  EXPECT_DOUBLE_EQ(read_json(out).at("omega_rpm").get<double>(), 20.0);  // an option given wins
}

namespace {

// The lattice bed of write_lattice_bed, its last frame with three chains of neighbours at rest under
// the flowing layer pressed together and kicked, each its own way: clusters of 2, 3 and 4.
void write_lattice_bed_with_chains(const fs::path& path, double omega) {
  Frame frame = lattice_bed(omega);
  dem::SnapshotWriter writer(path, "", false);
  for (int step = 0; step < 3; ++step) {
    frame.step = step, frame.time = 0.01 * step;
    if (step == 2)
      for (const auto& [first, size, angle] : {std::tuple{0, 2, 0.0}, {4, 3, 2.0}, {9, 4, 4.0}})
        for (int p = first; p < first + size; ++p) {  // consecutive ids: one column, from its foot up
          frame.velocity[p] += 0.05 * Vec3(std::cos(angle), std::sin(angle), 0.0);
          if (p == first) continue;
          frame.contacts.pairs.push_back({p - 1, p});
          frame.contacts.branch.push_back(Vec3(0.0, -d, 0.0));
          frame.contacts.force_normal.push_back(Vec3(0.0, 20 * 0.073 * 0.5 * d, 0.0));  // 20 gamma r_p
          frame.contacts.force_tangential.push_back(Vec3::Zero());
          frame.contacts.force_capillary.push_back(Vec3::Zero());
          frame.contacts.bridge.push_back(1);
        }
    writer.write(frame);
  }
}

}  // namespace

// Snapshots analysed by themselves are visited once for the mean fields, the per-frame angles and
// the clusters' mean velocity; the same frames named by --frames in another file are visited apart
// from the mean fields. Both give the same analysis.
TEST(AnalyzeCommand, SnapshotsAloneGiveTheAnalysisOfTheSameFramesGivenApart) {
  const auto snapshots = scratch("chains.h5"), copy = scratch("chains_copy.h5");
  write_lattice_bed_with_chains(snapshots, 2 * std::numbers::pi * 20 / 60);
  fs::copy_file(snapshots, copy, fs::copy_options::overwrite_existing);
  const std::string options = " --rpm 20 --surface-tension 0.073 --min-frames 3 --out ";
  const auto alone = scratch("chains_alone.json"), apart = scratch("chains_apart.json");
  const auto by_itself = run("analyze " + snapshots.string() + options + alone.string());
  ASSERT_EQ(by_itself.status, 0) << by_itself.output;
  const auto with_frames =
      run("analyze " + snapshots.string() + " --frames " + copy.string() + options + apart.string());
  ASSERT_EQ(with_frames.status, 0) << with_frames.output;
  const auto json = read_json(alone);
  ASSERT_TRUE(json.contains("clusters")) << json.value("clusters_skipped", "");
  auto sizes = json.at("clusters").at("sizes").get<std::vector<int>>();
  std::sort(sizes.begin(), sizes.end());
  EXPECT_EQ(sizes, (std::vector<int>{2, 3, 4}));
  EXPECT_EQ(json.at("frame_angles").at("time").size(), 3u);
  EXPECT_EQ(json, read_json(apart));
}

// A LIGGGHTS 3.8 dump holds steps, not times: --time-step turns them into times for --from, and
// every frame's own surface gives the per-frame angles (here the same bed three times: no spread).
// (test::write_liggghts writes one frame; three go into one dump file, as LIGGGHTS appends them.)
TEST(AnalyzeCommand, MeasuresEveryFramesAnglesAndTakesDumpTimesFromTheTimeStep) {
  const auto dump = scratch("lattice.dump"), out = scratch("lattice_frames.json");
  Frame frame = lattice_bed(2 * std::numbers::pi * 20 / 60);
  {
    std::ofstream all(dump);
    for (const std::int64_t step : {0, 1000, 2000}) {
      frame.step = step;
      test::write_liggghts(frame, scratch("one.dump"), scratch("one.pairs"));
      all << std::ifstream(scratch("one.dump")).rdbuf();
    }
  }
  const auto result =
      run("analyze " + dump.string() + " --format liggghts --time-step 1e-5 --from 0.01 --out " +
          out.string() + " --rpm 20 --surface-tension 0");
  ASSERT_EQ(result.status, 0) << result.output;
  const auto json = read_json(out);
  const auto& frames = json.at("frame_angles");
  ASSERT_EQ(frames.at("time").size(), 2u);  // steps 1000 and 2000: 0.01 s and 0.02 s
  EXPECT_NEAR(frames.at("time").at(0).get<double>(), 0.01, 1e-12);
  for (const auto& slope : frames.at("surface_slope_deg")) EXPECT_NEAR(slope.get<double>(), 30.0, 1.0);
  const auto& stats = frames.at("statistics").at("surface_slope_deg");
  EXPECT_NEAR(stats.at("mean").get<double>(), json.at("surface_slope_deg").get<double>(), 1e-9);
  EXPECT_NEAR(stats.at("standard_deviation").get<double>(), 0.0, 1e-9);
  EXPECT_NEAR(json.at("straight_slope_deg").get<double>(), 30.0, 1.0);
  // The bed under the sheared layer is at rest while the drum turns at 20 rpm: it slips.
  EXPECT_EQ(json.at("flow_mode").at("mode"), "slipping") << json.at("flow_mode").dump();
  EXPECT_LT(json.at("flow_mode").at("solid_body_ratio").get<double>(), 1e-3);  // the kernel tail of the layer
}
