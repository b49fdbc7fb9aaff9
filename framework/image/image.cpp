#include "image/image.h"

#include "core/error.h"

namespace prt {

Image::Image(int w, int h, glm::vec3 fill) : width(w), height(h) {
  PRT_ASSERT(w >= 0 && h >= 0, "Image: negative size");
  rgb.resize(pixel_count() * 3);
  for (size_t i = 0; i < pixel_count(); ++i) {
    rgb[3 * i] = fill.x;
    rgb[3 * i + 1] = fill.y;
    rgb[3 * i + 2] = fill.z;
  }
}

glm::vec3 Image::at(int x, int y) const {
  PRT_ASSERT(x >= 0 && x < width && y >= 0 && y < height, "Image::at: pixel outside the image");
  const size_t i = 3 * (static_cast<size_t>(y) * width + x);
  return {rgb[i], rgb[i + 1], rgb[i + 2]};
}

void Image::set(int x, int y, glm::vec3 v) {
  PRT_ASSERT(x >= 0 && x < width && y >= 0 && y < height, "Image::set: pixel outside the image");
  const size_t i = 3 * (static_cast<size_t>(y) * width + x);
  rgb[i] = v.x;
  rgb[i + 1] = v.y;
  rgb[i + 2] = v.z;
}

glm::ivec3 Image8::at(int x, int y) const {
  PRT_ASSERT(x >= 0 && x < width && y >= 0 && y < height, "Image8::at: pixel outside the image");
  const size_t i = 3 * (static_cast<size_t>(y) * width + x);
  return {rgb[i], rgb[i + 1], rgb[i + 2]};
}

}  // namespace prt
