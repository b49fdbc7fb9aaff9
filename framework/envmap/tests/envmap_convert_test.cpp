// Tests for envmap/envmap_convert.h: a light at d stays at d, power is kept, smooth maps
// survive a round trip.
#include "envmap/envmap_convert.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <numbers>
#include <vector>

#include <glm/geometric.hpp>
#include <gtest/gtest.h>

#include "envmap/envmap.h"
#include "envmap/procedural_envmap.h"

namespace prt {
namespace {

// A disc light of angular radius r around d, radiance 1000, on a black background.
RadianceFn disc(const glm::dvec3& d, double r_deg) {
  const glm::dvec3 c = glm::normalize(d);
  const double cr = std::cos(r_deg * std::numbers::pi / 180);
  return [=](const glm::dvec3& w) { return glm::dvec3(glm::dot(w, c) >= cr ? 1000.0 : 0.0); };
}

// Radiance-and-solid-angle weighted mean direction of a map, and its total power (channel R).
glm::dvec3 centroid(const EnvMap& m, double* power) {
  glm::dvec3 sum(0.0);
  double p = 0;
  for (size_t i = 0; i < m.texel_count(); ++i) {
    const EnvTexel t = m.texel(i);
    sum += t.radiance.x * t.solid_angle * t.dir;
    p += t.radiance.x * t.solid_angle;
  }
  *power = p;
  return glm::normalize(sum);
}

double angle_deg(const glm::dvec3& a, const glm::dvec3& b) {
  return std::acos(std::clamp(glm::dot(glm::normalize(a), glm::normalize(b)), -1.0, 1.0)) * 180 /
         std::numbers::pi;
}

std::vector<glm::dvec3> test_directions() {
  std::vector<glm::dvec3> d = {{1, 0, 0},   {-1, 0, 0},  {0, 1, 0},         {0, -1, 0},
                               {0, 0, 1},   {0, 0, -1},  {1, 1, 1},         {-1, 1, -1},
                               {1, -1, -1}, {-1, -1, 1}, {0.3, -0.2, 0.93}, {1, 1, 0}};
  return d;
}

TEST(EnvmapConvert, CubemapLightStaysPutInLatLong) {
  for (const glm::dvec3& d : test_directions()) {
    const RadianceFn fn = disc(d, 6);
    const double exact_power =
        1000 * 2 * std::numbers::pi * (1 - std::cos(6 * std::numbers::pi / 180));
    const EnvMap cube = bake_envmap(fn, EnvLayout::Cubemap, 32, 8, "test");
    const EnvMap ll = resample_to_latlong(cube, 128, 64, 3);
    double p_cube, p_ll;
    const glm::dvec3 c_cube = centroid(cube, &p_cube), c_ll = centroid(ll, &p_ll);
    // Texels are ~2.8° (cube 32) and 2.8° (lat-long 128×64); a symmetric disc's centroid is
    // within a fraction of that: 0.5°.
    EXPECT_LT(angle_deg(c_cube, d), 0.5) << d.x << " " << d.y << " " << d.z;
    EXPECT_LT(angle_deg(c_ll, d), 0.5) << d.x << " " << d.y << " " << d.z;
    // Power: baking with 8×8 sub-samples is within 3% of exact (a disc of ~4 texels radius
    // counted on a sub-sample lattice: Gauss-circle error); bilinear resampling keeps it
    // within another 5% (it spreads the edge, it does not lose it).
    EXPECT_NEAR(p_cube / exact_power, 1.0, 0.03);
    EXPECT_NEAR(p_ll / p_cube, 1.0, 0.05);
    // The brightest lat-long texel is at d (its texel contains d or touches it).
    EXPECT_GT(ll.lookup(glm::normalize(d)).x, 500.0);
  }
}

TEST(EnvmapConvert, LatLongLightStaysPutInCubemap) {
  for (const glm::dvec3& d : test_directions()) {
    const EnvMap ll = bake_envmap(disc(d, 6), EnvLayout::LatLong, 32, 4, "test");  // 128×64
    const EnvMap cube = resample_to_cubemap(ll, 32, 3);
    double p_ll, p_cube;
    const glm::dvec3 c_ll = centroid(ll, &p_ll), c_cube = centroid(cube, &p_cube);
    EXPECT_LT(angle_deg(c_ll, d), 0.5);
    EXPECT_LT(angle_deg(c_cube, d), 0.5) << d.x << " " << d.y << " " << d.z;
    EXPECT_NEAR(p_cube / p_ll, 1.0, 0.05);
    EXPECT_GT(cube.lookup(glm::normalize(d)).x, 500.0);
  }
}

TEST(EnvmapConvert, SmoothMapRoundTrip) {
  // L = 2 + x·y + z: smooth, so cube → lat-long → cube is accurate to the bilinear error,
  // O(h²·|∇²L|) with h ≈ 0.05 rad here: below 1e-2.
  const RadianceFn fn = [](const glm::dvec3& d) {
    return glm::dvec3(2 + d.x * d.y + d.z, 1.0, 0.5);
  };
  const EnvMap cube = bake_envmap(fn, EnvLayout::Cubemap, 32, 1, "test");
  const EnvMap back = resample_to_cubemap(resample_to_latlong(cube, 256, 128, 1), 32, 1);
  double worst = 0;
  for (size_t i = 0; i < cube.texel_count(); ++i)
    worst = std::max(worst, std::abs(back.texel(i).radiance.x - cube.texel(i).radiance.x));
  EXPECT_LT(worst, 1e-2);
}

TEST(EnvmapConvert, ColoredFacesLandOnTheRightSide) {
  // The −Z face is yellow; in lat-long −Z is the image centre (u = 0.5, v = 0.5).
  const EnvMap cube = make_procedural_envmap("colored-faces", 8, {});
  const EnvMap ll = resample_to_latlong(cube, 64, 32, 1);
  const size_t centre = 3 * (16 * 64 + 32);
  EXPECT_NEAR(ll.pixels()[centre], 1.0, 1e-6);      // R
  EXPECT_NEAR(ll.pixels()[centre + 1], 1.0, 1e-6);  // G
  EXPECT_NEAR(ll.pixels()[centre + 2], 0.0, 1e-6);  // B
  // u = 0.75 (+X) is red, u = 0.25 (−X) cyan.
  EXPECT_NEAR(ll.pixels()[3 * (16 * 64 + 48)], 1.0, 1e-6);
  EXPECT_NEAR(ll.pixels()[3 * (16 * 64 + 48) + 1], 0.0, 1e-6);
  EXPECT_NEAR(ll.pixels()[3 * (16 * 64 + 16)], 0.0, 1e-6);
  EXPECT_NEAR(ll.pixels()[3 * (16 * 64 + 16) + 2], 1.0, 1e-6);
}

}  // namespace
}  // namespace prt

