// The one translation unit that compiles stb_image_write and stb_image (static linkage).
#define STB_IMAGE_WRITE_IMPLEMENTATION
#define STB_IMAGE_WRITE_STATIC
#define STB_IMAGE_IMPLEMENTATION
#define STB_IMAGE_STATIC
#define STBI_ONLY_PNG
#if defined(__GNUC__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wunused-function"
#pragma GCC diagnostic ignored "-Wmissing-field-initializers"
#pragma GCC diagnostic ignored "-Wsign-compare"
#endif
#include <stb_image.h>
#include <stb_image_write.h>
#if defined(__GNUC__)
#pragma GCC diagnostic pop
#endif

#include <string>

#include "core/error.h"
#include "core/file_io.h"
#include "image/png_io.h"
#include "image/tonemap.h"

namespace prt {

namespace {
void append_bytes(void* context, void* data, int size) {
  static_cast<std::string*>(context)->append(static_cast<const char*>(data),
                                             static_cast<size_t>(size));
}
}  // namespace

void write_png8(const std::string& path, const Image8& img) {
  PRT_ASSERT(img.rgb.size() == static_cast<size_t>(img.width) * img.height * 3,
             "write_png8: bad size");
  if (img.width <= 0 || img.height <= 0) throw InputError(path, "", "cannot write an empty PNG");
  std::string bytes;
  if (!stbi_write_png_to_func(append_bytes, &bytes, img.width, img.height, 3, img.rgb.data(),
                              img.width * 3))
    throw InputError(path, "", "PNG encoding failed");
  write_file_atomic(path, bytes);
}

void write_png(const std::string& path, const Image& linear, double exposure) {
  write_png8(path, tonemap_to_srgb8(linear, exposure));
}

Image8 read_png(const std::string& path) {
  const std::string bytes = read_file(path);
  int w = 0, h = 0, n = 0;
  unsigned char* data = stbi_load_from_memory(reinterpret_cast<const unsigned char*>(bytes.data()),
                                              static_cast<int>(bytes.size()), &w, &h, &n, 3);
  if (!data)
    throw InputError(path, "", std::string("not a readable PNG: ") + stbi_failure_reason());
  Image8 img;
  img.width = w;
  img.height = h;
  img.rgb.assign(data, data + static_cast<size_t>(w) * h * 3);
  stbi_image_free(data);
  return img;
}

}  // namespace prt
