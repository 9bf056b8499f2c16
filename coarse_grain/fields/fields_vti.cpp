#include <vtkDoubleArray.h>
#include <vtkImageData.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkXMLImageDataWriter.h>

#include "coarse_grain/fields/fields.hpp"
#include "common/atomic_file.hpp"
#include "common/error.hpp"

namespace grainbridge::coarse_grain {

// Grid points are cell centres, so the image origin is the first centre. For a line profile the
// image x axis is the distance along the line.
void write_fields_vti(const Fields& fields, const std::filesystem::path& path) {
  const Grid& grid = fields.grid;
  vtkNew<vtkImageData> image;
  image->SetDimensions(grid.n[0], grid.n[1], grid.n[2]);
  const Vec3 first = grid.point(0, 0, 0);
  image->SetOrigin(first.x(), grid.resolved_dimensions >= 2 ? first.y() : 0.0,
                   grid.resolved_dimensions == 3 ? first.z() : 0.0);
  image->SetSpacing(grid.spacing.x(), grid.spacing.y(), grid.spacing.z());
  for (const auto& [name, array] : fields.arrays) {
    vtkNew<vtkDoubleArray> data;
    data->SetName(name.c_str());
    data->SetNumberOfComponents(array.components);
    data->SetNumberOfTuples(static_cast<vtkIdType>(grid.size()));
    std::copy(array.values.begin(), array.values.end(), data->GetPointer(0));
    image->GetPointData()->AddArray(data);
  }
  write_atomically(path, [&](const std::filesystem::path& tmp) {
    vtkNew<vtkXMLImageDataWriter> writer;
    writer->SetFileName(tmp.c_str());
    writer->SetInputData(image);
    writer->SetDataModeToAppended();
    writer->SetCompressorTypeToZLib();
    if (writer->Write() != 1) throw InputError(path.string() + ": cannot write the VTK image file");
  });
}

}  // namespace grainbridge::coarse_grain