namespace prt {
namespace {

// The bakes run rows in parallel: the texels must not depend on the thread count (each texel is
// its own sum). One thread against four, bit for bit, both layouts.
TEST(EnvmapConvert, BakesAreTheSameOnAnyNumberOfThreads) {
  const RadianceFn fn = disc(glm::dvec3(0.3, 0.8, -0.5), 7.0);
  auto bake_both = [&](const char* threads) {
    setenv("PRTLAB_THREADS", threads, 1);
    std::vector<EnvMap> m;
    m.push_back(bake_latlong(96, 48, 3, fn, "test"));
    m.push_back(bake_cubemap(24, 3, fn, "test"));
    unsetenv("PRTLAB_THREADS");
    return m;
  };
  const std::vector<EnvMap> one = bake_both("1"), four = bake_both("4");
  for (size_t k = 0; k < one.size(); ++k) {
    ASSERT_EQ(one[k].texel_count(), four[k].texel_count());
    size_t lit = 0;
    for (size_t i = 0; i < one[k].texel_count(); ++i) {
      const glm::dvec3 a = one[k].texel(i).radiance, b = four[k].texel(i).radiance;
      ASSERT_TRUE(a == b) << "map " << k << ", texel " << i;
      lit += a.x > 0;
    }
    EXPECT_GT(lit, 0u) << "map " << k << " never saw the light";
  }
}

}  // namespace
}  // namespace prt
