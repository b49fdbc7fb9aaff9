// Tests for envmap/exr_io.h (and image/exr_image.h underneath) on EXR files the tests write
// themselves with OpenEXR's own API — including malformed ones.
#include "envmap/exr_io.h"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include <ImfChannelList.h>
#include <ImfFrameBuffer.h>
#include <ImfHeader.h>
#include <ImfOutputFile.h>
#include <gtest/gtest.h>
#include <half.h>

#include "core/error.h"
#include "envmap/cube_faces.h"
#include "envmap/envmap.h"
#include "envmap/procedural_envmap.h"
#include "envmap/tests/exr_test_writer.h"

namespace prt {
namespace {

std::string temp_path(const std::string& name) {
  return testing::TempDir() + "/prtlab_envmap_" + name;
}

PixelFn constant(float v) {
  return [v](int, int, int) { return v; };
}

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "<no InputError>";
}

TEST(ExrIo, FloatTexelsAreNotConvertedToHalf) {
  const std::string p = temp_path("bright.exr");
  write_test_exr(p, 8, 4, {"R", "G", "B"}, Imf::FLOAT, [](int x, int y, int c) {
    return (x == 3 && y == 1) ? 1e6f
                              : 0.5f + 0.001f * c;  // 1e6 > 65504 = half max; 0.501 not a half
  });
  const EnvMap m = load_latlong_exr(p);
  ASSERT_EQ(m.width(), 8);
  ASSERT_EQ(m.height(), 4);
  EXPECT_EQ(m.pixels()[3 * (1 * 8 + 3)], 1e6f);
  EXPECT_EQ(m.pixels()[1], 0.501f);  // bit-exact float, not rounded to half (0.50097656)
}

TEST(ExrIo, HalfRgbaFileReadsRgbAndIgnoresAlpha) {
  const std::string p = temp_path("rgba_half.exr");
  // Half-exact values: 0.5, 2, 1024, and A = 0.25 which must not leak into B.
  write_test_exr(p, 4, 2, {"R", "G", "B", "A"}, Imf::HALF, [](int x, int, int c) {
    const float v[4] = {0.5f, 2.0f, 1024.0f, 0.25f};
    return v[c] * (x + 1);
  });
  const EnvMap m = load_latlong_exr(p);
  EXPECT_EQ(m.pixels()[0], 0.5f);
  EXPECT_EQ(m.pixels()[1], 2.0f);
  EXPECT_EQ(m.pixels()[2], 1024.0f);
  EXPECT_EQ(m.pixels()[3 * 3 + 2], 4096.0f);
}

TEST(ExrIo, GreyYFileIsCopiedToRgb) {
  const std::string p = temp_path("grey.exr");
  write_test_exr(p, 4, 2, {"Y"}, Imf::FLOAT,
                 [](int x, int y, int) { return float(1 + x + 4 * y); });
  const EnvMap m = load_latlong_exr(p);
  EXPECT_EQ(m.pixels()[3 * 5 + 0], 6.0f);
  EXPECT_EQ(m.pixels()[3 * 5 + 2], 6.0f);
}

TEST(ExrIo, DataWindowWithOffset) {
  const std::string p = temp_path("offset.exr");
  // Pixel value encodes its position inside the data window; the window starts at (37, −11).
  write_test_exr(
      p, 8, 4, {"R", "G", "B"}, Imf::FLOAT,
      [](int x, int y, int c) { return float(100 * y + x + 0.25 * c); }, 37, -11);
  const EnvMap m = load_latlong_exr(p);
  ASSERT_EQ(m.width(), 8);
  ASSERT_EQ(m.height(), 4);
  for (int y = 0; y < 4; ++y)
    for (int x = 0; x < 8; ++x) {
      EXPECT_EQ(m.pixels()[3 * (y * 8 + x)], float(100 * y + x));
      EXPECT_EQ(m.pixels()[3 * (y * 8 + x) + 2], float(100 * y + x + 0.5));
    }
}

TEST(ExrIo, MissingChannelNamesTheChannel) {
  const std::string p = temp_path("no_blue.exr");
  write_test_exr(p, 4, 2, {"R", "G"}, Imf::FLOAT, constant(1));
  try {
    load_latlong_exr(p);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), p);
    EXPECT_EQ(e.field(), "channel B");
    EXPECT_NE(e.reason().find("G, R"), std::string::npos) << e.what();
  }
}

