// Round trips through PNG and EXR files written into the test's temp directory.
#include <cstdio>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "core/error.h"
#include "image/exr_image.h"
#include "image/png_io.h"
#include "image/tonemap.h"

namespace prt {
namespace {

std::string temp_path(const std::string& name) {
  return testing::TempDir() + "/prtlab_image_" + name;
}

Image gradient(int w, int h) {
  Image img(w, h);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) img.set(x, y, glm::vec3(x / float(w - 1), y / float(h - 1), 0.25f));
  return img;
}

TEST(ImageIo, PngRoundTripKeepsRowOrderAndBytes) {
  const Image img = gradient(17, 9);
  const std::string p = temp_path("grad.png");
  write_png(p, img, 0.0);
  const Image8 back = read_png(p);
  ASSERT_EQ(back.width, 17);
  ASSERT_EQ(back.height, 9);
  for (int y = 0; y < 9; ++y)
    for (int x = 0; x < 17; ++x) {
      const glm::vec3 v = img.at(x, y);
      const glm::ivec3 b = back.at(x, y);
      EXPECT_EQ(b.x, tonemap_channel(v.x, 0.0));
      EXPECT_EQ(b.y, tonemap_channel(v.y, 0.0));
      EXPECT_EQ(b.z, tonemap_channel(v.z, 0.0));
    }
  EXPECT_EQ(back.at(0, 0), glm::ivec3(0, 0, 137));  // top-left: (0, 0, 0.25) → 0.5371 → 137
  EXPECT_EQ(back.at(16, 8), glm::ivec3(255, 255, 137));  // bottom-right
}

TEST(ImageIo, ReadPngErrors) {
  EXPECT_THROW(read_png(temp_path("does_not_exist.png")), InputError);
  const std::string p = temp_path("garbage.png");
  std::ofstream(p) << "this is not a png";
  EXPECT_THROW(read_png(p), InputError);
}

TEST(ImageIo, ExrRoundTripIsExactFloat) {
  Image img = gradient(13, 7);
  img.set(3, 2, glm::vec3(1e6f, 3.4e4f, 1e-7f));  // beyond half: 65504 max, 6e-8 min subnormal
  img.set(4, 2, glm::vec3(-2.5f, 0.0f, 0.1f));
  const std::string p = temp_path("rt.exr");
  write_exr(p, img);
  ExrReadInfo info;
  const Image back = read_exr(p, &info);
  EXPECT_EQ(info.channels, "RGB");
  EXPECT_FALSE(info.had_half);
  ASSERT_EQ(back.width, 13);
  ASSERT_EQ(back.height, 7);
  EXPECT_EQ(back.rgb, img.rgb);  // bit-exact
}

TEST(ImageIo, ReadExrErrors) {
  EXPECT_THROW(read_exr(temp_path("missing.exr")), InputError);
  const std::string p = temp_path("not_exr.exr");
  std::ofstream(p) << "P3 1 1 255 0 0 0";
  try {
    read_exr(p);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), p);
    EXPECT_NE(e.reason().find("not an OpenEXR file"), std::string::npos);
  }
}

TEST(ImageIo, WritesAreAtomicAndCreateDirectories) {
  const std::string p = temp_path("sub/dir/out.exr");
  write_exr(p, gradient(4, 4));
  EXPECT_EQ(read_exr(p).width, 4);
}

}  // namespace
}  // namespace prt
