#include "dem/io/vtk_writer.hpp"

#include <vtkCellArray.h>
#include <vtkDoubleArray.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkTypeInt64Array.h>
#include <vtkXMLPolyDataWriter.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <numbers>
#include <regex>
#include <sstream>
#include <vector>

#include "common/atomic_file.hpp"
#include "common/error.hpp"

namespace grainbridge::dem {

namespace fs = std::filesystem;

namespace {

constexpr int mantle_segments = 180;
constexpr int lifter_segments = 24;

struct SeriesEntry {
  double time;
  std::string file;  // relative to the output directory
};

// The step in a frame file's name (numbered() below), or -1 for a name that is not one.
std::int64_t step_of(const std::string& file) {
  static const std::regex name(R"re((?:^|/)(?:particles|drum)_(\d+)\.vtp$)re");
  std::smatch m;
  return std::regex_search(file, m, name) ? std::stoll(m[1].str()) : -1;
}

// A ParaView collection (.pvd): one DataSet per frame, one per line, so it can be read back.
class PvdIndex {
 public:
  PvdIndex(fs::path path, bool append, std::int64_t resume_after_step) : path_(std::move(path)) {
    if (append) load(resume_after_step);
  }
  void add(double time, const std::string& file) {
    entries_.push_back({time, file});
    save();
  }