TEST(ExrIo, BadTexelsAreCountedAndNamed) {
  const std::string p = temp_path("bad.exr");
  // 16×8 texels: 3 NaN (one with Inf too: NaN counts first), 1 Inf, 12 texels at −2.5.
  const float nan = std::numeric_limits<float>::quiet_NaN(),
              inf = std::numeric_limits<float>::infinity();
  write_test_exr(p, 16, 8, {"R", "G", "B"}, Imf::FLOAT, [=](int x, int y, int c) {
    if (y == 0 && x < 3) return c == 1 ? nan : (c == 2 ? inf : 1.0f);
    if (y == 1 && x == 0) return c == 0 ? -inf : 1.0f;
    if (y == 2 && x < 12) return c == 2 ? -2.5f : 1.0f;
    return 1.0f;
  });
  const std::string msg = error_of([&] { load_latlong_exr(p); });
  EXPECT_NE(msg.find(p + ": pixels: 3 NaN, 1 Inf, 12 negative texels (min -2.5"), std::string::npos)
      << msg;

  EnvLoadOptions opts;
  opts.clamp_invalid = true;
  const EnvMap m = load_latlong_exr(p, opts);
  EXPECT_EQ(m.cleanup().invalid_clamped, 16u);
  for (float v : m.pixels()) EXPECT_TRUE(std::isfinite(v) && v >= 0);
  EXPECT_EQ(m.pixels()[3 * (2 * 16 + 0) + 0], 0.0f);   // whole texel zeroed
  EXPECT_EQ(m.pixels()[3 * (2 * 16 + 12) + 2], 1.0f);  // neighbour untouched
}

TEST(ExrIo, CompressionNoiseIsAcceptedAndCounted) {
  const std::string p = temp_path("noise.exr");
  // Mean ~1, a few values at −4e-3 (the size Blender's DWAB files have): τ = 1e-2 accepts them.
  write_test_exr(p, 16, 8, {"R", "G", "B"}, Imf::FLOAT,
                 [](int x, int y, int c) { return (x + y) % 7 == 0 && c == 1 ? -4e-3f : 1.0f; });
  const EnvMap m = load_latlong_exr(p);
  EXPECT_GT(m.cleanup().noise_clamped, 0u);
  EXPECT_NEAR(m.cleanup().noise_min, -4e-3, 1e-9);
  for (float v : m.pixels()) EXPECT_GE(v, 0.0f);
  EXPECT_NE(format_envmap_stats(envmap_stats(m), p).find("compression noise"), std::string::npos);
}

TEST(ExrIo, AMapOfOnlySmallNegativesIsNoNoise) {
  // Every texel −4e-3: each within the noise threshold, so before this check all became 0 and
  // the map loaded black, exit 0.
  const std::string p = temp_path("all_negative.exr");
  write_test_exr(p, 16, 8, {"R", "G", "B"}, Imf::FLOAT, [](int, int, int) { return -4e-3f; });
  try {
    (void)load_latlong_exr(p);
    FAIL() << "an all-negative map was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("no texel is positive"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find(p), std::string::npos) << e.what();
  }
  // A black map is a map (nothing was clamped), and so is noise on a dark but positive one.
  write_test_exr(p, 16, 8, {"R", "G", "B"}, Imf::FLOAT, [](int, int, int) { return 0.0f; });
  EXPECT_NO_THROW((void)load_latlong_exr(p));
  write_test_exr(p, 16, 8, {"R", "G", "B"}, Imf::FLOAT,
                 [](int x, int, int) { return x == 0 ? 1e-3f : -4e-3f; });
  EXPECT_NO_THROW((void)load_latlong_exr(p));
}

TEST(ExrIo, RealDwabNoiseIsAccepted) {
  // Hard edges through the lossy DWAB codec (half channels): 8×8 DCT blocks ring below 0
  // next to bright texels (OpenEXR 3.1.5: 361 texels, min −8e-6). The file must load; what
  // came out negative is counted as noise.
  const std::string p = temp_path("dwab.exr");
  write_test_exr(
      p, 64, 32, {"R", "G", "B"}, Imf::HALF,
      [](int x, int y, int c) {
        if (x >= 20 && x < 23 && y >= 10 && y < 13) return 40.0f;  // a small bright light
        return (x / 5 + y / 3) % 2 ? 0.0f : 1.5f;                  // a sharp checker
      },
      0, 0, Imf::DWAB_COMPRESSION);
  const EnvMap m = load_latlong_exr(p);
  RecordProperty("dwab_noise_texels", std::to_string(m.cleanup().noise_clamped));
  RecordProperty("dwab_noise_min", std::to_string(m.cleanup().noise_min));
  EXPECT_GE(m.cleanup().noise_min, -1e-2);
  for (float v : m.pixels()) EXPECT_GE(v, 0.0f);
}

