// prtlab/sampling/pcg32.h — the one random number generator of prtlab.
//
// References
//   [ONeill14] M. E. O'Neill, "PCG: A Family of Simple Fast Space-Efficient Statistically Good
//              Algorithms for Random Number Generation", HMC-CS-2014-0905 (2014), §6.3.1
//              (PCG-XSH-RR 64/32), and the minimal C implementation pcg_basic.c
//              (pcg32_srandom_r, pcg32_random_r, pcg32_boundedrand_r).
//
// Why PCG32: the state update and output are integer-only (64-bit multiply-add, shifts,
// rotate), so a (seed, stream) pair gives the same numbers on every compiler and machine — the
// precompute is reproducible bit for bit (std::random_device seeding made the old assignment's
// results unrepeatable; std::uniform_real_distribution is implementation-defined). `stream`
// selects one of 2^63 independent sequences, so parallel work can use seed = job, stream = id.
// Floating-point conversions take the top bits and scale by an exact power of two.
#pragma once

#include <cstdint>

namespace prt {

class Pcg32 {
 public:
  /// pcg32_srandom_r(seed, stream) of [ONeill14]'s pcg_basic.c; both are always explicit.
  Pcg32(uint64_t seed, uint64_t stream) { seed_stream(seed, stream); }

  /// Restart as Pcg32(seed, stream). Only the low 63 bits of stream matter.
  void seed_stream(uint64_t seed, uint64_t stream) {
    state_ = 0;
    inc_ = (stream << 1u) | 1u;
    next_u32();
    state_ += seed;
    next_u32();
  }

  /// Uniform 32-bit value: one LCG step, output XSH-RR of the old state.
  uint32_t next_u32() {
    const uint64_t old = state_;
    state_ = old * 6364136223846793005ULL + inc_;
    const uint32_t xorshifted = static_cast<uint32_t>(((old >> 18u) ^ old) >> 27u);
    const uint32_t rot = static_cast<uint32_t>(old >> 59u);
    return (xorshifted >> rot) | (xorshifted << ((-rot) & 31u));
  }

  /// Uniform in [0, bound) without modulo bias (pcg32_boundedrand_r: rejection of the
  /// 2^32 mod bound lowest values). bound ≥ 1.
  uint32_t next_bounded(uint32_t bound) {
    const uint32_t threshold = (-bound) % bound;
    for (;;) {
      const uint32_t r = next_u32();
      if (r >= threshold) return r % bound;
    }
  }

  /// Uniform in [0, 1) with 53 random bits: (first << 21 | second >> 11) · 2^-53, i.e. the top
  /// 53 bits of two consecutive outputs (first output most significant).
  double next_double() {
    const uint64_t hi = next_u32(), lo = next_u32();
    return static_cast<double>(((hi << 32) | lo) >> 11) * 0x1p-53;
  }

  /// Uniform in [0, 1) with 24 random bits: (output >> 8) · 2^-24.
  float next_float() { return static_cast<float>(next_u32() >> 8) * 0x1p-24f; }

 private:
  uint64_t state_ = 0, inc_ = 1;
};

}  // namespace prt
