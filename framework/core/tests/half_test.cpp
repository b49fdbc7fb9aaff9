// Tests of core/half.h and the <f2 dtype of core/npy.h: exhaustive round trip, known bit
// patterns, ties to even at every midpoint, NumPy's own conversion (tests/data/README.md), and
// the overflow error of write_npy_f16.
#include "core/half.h"

#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <string>

#include <gtest/gtest.h>

#include "core/error.h"
#include "core/npy.h"

namespace prt {
namespace {

const std::string kData = "framework/core/tests/data/";  // tests run from the repository root

bool is_half_nan(uint16_t h) { return (h & 0x7C00u) == 0x7C00u && (h & 0x3FFu) != 0; }

/// The value of a half from its definition (core/half.h's table), in double, independent of
/// half_to_float's bit shuffling.
double half_value(uint16_t h) {
  const int s = h >> 15, e = (h >> 10) & 0x1F, f = h & 0x3FF;
  const double mag = e == 0 ? std::ldexp(double(f), -24) : std::ldexp(1.0 + f / 1024.0, e - 15);
  return s ? -mag : mag;
}

TEST(Half, EveryBitPatternRoundTrips) {
  for (uint32_t h = 0; h < 65536; ++h) {
    const uint16_t b = static_cast<uint16_t>(h);
    const float f = half_to_float(b);
    if (is_half_nan(b)) {
      EXPECT_TRUE(std::isnan(f)) << std::hex << h;
      EXPECT_TRUE(is_half_nan(float_to_half(f))) << std::hex << h;
      continue;
    }
    if ((b & 0x7FFFu) == 0x7C00u) {
      EXPECT_TRUE(std::isinf(f) && std::signbit(f) == bool(b >> 15)) << std::hex << h;
    } else {
      EXPECT_EQ(double(f), half_value(b)) << std::hex << h;  // exact, by definition
    }
    EXPECT_EQ(float_to_half(f), b) << std::hex << h;
  }
}

TEST(Half, KnownValues) {
  EXPECT_EQ(float_to_half(1.0f), 0x3C00);
  EXPECT_EQ(float_to_half(65504.0f), 0x7BFF);
  EXPECT_EQ(float_to_half(kHalfMax), 0x7BFF);
  EXPECT_EQ(float_to_half(std::ldexp(1.0f, -24)), 0x0001);  // smallest subnormal
  EXPECT_EQ(float_to_half(std::ldexp(1.0f, -14)), 0x0400);  // smallest normal
  // 0.1 = 1.6 · 2⁻⁴: fraction 0.6·1024 = 614.4 → 614 = 0x266, exponent −4+15 = 11 → 0x2E66.
  EXPECT_EQ(float_to_half(0.1f), 0x2E66);
  EXPECT_EQ(float_to_half(-2.0f), 0xC000);
  EXPECT_EQ(float_to_half(0.0f), 0x0000);
  EXPECT_EQ(float_to_half(-0.0f), 0x8000);
  EXPECT_TRUE(std::signbit(half_to_float(0x8000)));
  EXPECT_EQ(float_to_half(std::numeric_limits<float>::infinity()), 0x7C00);
  EXPECT_EQ(float_to_half(-std::numeric_limits<float>::infinity()), 0xFC00);
  EXPECT_TRUE(is_half_nan(float_to_half(std::numeric_limits<float>::quiet_NaN())));
  // A float NaN whose payload lies in the 13 dropped bits must not turn into Inf.
  uint32_t low_nan = 0x7F800001u;
  float f;
  std::memcpy(&f, &low_nan, 4);
  EXPECT_TRUE(is_half_nan(float_to_half(f)));
  // Overflow: 65520 is the midpoint between 65504 and 2¹⁶; ties to even (0x7BFF is odd) → Inf.
  EXPECT_EQ(float_to_half(65519.996f), 0x7BFF);
  EXPECT_EQ(float_to_half(65520.0f), 0x7C00);
  EXPECT_EQ(float_to_half(1e10f), 0x7C00);
  // Below half the smallest subnormal: 0; exactly half (2⁻²⁵) ties to even 0; above → 0x0001.
  EXPECT_EQ(float_to_half(std::ldexp(1.0f, -26)), 0x0000);
  EXPECT_EQ(float_to_half(std::ldexp(1.0f, -25)), 0x0000);
  EXPECT_EQ(float_to_half(std::nextafter(std::ldexp(1.0f, -25), 1.0f)), 0x0001);
  EXPECT_EQ(float_to_half(-std::ldexp(1.0f, -30)), 0x8000);
  EXPECT_EQ(float_to_half(std::numeric_limits<float>::denorm_min()), 0x0000);
}

TEST(Half, TiesToEvenAtEveryMidpoint) {
  // Between adjacent positive halves h and h+1 (h up to 0x7BFE; 0x7BFF → Inf is in KnownValues)
  // the midpoint needs 12 significand bits, so it is exact in float: the midpoint goes to the
  // even one, the floats just below / above it to h / h+1 — subnormals, the subnormal→normal
  // step at 0x03FF and every binade edge included.
  for (uint32_t h = 0; h < 0x7BFF; ++h) {
    const double lo = half_value(uint16_t(h)), hi = half_value(uint16_t(h + 1));
    const float mid = static_cast<float>(0.5 * (lo + hi));
    ASSERT_EQ(double(mid), 0.5 * (lo + hi)) << std::hex << h;
    const uint16_t even = (h & 1u) ? uint16_t(h + 1) : uint16_t(h);
    EXPECT_EQ(float_to_half(mid), even) << std::hex << h;
    EXPECT_EQ(float_to_half(std::nextafter(mid, 0.0f)), h) << std::hex << h;
    EXPECT_EQ(float_to_half(std::nextafter(mid, 1e9f)), h + 1) << std::hex << h;
    EXPECT_EQ(float_to_half(-mid), even | 0x8000u) << std::hex << h;  // symmetric in the sign
  }
}

TEST(Half, MatchesNumpy) {
  const NpyArray known = read_npy(kData + "half_numpy_known.npy");
  ASSERT_EQ(known.type, NpyType::F16);
  ASSERT_EQ(known.shape, (std::vector<size_t>{12}));
  const std::vector<uint16_t> k = known.f16_bits();
  const uint16_t want[12] = {0x3C00, 0x7BFF, 0x0001, 0x2E66, 0x8000, 0x7C00,
                             0xFC00, 0,      0xC000, 0x3555, 0x0400, 0x0002};
  for (size_t i = 0; i < 12; ++i)
    if (i == 7)
      EXPECT_TRUE(is_half_nan(k[i]));
    else
      EXPECT_EQ(k[i], want[i]) << i;
  const std::vector<double> kv = known.to_f64();
  EXPECT_EQ(kv[0], 1.0);
  EXPECT_EQ(kv[1], 65504.0);
  EXPECT_EQ(kv[2], std::ldexp(1.0, -24));
  EXPECT_EQ(kv[3], 0.0999755859375);  // 0x2E66 = (1 + 614/1024) · 2⁻⁴
  EXPECT_TRUE(std::isnan(kv[7]));

  // NumPy's astype(np.float16) of 2048 floats (ties, subnormals, overflow to Inf) = ours.
  const std::vector<float> in = read_npy_checked(kData + "half_numpy_inputs.npy", {2048}).to_f32();
  const std::vector<uint16_t> np =
      read_npy_checked(kData + "half_numpy_rounded.npy", {2048}).f16_bits();
  int mismatches = 0;
  for (size_t i = 0; i < in.size(); ++i)
    if (float_to_half(in[i]) != np[i] && ++mismatches <= 5)
      ADD_FAILURE() << i << ": " << in[i] << " → " << std::hex << float_to_half(in[i]) << ", numpy "
                    << np[i];
}

TEST(NpyF16, WriteReadRoundTrip) {
  const std::string p = testing::TempDir() + "/h.npy";
  const float d[6] = {1.0f, -0.1f, 3.0e-6f, 65504.0f, 0.0f, std::ldexp(1.0f, -24)};
  write_npy_f16(p, d, {2, 3});
  const NpyArray a = read_npy_checked(p, {2, 3});
  EXPECT_EQ(a.type, NpyType::F16);
  EXPECT_EQ(a.bytes.size(), 12u);
  const std::vector<float> r = a.to_f32();
  for (int i = 0; i < 6; ++i) EXPECT_EQ(r[i], half_to_float(float_to_half(d[i]))) << i;
  EXPECT_EQ(r[0], 1.0f);
  EXPECT_EQ(r[3], 65504.0f);
  // 3e-6 is a subnormal half: absolute rounding ≤ 2⁻²⁵.
  EXPECT_LE(std::fabs(double(r[2]) - 3.0e-6), std::ldexp(1.0, -25));
}

TEST(NpyF16, OverflowIsAnErrorNamingTheFile) {
  const std::string p = testing::TempDir() + "/over.npy";
  std::remove(p.c_str());
  const float d[3] = {1.0f, -65505.0f, 2.0f};  // 65505 would round to 65504; still refused
  try {
    write_npy_f16(p, d, {3});
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), p);
    EXPECT_EQ(e.field(), "entry 1");
    EXPECT_NE(std::string(e.what()).find("65505"), std::string::npos) << e.what();
  }
  EXPECT_THROW(read_npy(p), InputError);  // nothing was written
}

}  // namespace
}  // namespace prt