TEST(ExrIo, NegativesBeyondTheNoiseThresholdAreRejected) {
  const std::string p = temp_path("neg.exr");
  // Mean 1 → τ = 1e-2; −0.05 is five times that.
  write_test_exr(p, 16, 8, {"R", "G", "B"}, Imf::FLOAT,
                 [](int x, int y, int c) { return x == 5 && y == 5 ? -0.05f : 1.0f; });
  EXPECT_NE(error_of([&] { load_latlong_exr(p); }).find("1 negative texels (min -0.05"),
            std::string::npos);
  // A bright map (mean 1000 → τ = 10) accepts −0.05 as noise: the threshold scales.
  const std::string q = temp_path("neg_bright.exr");
  write_test_exr(q, 16, 8, {"R", "G", "B"}, Imf::FLOAT,
                 [](int x, int y, int c) { return x == 5 && y == 5 ? -0.05f : 1000.0f; });
  EXPECT_EQ(load_latlong_exr(q).cleanup().noise_clamped, 1u);
}

TEST(ExrIo, MissingNotExrAndTruncatedFiles) {
  const std::string missing = temp_path("nope.exr");
  EXPECT_NE(error_of([&] { load_latlong_exr(missing); }).find(missing), std::string::npos);

  const std::string text = temp_path("text.exr");
  std::ofstream(text) << "#?RADIANCE\nthis is a Radiance .hdr, not an EXR\n";
  EXPECT_NE(error_of([&] { load_latlong_exr(text); }).find("not an OpenEXR file"),
            std::string::npos);

  const std::string full = temp_path("full.exr"), cut = temp_path("truncated.exr");
  write_test_exr(full, 64, 32, {"R", "G", "B"}, Imf::FLOAT,
                 [](int x, int y, int c) { return float(std::sin(x * 0.3 + y * 0.7 + c) + 2.0); });
  std::ifstream in(full, std::ios::binary);
  std::string bytes((std::istreambuf_iterator<char>(in)), {});
  for (size_t keep : {bytes.size() / 2, bytes.size() - 10, size_t{200}, size_t{10}}) {
    std::ofstream(cut, std::ios::binary | std::ios::trunc)
        .write(bytes.data(), static_cast<std::streamsize>(keep));
    const std::string msg = error_of([&] { load_latlong_exr(cut); });
    EXPECT_NE(msg.find(cut), std::string::npos) << "kept " << keep << " bytes: " << msg;
  }
}

TEST(ExrIo, LatLongWriteReadRoundTrip) {
  const EnvMap sky = make_procedural_envmap("sky", 8, {}, EnvLayout::LatLong);
  const std::string p = temp_path("sky_ll.exr");
  write_latlong_exr(p, sky);
  const EnvMap back = load_envmap(p, "auto");
  EXPECT_EQ(back.layout(), EnvLayout::LatLong);
  EXPECT_EQ(back.pixels(), sky.pixels());
}

TEST(ExrIo, SixFacesRoundTripAndSizeChecks) {
  const EnvMap cube = make_procedural_envmap("colored-faces", 4, {});
  std::array<std::string, 6> paths;
  for (int f = 0; f < 6; ++f)
    paths[f] = temp_path(std::string("face") + std::to_string(f) + ".exr");
  write_cubemap_faces_exr(paths, cube);
  const EnvMap back = load_cubemap_faces_exr({paths.begin(), paths.end()});
  for (int f = 0; f < 6; ++f) EXPECT_EQ(back.face(f), cube.face(f));
  // −Y face file replaced by a 5×5 one → names that file.
  write_test_exr(paths[3], 5, 5, {"R", "G", "B"}, Imf::FLOAT, constant(1));
  EXPECT_NE(error_of([&] {
              load_cubemap_faces_exr({paths.begin(), paths.end()});
            }).find(paths[3]),
            std::string::npos);
  EXPECT_THROW(load_cubemap_faces_exr({paths[0]}), InputError);
}

// A smooth function, baked, written as a cross: neighbouring pixels across every seam of the
// cross picture must be close. This checks the arrangement without reusing the face table.
double max_seam_jump(const std::string& path, bool vertical, int n) {
  // Read the cross back as a lat-long "image" (any W×H reads that way) to get raw pixels.
  const EnvMap raw = load_latlong_exr(path);
  auto px = [&](int x, int y) {
    return raw.pixels()[3 * (static_cast<size_t>(y) * raw.width() + x)];
  };
  double worst = 0;
  auto seam_h = [&](int x_left, int y0) {  // vertical seam between columns x_left, x_left+1
    for (int y = y0; y < y0 + n; ++y)
      worst = std::max(worst, double(std::abs(px(x_left, y) - px(x_left + 1, y))));
  };
  auto seam_v = [&](int x0, int y_top) {  // horizontal seam between rows y_top, y_top+1
    for (int x = x0; x < x0 + n; ++x)
      worst = std::max(worst, double(std::abs(px(x, y_top) - px(x, y_top + 1))));
  };
  seam_h(n - 1, n);      // −X | +Z
  seam_h(2 * n - 1, n);  // +Z | +X
  seam_v(n, n - 1);      // +Y over +Z
  seam_v(n, 2 * n - 1);  // +Z over −Y
  if (!vertical)
    seam_h(3 * n - 1, n);  // +X | −Z
  else
    seam_v(n, 3 * n - 1);  // −Y over −Z (rotated)
  return worst;
}

