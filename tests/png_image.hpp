#pragma once
// A PNG read back with the system Python's matplotlib (a hard test dependency, as the figures
// are): its size and whether it holds a drawing, not a blank canvas.
#include <cstdio>
#include <filesystem>
#include <string>

namespace png_image {

struct Image {
  int height = 0, width = 0;
  double spread = 0.0;  // standard deviation of the RGB values over all pixels (0: one colour)
  bool read = false;
};

inline Image read(const std::filesystem::path& png) {
  const std::string command =
      "/usr/bin/python3 -c \"import sys, matplotlib.image as m; a = m.imread(sys.argv[1]); "
      "print(a.shape[0], a.shape[1], float(a[..., :3].std()))\" '" +
      png.string() + "' 2>/dev/null";
  Image image;
  if (FILE* pipe = ::popen(command.c_str(), "r")) {
    image.read = std::fscanf(pipe, "%d %d %lf", &image.height, &image.width, &image.spread) == 3;
    ::pclose(pipe);
  }
  return image;
}

// A figure worth the name: at least 200 x 200 pixels and not one flat colour.
inline bool is_drawing(const std::filesystem::path& png) {
  const Image image = read(png);
  return image.read && image.height >= 200 && image.width >= 200 && image.spread > 0.02;
}

}  // namespace png_image
