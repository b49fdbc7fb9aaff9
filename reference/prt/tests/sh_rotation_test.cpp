// Tests of the Part 6 reference (rotate_sh_bands12) against the framework's
// Ivanic–Ruedenberg rotation and against the definition L'(ω) = L(R⁻¹ω).
#include "sh/sh_rotation.h"

#include <cmath>
#include <numbers>
#include <vector>

#include <glm/geometric.hpp>
#include <glm/mat3x3.hpp>
#include <gtest/gtest.h>

#include "sampling/pcg32.h"
#include "sh/sh.h"
#include "transfer/lesson.h"

namespace prt {
namespace {

glm::dmat3 random_rotation(Pcg32& rng) {
  // Axis–angle (Rodrigues) from a uniform axis and angle.
  const double z = 2 * rng.next_double() - 1, phi = 2 * std::numbers::pi * rng.next_double();
  const double s = std::sqrt((1 - z) * (1 + z));
  const glm::dvec3 a(s * std::cos(phi), s * std::sin(phi), z);
  const double t = 2 * std::numbers::pi * rng.next_double();
  const glm::dmat3 K(0, a.z, -a.y, -a.z, 0, a.x, a.y, -a.x, 0);  // columns of [a]×
  return glm::dmat3(1.0) + std::sin(t) * K + (1 - std::cos(t)) * K * K;
}

std::vector<double> rotate(const glm::dmat3& R, const std::vector<double>& in) {
  std::vector<double> out(9, 0.0);
  parts::rotate_sh_bands12(R, in.data(), out.data());
  return out;
}

TEST(RefShRotation, MatchesFrameworkRotation) {
  Pcg32 rng(2021, 6);
  double worst = 0;
  for (int trial = 0; trial < 50; ++trial) {
    const glm::dmat3 R = random_rotation(rng);
    std::vector<double> in(9);
    for (double& v : in) v = 2 * rng.next_double() - 1;
    const std::vector<double> got = rotate(R, in), want = ShRotation(R, 2).apply(in);
    for (int k = 0; k < 9; ++k) worst = std::max(worst, std::abs(got[k] - want[k]));
  }
  // Two independent constructions of the same 3×3 and 5×5 orthogonal matrices: rounding of
  // a 5×5 elimination on O(1) entries, ~1e-15; the handout promises ~1e-12.
  EXPECT_LE(worst, 1e-12);
}

TEST(RefShRotation, DefinitionAtRandomDirections) {
  Pcg32 rng(7, 6);
  const glm::dmat3 R = random_rotation(rng);
  std::vector<double> in(9);
  for (double& v : in) v = rng.next_double() - 0.5;
  const std::vector<double> out = rotate(R, in);
  for (int i = 0; i < 20; ++i) {
    const double z = 2 * rng.next_double() - 1, phi = 2 * std::numbers::pi * rng.next_double();
    const double s = std::sqrt((1 - z) * (1 + z));
    const glm::dvec3 w(s * std::cos(phi), s * std::sin(phi), z);
    EXPECT_NEAR(eval_sh_sum(2, out.data(), w), eval_sh_sum(2, in.data(), glm::transpose(R) * w),
                1e-13);
  }
}

TEST(RefShRotation, IdentityBandZeroAndEnergy) {
  std::vector<double> in = {0.7, -0.1, 0.2, 0.3, 0.05, -0.4, 0.6, 0.25, -0.15};
  const std::vector<double> same = rotate(glm::dmat3(1.0), in);
  for (int k = 0; k < 9; ++k) EXPECT_NEAR(same[k], in[k], 1e-14);
  Pcg32 rng(3, 6);
  const std::vector<double> out = rotate(random_rotation(rng), in);
  EXPECT_EQ(out[0], in[0]);
  auto energy = [](const std::vector<double>& v, int l) {
    double e = 0;
    for (int k = l * l; k < sh_count(l); ++k) e += v[k] * v[k];
    return e;
  };
  for (int l = 1; l <= 2; ++l) EXPECT_NEAR(energy(out, l), energy(in, l), 1e-14) << "l=" << l;
}

TEST(RefShRotation, DirectionOfRotationAndComposition) {
  // A light lobe around +Z, environment turned by Rx(90°): it must now come from −Y
  // (rotating by R⁻¹ instead would send it to +Y).
  const glm::dmat3 Rx = rotation_from_euler_xyz_deg({90, 0, 0});
  const std::vector<double> lobe = eval_sh(2, glm::dvec3(0, 0, 1));
  const std::vector<double> turned = rotate(Rx, lobe);
  EXPECT_NEAR(eval_sh_sum(2, turned.data(), {0, -1, 0}), eval_sh_sum(2, lobe.data(), {0, 0, 1}),
              1e-13);
  EXPECT_LT(eval_sh_sum(2, turned.data(), {0, 1, 0}), eval_sh_sum(2, turned.data(), {0, -1, 0}));
  // Two 90° turns about Y equal one 180° turn.
  const glm::dmat3 Ry90 = rotation_from_euler_xyz_deg({0, 90, 0});
  const glm::dmat3 Ry180 = rotation_from_euler_xyz_deg({0, 180, 0});
  std::vector<double> in = {0.7, -0.1, 0.2, 0.3, 0.05, -0.4, 0.6, 0.25, -0.15};
  const std::vector<double> twice = rotate(Ry90, rotate(Ry90, in)), once = rotate(Ry180, in);
  for (int k = 0; k < 9; ++k) EXPECT_NEAR(twice[k], once[k], 1e-13) << "k=" << k;
}

}  // namespace
}  // namespace prt