 private:
  void save() const {
    std::ostringstream xml;
    xml << "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\" "
           "byte_order=\"LittleEndian\">\n"
           "  <Collection>\n";
    xml.precision(17);
    for (const auto& e : entries_)
      xml << "    <DataSet timestep=\"" << e.time << "\" group=\"\" part=\"0\" file=\"" << e.file << "\"/>\n";
    xml << "  </Collection>\n</VTKFile>\n";
    write_text_atomically(path_, xml.str());
  }
  // The frames up to the step a restart continues from; the index is written again at once if
  // it listed later ones, so that it never names a file about to be removed.
  void load(std::int64_t resume_after_step) {
    std::ifstream in(path_);
    if (!in) return;  // nothing written yet
    static const std::regex dataset(R"re(<DataSet\s+timestep="([^"]+)"[^>]*\sfile="([^"]+)")re");
    std::string line;
    std::smatch m;
    bool dropped = false;
    while (std::getline(in, line)) {
      if (!std::regex_search(line, m, dataset)) continue;
      if (resume_after_step >= 0 && step_of(m[2].str()) > resume_after_step) {
        dropped = true;
        continue;
      }
      entries_.push_back({std::stod(m[1].str()), m[2].str()});
    }
    if (dropped) save();
  }
  fs::path path_;
  std::vector<SeriesEntry> entries_;
};

vtkNew<vtkDoubleArray> vector_array(const char* name, const std::vector<Vec3>& values) {
  vtkNew<vtkDoubleArray> a;
  a->SetName(name);
  a->SetNumberOfComponents(3);
  a->SetNumberOfTuples(static_cast<vtkIdType>(values.size()));
  for (std::size_t i = 0; i < values.size(); ++i) a->SetTuple(static_cast<vtkIdType>(i), values[i].data());
  return a;
}

vtkNew<vtkPolyData> particle_polydata(const Frame& frame) {
  vtkNew<vtkPoints> points;
  points->SetDataTypeToDouble();
  vtkNew<vtkCellArray> vertices;
  for (std::size_t i = 0; i < frame.size(); ++i) {
    const vtkIdType p = points->InsertNextPoint(frame.position[i].data());
    vertices->InsertNextCell(1, &p);
  }
  vtkNew<vtkPolyData> poly;
  poly->SetPoints(points);
  poly->SetVerts(vertices);
  vtkNew<vtkDoubleArray> radius, mass;
  radius->SetName("radius");
  mass->SetName("mass");
  vtkNew<vtkTypeInt64Array> id;
  id->SetName("id");
  for (std::size_t i = 0; i < frame.size(); ++i) {
    radius->InsertNextValue(frame.radius[i]);
    id->InsertNextValue(frame.id[i]);
    if (frame.mass.size() == frame.size()) mass->InsertNextValue(frame.mass[i]);
  }
  vtkPointData* data = poly->GetPointData();
  data->AddArray(radius);
  data->AddArray(id);
  if (frame.mass.size() == frame.size()) data->AddArray(mass);
  data->AddArray(vector_array("velocity", frame.velocity));
  data->AddArray(vector_array("angular_velocity", frame.angular_velocity));
  data->AddArray(vector_array("force", frame.force));
  data->SetActiveScalars("radius");
  data->SetActiveVectors("velocity");
  return poly;
}

// A closed circle in the plane z, as `segments` points, extruded to a band of quads up to z + depth
// (a surface) or left as a closed line at both ends (an outline).
void add_circle_band(vtkPoints* points, vtkCellArray* quads, double cx, double cy, double r, double depth,
                     int segments) {
  const vtkIdType first = points->GetNumberOfPoints();
  for (int k = 0; k < segments; ++k) {
    const double phi = 2.0 * std::numbers::pi * k / segments;
    points->InsertNextPoint(cx + r * std::cos(phi), cy + r * std::sin(phi), 0.0);
    points->InsertNextPoint(cx + r * std::cos(phi), cy + r * std::sin(phi), depth);
  }
  for (int k = 0; k < segments; ++k) {
    const vtkIdType a = first + 2 * k, b = first + 2 * ((k + 1) % segments);
    const vtkIdType quad[4] = {a, b, b + 1, a + 1};
    quads->InsertNextCell(4, quad);
  }
}

void add_end_plate_outlines(vtkPoints* points, vtkCellArray* lines, double r, double depth) {
  for (double z : {0.0, depth}) {
    std::vector<vtkIdType> ring;
    for (int k = 0; k <= mantle_segments; ++k) {
      const double phi = 2.0 * std::numbers::pi * k / mantle_segments;
      ring.push_back(points->InsertNextPoint(r * std::cos(phi), r * std::sin(phi), z));
    }
    lines->InsertNextCell(static_cast<vtkIdType>(ring.size()), ring.data());
  }
}

vtkNew<vtkPolyData> drum_polydata(const DrumGeometry& drum) {
  vtkNew<vtkPoints> points;
  points->SetDataTypeToDouble();
  vtkNew<vtkCellArray> quads, lines;
  add_circle_band(points, quads, 0.0, 0.0, drum.radius, drum.depth, mantle_segments);
  const double lifter_radius = 0.5 * drum.lifter_diameter;
  for (int k = 0; k < drum.lifters && lifter_radius > 0; ++k) {
    // Lifter axes lie on the mantle, the first at -pi/2 (bottom) at angle 0, as in dem/walls.
    const double phi = -0.5 * std::numbers::pi + 2.0 * std::numbers::pi * k / drum.lifters + drum.angle;
    add_circle_band(points, quads, drum.radius * std::cos(phi), drum.radius * std::sin(phi), lifter_radius,
                    drum.depth, lifter_segments);
  }
  if (drum.end_plates) add_end_plate_outlines(points, lines, drum.radius, drum.depth);
  vtkNew<vtkPolyData> poly;
  poly->SetPoints(points);
  poly->SetPolys(quads);
  poly->SetLines(lines);
  return poly;
}

void write_vtp(vtkPolyData* poly, const fs::path& target) {
  write_atomically(target, [&](const fs::path& tmp) {
    vtkNew<vtkXMLPolyDataWriter> writer;
    writer->SetFileName(tmp.c_str());
    writer->SetInputData(poly);
    writer->SetDataModeToAppended();
    writer->EncodeAppendedDataOff();  // raw binary
    writer->SetCompressorTypeToZLib();
    if (writer->Write() != 1) throw RunError(target.string() + ": cannot write the VTK file (disk full?)");
  });
}

std::string numbered(const std::string& stem, std::int64_t step) {
  char name[64];
  std::snprintf(name, sizeof name, "%s_%09lld.vtp", stem.c_str(), static_cast<long long>(step));
  return name;
}

}  // namespace

struct VtkSeriesWriter::Impl {
  fs::path directory;
  PvdIndex particles;
  PvdIndex drum;
};

VtkSeriesWriter::VtkSeriesWriter(const fs::path& output_directory, bool append,
                                 std::int64_t resume_after_step) {
  const fs::path vtk = output_directory / "vtk";
  std::error_code ec;
  fs::create_directories(vtk, ec);
  if (ec) throw RunError(vtk.string() + ": cannot create the directory: " + ec.message());
  impl_ = std::make_unique<Impl>(Impl{output_directory,
                                      PvdIndex(output_directory / "particles.pvd", append, resume_after_step),
                                      PvdIndex(output_directory / "drum.pvd", append, resume_after_step)});
  if (!append || resume_after_step < 0) return;
  // Frames of the run after the checkpoint, listed or not (a crash between a file and its index).
  for (const auto& entry : fs::directory_iterator(vtk, ec))
    if (step_of(entry.path().filename().string()) > resume_after_step) fs::remove(entry.path(), ec);
}

VtkSeriesWriter::~VtkSeriesWriter() = default;

void VtkSeriesWriter::write(const Frame& frame, const std::optional<DrumGeometry>& drum) {
  // Files are named by step, so a restart that rewrites a step replaces its file.
  const std::string particle_file = "vtk/" + numbered("particles", frame.step);
  write_vtp(particle_polydata(frame), impl_->directory / particle_file);
  impl_->particles.add(frame.time, particle_file);
  if (drum) {
    const std::string drum_file = "vtk/" + numbered("drum", frame.step);
    write_vtp(drum_polydata(*drum), impl_->directory / drum_file);
    impl_->drum.add(frame.time, drum_file);
  }
}

}  // namespace grainbridge::dem
