// Tests for image/tonemap.h. Expected bytes are worked out by hand from IEC 61966-2-1.
#include "image/tonemap.h"

#include <cmath>
#include <limits>
#include <string>

#include <gtest/gtest.h>

#include "core/error.h"

namespace prt {
namespace {

TEST(Tonemap, SrgbOetfKnownValues) {
  EXPECT_EQ(srgb_oetf(0.0), 0.0);
  EXPECT_DOUBLE_EQ(srgb_oetf(1.0), 1.0);  // 1.055 − 0.055
  // Breakpoint: both branches meet at 0.0031308 → 0.040449936 (12.92 · 0.0031308).
  EXPECT_NEAR(srgb_oetf(0.0031308), 0.040449936, 1e-9);
  // Continuity: with the published rounded constants the branches meet to 2.9e-8, not exactly.
  EXPECT_NEAR(1.055 * std::pow(0.0031308, 1 / 2.4) - 0.055, 0.040449936, 5e-8);
  EXPECT_NEAR(srgb_oetf(std::nextafter(0.0031308, 1.0)), 0.040449936, 5e-8);
  // 0.5 → 1.055·0.5^(1/2.4) − 0.055 = 0.735357; ·255 = 187.5 → 188.
  EXPECT_NEAR(srgb_oetf(0.5), 0.7353569830524495, 1e-12);
  EXPECT_EQ(tonemap_channel(0.0, 0.0), 0);
  EXPECT_EQ(tonemap_channel(1.0, 0.0), 255);
  EXPECT_EQ(tonemap_channel(0.5, 0.0), 188);
  EXPECT_EQ(tonemap_channel(0.18, 0.0),
            118);  // 18% grey: 1.055·0.18^(1/2.4) − 0.055 = 0.4614 → 117.7
}

TEST(Tonemap, ClampAndExposure) {
  EXPECT_EQ(tonemap_channel(7.0, 0.0), 255);  // clamp, not Reinhard
  EXPECT_EQ(tonemap_channel(-1.0, 0.0), 0);
  EXPECT_EQ(tonemap_channel(0.25, 1.0), 188);  // 0.25 · 2^1 = 0.5
  EXPECT_EQ(tonemap_channel(1.0, -1.0), 188);
}

TEST(Tonemap, DoubleEncodingIsDetectable) {
  // The classic mistake — OETF applied twice — gives a different byte for 0.5.
  const int twice = static_cast<int>(std::floor(255 * srgb_oetf(srgb_oetf(0.5)) + 0.5));
  EXPECT_NE(twice, 188);
  EXPECT_EQ(twice, 223);  // 1.055·0.735357^(1/2.4) − 0.055 = 0.8750 → 223.1
}

TEST(Tonemap, EotfInvertsOetf) {
  for (double v = 0.0; v <= 1.0; v += 1.0 / 64) EXPECT_NEAR(srgb_eotf(srgb_oetf(v)), v, 1e-12);
}

TEST(Tonemap, NanPixelIsAnErrorNotBlack) {
  Image img(2, 2, glm::vec3(0.5f));
  img.set(1, 0, glm::vec3(0.5f, std::numeric_limits<float>::quiet_NaN(), 0.5f));
  try {
    tonemap_to_srgb8(img, 0.0);
    FAIL() << "expected NumericError";
  } catch (const NumericError& e) {
    EXPECT_NE(std::string(e.what()).find("pixel (1, 0) channel G is NaN"), std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace prt
