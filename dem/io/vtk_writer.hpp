#pragma once
// ParaView output: one binary, compressed .vtp per snapshot under vtk/, the drum as geometry, and
// a particles.pvd (and drum.pvd) index rewritten atomically after every frame.
#include <filesystem>
#include <memory>
#include <optional>

#include "common/frame.hpp"

namespace grainbridge::dem {

struct DrumGeometry {
  double radius = 0.0;           // inner radius (m)
  double depth = 0.0;            // axial length (m), end plates at z = 0 and z = depth
  int lifters = 0;               // cylindrical bulges on the mantle, axes parallel to z
  double lifter_diameter = 0.0;  // m
  double angle = 0.0;            // rad, rotation of the drum about +z since the start
  bool end_plates = true;
};

class VtkSeriesWriter {
 public:
  // Writes into output_directory/vtk/ and output_directory/particles.pvd; with `append`
  // continues an existing series, first dropping the frames of steps > resume_after_step from the
  // indexes and from vtk/.
  VtkSeriesWriter(const std::filesystem::path& output_directory, bool append,
                  std::int64_t resume_after_step = -1);
  ~VtkSeriesWriter();
  VtkSeriesWriter(const VtkSeriesWriter&) = delete;
  VtkSeriesWriter& operator=(const VtkSeriesWriter&) = delete;

  void write(const Frame& frame, const std::optional<DrumGeometry>& drum);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace grainbridge::dem
