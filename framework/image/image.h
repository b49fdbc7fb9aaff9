// prtlab/image/image.h — a linear RGB float image, the renderer's and the tests' currency.
//
// Pixels are linear radiance (or any linear RGB quantity), row-major, row 0 at the TOP, three
// floats per pixel (R, G, B). Writers: image/exr_image.h (linear float EXR, lossless) and
// image/png_io.h (8-bit sRGB after the tone map of image/tonemap.h).
#pragma once

#include <cstddef>
#include <vector>

#include <glm/ext/vector_int3.hpp>
#include <glm/vec3.hpp>

namespace prt {

struct Image {
  int width = 0, height = 0;
  std::vector<float> rgb;  ///< width*height*3 floats, row 0 at the top

  Image() = default;
  /// A width×height image filled with `fill`. width, height ≥ 0.
  Image(int width, int height, glm::vec3 fill = glm::vec3(0.0f));

  size_t pixel_count() const { return static_cast<size_t>(width) * height; }
  /// Pixel (x, y), x to the right, y down. No bounds check beyond PRT_ASSERT in debug.
  glm::vec3 at(int x, int y) const;
  void set(int x, int y, glm::vec3 v);
};

/// An 8-bit RGB image as read from a PNG (values as stored, sRGB-encoded).
struct Image8 {
  int width = 0, height = 0;
  std::vector<unsigned char> rgb;  ///< width*height*3 bytes, row 0 at the top

  glm::ivec3 at(int x, int y) const;
};

}  // namespace prt
