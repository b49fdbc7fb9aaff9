// prtlab/core/half.cpp — binary16 ↔ binary32 by bit manipulation (no F16C, no _Float16).
#include "core/half.h"

#include <cstring>

namespace prt {
namespace {

uint32_t bits_of(float x) {
  uint32_t u;
  std::memcpy(&u, &x, sizeof u);
  return u;
}

float float_of(uint32_t u) {
  float x;
  std::memcpy(&x, &u, sizeof x);
  return x;
}

/// q + 1 if the dropped bits `rem` (out of 2^shift) are above half, or exactly half and q odd.
uint32_t round_nearest_even(uint32_t q, uint32_t rem, int shift) {
  const uint32_t halfway = 1u << (shift - 1);
  return (rem > halfway || (rem == halfway && (q & 1u))) ? q + 1u : q;
}

}  // namespace

uint16_t float_to_half(float x) {
  const uint32_t u = bits_of(x);
  const uint16_t sign = static_cast<uint16_t>((u >> 16) & 0x8000u);
  const uint32_t a = u & 0x7FFFFFFFu;  // |x|
  if (a >= 0x7F800000u) {              // Inf, NaN
    if (a == 0x7F800000u) return sign | 0x7C00u;
    const uint32_t payload = (a >> 13) & 0x3FFu;
    return sign | 0x7C00u | (payload ? payload : 0x200u);  // never let a NaN become Inf
  }
  if (a >= 0x477FF000u) return sign | 0x7C00u;  // ≥ 65520: rounds past 65504 (ties to even Inf)
  const int e = static_cast<int>(a >> 23);      // biased float exponent
  const uint32_t m = (a & 0x7FFFFFu) | 0x800000u;  // significand with the implicit 1 (unused for 0)
  if (e < 113) {  // |x| < 2⁻¹⁴: a half subnormal (or 0), value/2⁻²⁴ = m · 2^(e−126)
    const int shift = 126 - e;    // ≥ 14
    if (shift > 24) return sign;  // |x| < 2⁻²⁵: below half the smallest subnormal → ±0
    const uint32_t q = m >> shift, rem = m & ((1u << shift) - 1u);
    return sign | static_cast<uint16_t>(round_nearest_even(q, rem, shift));  // 0x400: 2⁻¹⁴
  }
  // Normal: rebias the exponent (127 → 15) and drop 13 fraction bits; a carry out of the
  // fraction correctly bumps the exponent (at most to 0x7BFF, by the 65520 test above).
  const uint32_t q = (a - (112u << 23)) >> 13, rem = a & 0x1FFFu;
  return sign | static_cast<uint16_t>(round_nearest_even(q, rem, 13));
}

float half_to_float(uint16_t h) {
  const uint32_t sign = uint32_t(h & 0x8000u) << 16;
  const uint32_t e = (h >> 10) & 0x1Fu, f = h & 0x3FFu;
  if (e == 0) {  // ±0 and subnormals: f · 2⁻²⁴, exact in float
    const float v = static_cast<float>(f) * 5.9604644775390625e-8f;  // 2⁻²⁴
    return sign ? -v : v;
  }
  if (e == 31) return float_of(sign | 0x7F800000u | (f << 13));  // Inf, NaN (payload kept)
  return float_of(sign | ((e + 112u) << 23) | (f << 13));
}

}  // namespace prt
