#include "dem/io/vtk_writer.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <vtkDataArray.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPolyData.h>
#include <vtkXMLPolyDataReader.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>

#include "tests/dem/snapshot_test_frames.hpp"

namespace grainbridge {
namespace {

namespace fs = std::filesystem;

fs::path fresh_dir(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("grainbridge_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  return dir;
}

// The file= entries of a .pvd, in order; also checks each DataSet names a timestep.
std::vector<std::string> pvd_files(const fs::path& pvd) {
  std::ifstream in(pvd);
  std::stringstream text;
  text << in.rdbuf();
  const std::string xml = text.str();
  EXPECT_NE(xml.find("<VTKFile type=\"Collection\""), std::string::npos);
  EXPECT_NE(xml.find("</VTKFile>"), std::string::npos);
  std::vector<std::string> files;
  static const std::regex dataset(R"re(<DataSet timestep="[-0-9.e+]+" group="" part="0" file="([^"]+)"/>)re");
  for (auto it = std::sregex_iterator(xml.begin(), xml.end(), dataset); it != std::sregex_iterator(); ++it)
    files.push_back((*it)[1].str());
  return files;
}

vtkSmartPointer<vtkPolyData> read_vtp(const fs::path& path) {
  vtkNew<vtkXMLPolyDataReader> reader;
  reader->SetFileName(path.c_str());
  reader->Update();
  return reader->GetOutput();
}

void expect_vectors(vtkPolyData* poly, const char* name, const std::vector<Vec3>& expected) {
  vtkDataArray* a = poly->GetPointData()->GetArray(name);
  ASSERT_NE(a, nullptr) << name;
  ASSERT_EQ(a->GetNumberOfComponents(), 3);
  ASSERT_EQ(a->GetNumberOfTuples(), static_cast<vtkIdType>(expected.size()));
  for (std::size_t i = 0; i < expected.size(); ++i)
    for (int d = 0; d < 3; ++d)
      EXPECT_EQ(a->GetComponent(static_cast<vtkIdType>(i), d), expected[i][d]) << name;
}

TEST(VtkSeriesWriter, ParticleArraysReadBackExactly) {
  const fs::path dir = fresh_dir("vtk_arrays");
  const Frame frame = test::test_frame(7, 30);
  dem::VtkSeriesWriter(dir, false).write(frame, std::nullopt);
  const auto files = pvd_files(dir / "particles.pvd");
  ASSERT_EQ(files, std::vector<std::string>{"vtk/particles_000000007.vtp"});
  const auto poly = read_vtp(dir / files[0]);
  ASSERT_EQ(poly->GetNumberOfPoints(), 30);
  for (vtkIdType i = 0; i < 30; ++i) {
    double x[3];
    poly->GetPoint(i, x);
    EXPECT_EQ(Vec3(x[0], x[1], x[2]), frame.position[static_cast<std::size_t>(i)]);
    EXPECT_EQ(poly->GetPointData()->GetArray("radius")->GetTuple1(i),
              frame.radius[static_cast<std::size_t>(i)]);
    EXPECT_EQ(poly->GetPointData()->GetArray("id")->GetTuple1(i),
              static_cast<double>(frame.id[static_cast<std::size_t>(i)]));
  }
  EXPECT_EQ(poly->GetNumberOfVerts(), 30);
  expect_vectors(poly, "velocity", frame.velocity);
  expect_vectors(poly, "angular_velocity", frame.angular_velocity);
  expect_vectors(poly, "force", frame.force);
}

TEST(VtkSeriesWriter, FilesAreBinaryCompressedAppended) {
  const fs::path dir = fresh_dir("vtk_binary");
  dem::VtkSeriesWriter(dir, false).write(test::test_frame(1, 10), std::nullopt);
  std::ifstream in(dir / "vtk/particles_000000001.vtp", std::ios::binary);
  std::stringstream text;
  text << in.rdbuf();
  EXPECT_NE(text.str().find("compressor=\"vtkZLibDataCompressor\""), std::string::npos);
  EXPECT_NE(text.str().find("<AppendedData encoding=\"raw\">"), std::string::npos);
}

TEST(VtkSeriesWriter, DrumMantleAndLiftersSitAtTheDrumRadiusAndAngle) {
  const fs::path dir = fresh_dir("vtk_drum");
  dem::DrumGeometry drum{
      .radius = 0.1, .depth = 0.03, .lifters = 4, .lifter_diameter = 0.01, .angle = 0.3, .end_plates = true};
  dem::VtkSeriesWriter(dir, false).write(test::test_frame(2, 5), drum);
  ASSERT_EQ(pvd_files(dir / "drum.pvd"), std::vector<std::string>{"vtk/drum_000000002.vtp"});
  const auto poly = read_vtp(dir / "vtk/drum_000000002.vtp");
  ASSERT_GT(poly->GetNumberOfPoints(), 0);
  // Every point lies on the mantle (rho = R) or on one of the four lifter circles (radius d/2 about
  // centres on the mantle at -pi/2 + angle + k pi/2), at z = 0 or z = depth.
  int on_first_lifter = 0;
  const auto lifter_centre = [](int k) {
    const double phi = -0.5 * std::numbers::pi + 0.3 + k * 0.5 * std::numbers::pi;
    return Vec3(0.1 * std::cos(phi), 0.1 * std::sin(phi), 0.0);
  };
  for (vtkIdType i = 0; i < poly->GetNumberOfPoints(); ++i) {
    double x[3];
    poly->GetPoint(i, x);
    const bool on_mantle = std::abs(std::hypot(x[0], x[1]) - 0.1) < 1e-12;
    bool on_lifter = false;
    for (int k = 0; k < 4; ++k) {
      const bool here =
          std::abs(std::hypot(x[0] - lifter_centre(k).x(), x[1] - lifter_centre(k).y()) - 0.005) < 1e-12;
      on_lifter = on_lifter || here;
      if (here && k == 0) ++on_first_lifter;
    }
    EXPECT_TRUE(on_mantle || on_lifter) << "point " << i << " at (" << x[0] << ", " << x[1] << ")";
    EXPECT_TRUE(x[2] == 0.0 || x[2] == 0.03);
  }
  EXPECT_GE(on_first_lifter, 24);
  EXPECT_EQ(poly->GetNumberOfLines(), 2);  // the two end-plate outlines
}

// The entries and the files of steps after the one resumed from go; so does a file no index lists
// (a crash between writing a frame and its index).
TEST(VtkSeriesWriter, AppendDropsTheFramesAfterTheResumeStep) {
  const fs::path dir = fresh_dir("vtk_append");
  {
    dem::VtkSeriesWriter writer(dir, false);
    for (int s = 0; s < 4; ++s)
      writer.write(test::test_frame(s * 100000, 3), std::nullopt);  // t = 0, 1, 2, 3 s
  }
  std::ofstream(dir / "vtk" / "particles_000400000.vtp") << "unlisted";
  std::ofstream(dir / "vtk" / "notes.txt") << "not a frame";
  dem::VtkSeriesWriter(dir, true, 150000).write(test::test_frame(200001, 3), std::nullopt);
  const std::vector<std::string> kept = {"vtk/particles_000000000.vtp", "vtk/particles_000100000.vtp",
                                         "vtk/particles_000200001.vtp"};
  EXPECT_THAT(pvd_files(dir / "particles.pvd"), testing::ElementsAreArray(kept));
  std::vector<std::string> on_disk;
  for (const auto& e : fs::directory_iterator(dir / "vtk"))
    on_disk.push_back("vtk/" + e.path().filename().string());
  std::sort(on_disk.begin(), on_disk.end());
  EXPECT_THAT(on_disk, testing::ElementsAre("vtk/notes.txt", kept[0], kept[1], kept[2]));
}

}  // namespace
}  // namespace grainbridge
