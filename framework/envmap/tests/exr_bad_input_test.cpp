// Malformed EXR files that once hung, blew up memory or returned garbage (issue 12), made from
// real files written by OpenEXR and edited byte by byte. Each must be an InputError naming the
// file and the field, quickly and without allocating what the file claims.
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <string>

#include <ImfStringAttribute.h>
#include <ImfTiledOutputFile.h>
#include <gtest/gtest.h>

#include "core/error.h"
#include "envmap/exr_io.h"
#include "envmap/tests/exr_test_writer.h"
#include "image/exr_image.h"

namespace prt {
namespace {

std::string path_of(const std::string& name) {
  return testing::TempDir() + "/prtlab_badexr_" + name;
}

float ramp(int x, int y, int c) {
  return 0.25f + 0.01f * float(x % 7) + 0.02f * float(y % 5) + 0.1f * float(c);
}

struct Failure {
  std::string file, field, reason;
  double seconds = 0;
};

Failure failure_of(const std::string& path) {
  const auto t0 = std::chrono::steady_clock::now();
  Failure f;
  try {
    load_latlong_exr(path);
    f.reason = "<loaded>";
  } catch (const InputError& e) {
    f.file = e.file();
    f.field = e.field();
    f.reason = e.reason();
  }
  f.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return f;
}

// Issue 12: a 459 KB file (1 × 16384, NO_COMPRESSION) whose data and display windows claim
// 16384² took 30 s and 3 GB in `info`. Now: refused by the pixel limit, and — with the limit
// raised — by the chunk table (each 12-byte line would need 196,608 bytes).
TEST(ExrBadInput, DataWindowClaiming16384SquaredFromA459KBFile) {
  const std::string p = path_of("lie_16384sq.exr");
  write_test_exr(p, 1, 16384, {"R", "G", "B"}, Imf::FLOAT, ramp, 0, 0, Imf::NO_COMPRESSION);
  std::string b = read_bytes(p);
  EXPECT_NEAR(double(b.size()), 459e3, 2e3);
  set_box2i(b, "dataWindow", 0, 0, 16383, 16383);
  set_box2i(b, "displayWindow", 0, 0, 16383, 16383);
  write_bytes(p, b);
  Failure f = failure_of(p);
  EXPECT_EQ(f.file, p);
  EXPECT_EQ(f.field, "dataWindow");
  EXPECT_NE(f.reason.find("PRTLAB_MAX_IMAGE_PIXELS"), std::string::npos) << f.reason;
  EXPECT_LT(f.seconds, 2.0);
  ::setenv("PRTLAB_MAX_IMAGE_PIXELS", "300000000", 1);
  f = failure_of(p);
  ::unsetenv("PRTLAB_MAX_IMAGE_PIXELS");
  EXPECT_EQ(f.field, "pixel data, line 0");
  EXPECT_NE(f.reason.find("stores 12 bytes (NONE) for 16384 x 1 pixels that need 196608"),
            std::string::npos)
      << f.reason;
  EXPECT_LT(f.seconds, 2.0);
}

// Issue 12: a 469-byte file whose `comment` attribute declares 2³¹ − 1 bytes reached 2 GB RSS
// before failing. The header parser knows the file size and refuses the attribute.
TEST(ExrBadInput, CommentAttributeDeclaring2GiB) {
  const std::string p = path_of("comment_2g.exr");
  write_test_exr(p, 2, 2, {"R", "G", "B"}, Imf::FLOAT, ramp, 0, 0, Imf::NO_COMPRESSION,
                 [](Imf::Header& h) { h.insert("comment", Imf::StringAttribute("hello")); });
  std::string b = read_bytes(p);
  EXPECT_LT(b.size(), 600u);
  set_attribute_size(b, "comment", "string", 0x7fffffff);
  write_bytes(p, b);
  const Failure f = failure_of(p);
  EXPECT_EQ(f.file, p);
  EXPECT_EQ(f.field, "header");
  EXPECT_NE(f.reason.find("comment"), std::string::npos) << f.reason;
}

// Issue 12: `width_lie_128x64`: a 64 × 64 image relabelled 128 wide. Without compression Imf
// read each line's missing half from the next line's bytes ("valid", and different garbage on
// every run); with ZIP valgrind showed 81,827 uninitialised reads. Both must be refused.
TEST(ExrBadInput, DataWindowWiderThanTheData) {
  for (Imf::Compression c :
       {Imf::NO_COMPRESSION, Imf::ZIP_COMPRESSION, Imf::ZIPS_COMPRESSION, Imf::RLE_COMPRESSION,
        Imf::PIZ_COMPRESSION, Imf::PXR24_COMPRESSION, Imf::DWAB_COMPRESSION}) {
    const std::string p = path_of("width_lie_128x64_" + std::to_string(int(c)) + ".exr");
    write_test_exr(p, 64, 64, {"R", "G", "B"}, Imf::FLOAT, ramp, 0, 0, c);
    std::string b = read_bytes(p);
    set_box2i(b, "dataWindow", 0, 0, 127, 63);
    set_box2i(b, "displayWindow", 0, 0, 127, 63);
    write_bytes(p, b);
    const Failure f = failure_of(p);
    EXPECT_EQ(f.file, p) << "compression " << int(c) << ": " << f.reason;
    EXPECT_EQ(f.field.rfind("pixel data", 0), 0u) << "compression " << int(c) << ": " << f.field;
  }
}

// Issue 12: texels of 3.4e38 passed every check and rendered 1098 NaN values of 3072.
TEST(ExrBadInput, TexelsThatWouldOverflowTheSums) {
  const std::string p = path_of("huge_texels.exr");
  write_test_exr(p, 16, 8, {"R", "G", "B"}, Imf::FLOAT,
                 [](int x, int y, int) { return x == 3 && y == 2 ? 3.4e38f : 1.0f; });
  const Failure f = failure_of(p);
  EXPECT_EQ(f.field, "pixels");
  EXPECT_NE(f.reason.find("1 too large texels (largest |value| 3.4e+38, limit 1e+15"),
            std::string::npos)
      << f.reason;
  EnvLoadOptions clamp;
  clamp.clamp_invalid = true;
  const EnvMap m = load_latlong_exr(p, clamp);
  EXPECT_EQ(m.cleanup().invalid_clamped, 1u);
  // 1e15 itself is allowed (the bound is inclusive); so is a real sun's 1e9.
  write_test_exr(p, 16, 8, {"R", "G", "B"}, Imf::FLOAT,
                 [](int x, int y, int) { return x == 3 && y == 2 ? 1e15f : 1e9f; });
  EXPECT_NO_THROW(load_latlong_exr(p));
}

// Every codec OpenEXRCore decodes, and the DWA path through Imf, give the file's values; a
// tiled file with an offset data window lands where the scanline one does.
TEST(ExrBadInput, EveryCodecAndTiledFilesReadTheSameValues) {
  const std::string ref = path_of("ref.exr");
  write_test_exr(ref, 37, 21, {"R", "G", "B"}, Imf::FLOAT, ramp, 5, -3, Imf::NO_COMPRESSION);
  const Image want = read_exr(ref);
  for (int x = 0; x < 37; ++x)  // the reference itself against the pixel function
    ASSERT_EQ(want.at(x, 4).y, ramp(x, 4, 1));
  for (Imf::Compression c : {Imf::RLE_COMPRESSION, Imf::ZIPS_COMPRESSION, Imf::ZIP_COMPRESSION,
                             Imf::PIZ_COMPRESSION}) {  // the lossless ones: bit-exact
    const std::string p = path_of("codec_" + std::to_string(int(c)) + ".exr");
    write_test_exr(p, 37, 21, {"R", "G", "B"}, Imf::FLOAT, ramp, 5, -3, c);
    EXPECT_EQ(read_exr(p).rgb, want.rgb) << "compression " << int(c);
  }
  for (Imf::Compression c :
       {Imf::PXR24_COMPRESSION, Imf::DWAA_COMPRESSION, Imf::DWAB_COMPRESSION}) {
    const std::string p = path_of("lossy_" + std::to_string(int(c)) + ".exr");
    write_test_exr(p, 37, 21, {"R", "G", "B"}, Imf::FLOAT, ramp, 5, -3, c);
    const Image got = read_exr(p);
    double worst = 0;  // PXR24 keeps 15 mantissa bits; DWA at its default level ~1e-2 here
    for (size_t i = 0; i < got.rgb.size(); ++i)
      worst = std::max(worst, double(std::fabs(got.rgb[i] - want.rgb[i])));
    EXPECT_LT(worst, 2e-2) << "compression " << int(c);
  }
  // Tiled, 8 × 4 tiles (the last column and row partial), same data window.
  const std::string t = path_of("tiled.exr");
  {
    Imath::Box2i dw(Imath::V2i(5, -3), Imath::V2i(5 + 36, -3 + 20));
    Imf::Header h(dw, dw);
    h.compression() = Imf::ZIP_COMPRESSION;
    h.setTileDescription(Imf::TileDescription(8, 4, Imf::ONE_LEVEL));
    std::vector<float> px(size_t(37) * 21 * 3);
    for (int y = 0; y < 21; ++y)
      for (int x = 0; x < 37; ++x)
        for (int c = 0; c < 3; ++c)
          px[(size_t(y) * 37 + size_t(x)) * 3 + size_t(c)] = ramp(x, y, c);
    Imf::FrameBuffer fb;
    for (int c = 0; c < 3; ++c) {
      const char* n = c == 0 ? "R" : c == 1 ? "G" : "B";
      h.channels().insert(n, Imf::Channel(Imf::FLOAT));
      fb.insert(n, Imf::Slice::Make(Imf::FLOAT, px.data() + c, dw, 12, 12 * 37));
    }
    Imf::TiledOutputFile out(t.c_str(), h);
    out.setFrameBuffer(fb);
    out.writeTiles(0, out.numXTiles() - 1, 0, out.numYTiles() - 1);
  }
  EXPECT_EQ(read_exr(t).rgb, want.rgb);
}

}  // namespace
}  // namespace prt