TEST(ExrIo, CrossLayoutsAreSeamlessAndRoundTrip) {
  const int n = 16;
  // L = 5 + x + 2y + 4z (> 0: 5 − √21 = 0.42): changes by ≤ 7·(texel angle ≈ 0.1) between
  // neighbouring texels.
  const EnvMap cube =
      bake_envmap([](const glm::dvec3& d) { return glm::dvec3(5 + d.x + 2 * d.y + 4 * d.z); },
                  EnvLayout::Cubemap, n, 1, "test");
  for (CrossLayout layout : {CrossLayout::Horizontal, CrossLayout::Vertical}) {
    const bool vertical = layout == CrossLayout::Vertical;
    const std::string p = temp_path(vertical ? "vcross.exr" : "hcross.exr");
    write_cubemap_cross_exr(p, cube, layout);
    // Bound: |∇L| ≤ √21 ≈ 4.6 per radian, adjacent texel centres ≤ 2/n·… apart ≈ 0.14 rad.
    EXPECT_LT(max_seam_jump(p, vertical, n), 0.7) << (vertical ? "vertical" : "horizontal");
    const EnvMap back = load_envmap(p, "cubemap-cross");
    ASSERT_EQ(back.face_res(), n);
    for (int f = 0; f < 6; ++f) EXPECT_EQ(back.face(f), cube.face(f)) << cube_face_name(f);
  }
}

TEST(ExrIo, VerticalCrossMinusZIsRotated) {
  // Mark the top-left pixel of the −Z square (column 1, row 3) of a 3×4 cross by hand: after
  // loading it must be texel (n−1, n−1) of face −Z (rotated 180°).
  const int n = 4;
  const std::string p = temp_path("vcross_mark.exr");
  write_test_exr(p, 3 * n, 4 * n, {"R", "G", "B"}, Imf::FLOAT,
                 [=](int x, int y, int) { return (x == n && y == 3 * n) ? 9.0f : 1.0f; });
  const EnvMap m = load_cubemap_cross_exr(p);
  EXPECT_EQ(m.face(kFaceNegZ)[3 * (n * n - 1)], 9.0f);
  // In a horizontal cross the −Z square (column 3, row 1) is not rotated.
  const std::string q = temp_path("hcross_mark.exr");
  write_test_exr(q, 4 * n, 3 * n, {"R", "G", "B"}, Imf::FLOAT,
                 [=](int x, int y, int) { return (x == 3 * n && y == n) ? 9.0f : 1.0f; });
  EXPECT_EQ(load_cubemap_cross_exr(q).face(kFaceNegZ)[0], 9.0f);
}

TEST(ExrIo, CrossUnusedSquaresAreNotValidated) {
  const int n = 4;
  const std::string p = temp_path("hcross_nan_corner.exr");
  write_test_exr(p, 4 * n, 3 * n, {"R", "G", "B"}, Imf::FLOAT, [=](int x, int y, int) {
    return (x < n && y < n) ? std::numeric_limits<float>::quiet_NaN() : 1.0f;  // unused square
  });
  EXPECT_NO_THROW(load_envmap(p, "auto"));
  const std::string q = temp_path("not_a_cross.exr");
  write_test_exr(q, 10, 3, {"R", "G", "B"}, Imf::FLOAT, constant(1));
  EXPECT_NE(error_of([&] { load_envmap(q, "cubemap-cross"); }).find("4:3"), std::string::npos);
  EXPECT_NE(error_of([&] { load_envmap(q, "spherical"); }).find("unknown layout"),
            std::string::npos);
}

// Real data, when `make envmaps` has unpacked Blender's studio lights: every file loads, the
// DWAB noise is accepted and counted.
TEST(ExrIo, RealBlenderStudioLightsLoad) {
  const std::string dir = "assets/envmaps";
  if (!std::filesystem::is_directory(dir)) GTEST_SKIP() << "no " << dir << " (run `make envmaps`)";
  int files = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir)) {
    if (e.path().extension() != ".exr") continue;
    const EnvMap m = load_envmap(e.path().string(), "latlong");
    const EnvMapStats s = envmap_stats(m);
    EXPECT_GE(s.min.x, 0.0);
    EXPECT_GT(s.power.x, 0.0);
    ++files;
  }
  if (files == 0) GTEST_SKIP() << "no .exr files in " << dir;
}

}  // namespace
}  // namespace prt
