// Light extraction (lights/light_extraction.h driving the reference lesson's Part 7,
// extract_light) on maps whose answer is known by construction: a disc sun on a constant sky (the
// sun's power is Σ over the disc's texels of (S − C)·ΔΩ, computed here from the lat-long band
// weights, independently of the code under test), two suns, an overcast sky; and energy
// conservation, residual + lights = original, to 1e-6 relative.
#include "lights/light_extraction.h"

#include <cmath>
#include <filesystem>
#include <functional>
#include <numbers>

#include <glm/geometric.hpp>
#include <gtest/gtest.h>

#include "envmap/exr_io.h"
#include "test_helpers.h"

namespace prt {
namespace {

const glm::dvec3 kSky(0.5, 0.6, 0.8);

glm::dvec3 dir_deg(double elevation, double azimuth) {  // scenes.md: azimuth from −Z towards +X
  const double e = elevation * std::numbers::pi / 180, a = azimuth * std::numbers::pi / 180;
  return {std::cos(e) * std::sin(a), std::sin(e), -std::cos(e) * std::cos(a)};
}

double angle_deg(const glm::dvec3& a, const glm::dvec3& b) {
  return std::atan2(glm::length(glm::cross(a, b)), glm::dot(a, b)) * 180 / std::numbers::pi;
}

struct Disc {
  glm::dvec3 dir;
  double radius_deg;
  glm::dvec3 radiance;
};

/// A W×H lat-long map: kSky, with each disc's radiance where a texel centre lies inside it.
EnvMap latlong_with(const std::vector<Disc>& discs, int W = 512, int H = 256) {
  std::vector<float> rgb;
  for (int y = 0; y < H; ++y)
    for (int x = 0; x < W; ++x) {
      const glm::dvec3 d = latlong_to_direction((x + 0.5) / W, (y + 0.5) / H);
      glm::dvec3 c = kSky;
      for (const Disc& s : discs)
        if (angle_deg(d, s.dir) < s.radius_deg) c = s.radiance;
      rgb.insert(rgb.end(), {float(c.x), float(c.y), float(c.z)});
    }
  return EnvMap::latlong(W, H, std::move(rgb), "test");
}

/// Σ over texels inside the disc of (S − C)·ΔΩ, with ΔΩ = (2π/W)(cos θ_j − cos θ_{j+1}).
glm::dvec3 expected_power(const Disc& s, int W = 512, int H = 256) {
  glm::dvec3 p(0.0);
  for (int y = 0; y < H; ++y) {
    const double w =
        2 * std::numbers::pi / W *
        (std::cos(std::numbers::pi * y / H) - std::cos(std::numbers::pi * (y + 1) / H));
    for (int x = 0; x < W; ++x)
      if (angle_deg(latlong_to_direction((x + 0.5) / W, (y + 0.5) / H), s.dir) < s.radius_deg)
        p += (glm::dvec3(glm::vec3(s.radiance)) - glm::dvec3(glm::vec3(kSky))) * w;
  }
  return p;
}

glm::dvec3 map_power(const EnvMap& env) {
  glm::dvec3 p(0.0);
  // Summed back to front: the map's power, ∫ L dω, as the residual check needs it.
  for (size_t n = env.texel_count(); n-- > 0;)
    p += env.texel(n).radiance * env.texel(n).solid_angle;
  return p;
}

/// residual + Σ lights = original, per channel, relative to the original's power.
void expect_conserved(const EnvMap& env, const LightExtraction& x) {
  glm::dvec3 sum = map_power(x.residual);
  for (const auto& l : x.lights) sum += l.power;
  const glm::dvec3 orig = map_power(env);
  for (int c = 0; c < 3; ++c)
    EXPECT_LE(std::abs(sum[c] - orig[c]), 1e-6 * orig[c]) << "channel " << c;
}

TEST(LightExtraction, SyntheticSunDirectionPowerAndSize) {
  const Disc sun{dir_deg(40, 30), 3.0, {2000, 1800, 1600}};
  const EnvMap env = latlong_with({sun});
  const LightExtraction x = extract_lights(lesson(), env);
  ASSERT_EQ(x.lights.size(), 1u) << x.note;
  const ExtractedLight& L = x.lights[0];
  EXPECT_LT(angle_deg(L.direction, sun.dir), sun.radius_deg);  // the bound
  EXPECT_LT(angle_deg(L.direction, sun.dir), 0.2);             // what the centroid achieves
  const glm::dvec3 want = expected_power(sun);
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(L.power[c], want[c], 0.01 * want[c]) << "channel " << c;
  // The ring is pure sky, so the fill is the sky and the power exact up to float texels.
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(L.power[c], want[c], 1e-9 * want[c]) << "channel " << c;
  // A uniform disc of radius r: √(2⟨θ²⟩) = r (texels 0.7° wide blur it a little).
  EXPECT_NEAR(L.angular_radius * 180 / std::numbers::pi, sun.radius_deg, 0.15 * sun.radius_deg);
  EXPECT_GE(L.cone_radius * 180 / std::numbers::pi, sun.radius_deg);
  EXPECT_GT(L.energy_fraction, 0.5);
  expect_conserved(env, x);
  // Nothing bright is left in the residual: the disc became sky.
  for (float v : x.residual.pixels()) EXPECT_LE(v, 0.81f);
}

TEST(LightExtraction, SyntheticSunOnACubemap) {
  const Disc sun{dir_deg(25, -120), 4.0, {900, 900, 900}};
  constexpr int res = 96;
  std::array<std::vector<float>, 6> faces;
  const EnvMap probe =
      EnvMap::cubemap(res,
                      {std::vector<float>(res * res * 3), std::vector<float>(res * res * 3),
                       std::vector<float>(res * res * 3), std::vector<float>(res * res * 3),
                       std::vector<float>(res * res * 3), std::vector<float>(res * res * 3)},
                      "probe");
  glm::dvec3 want(0.0);
  for (size_t i = 0; i < probe.texel_count(); ++i) {
    const EnvTexel t = probe.texel(i);
    const bool in = angle_deg(t.dir, sun.dir) < sun.radius_deg;
    const glm::dvec3 c = in ? sun.radiance : kSky;
    if (in) want += (sun.radiance - glm::dvec3(glm::vec3(kSky))) * t.solid_angle;
    faces[i / (res * res)].insert(faces[i / (res * res)].end(),
                                  {float(c.x), float(c.y), float(c.z)});
  }
  const EnvMap env = EnvMap::cubemap(res, std::move(faces), "test");
  const LightExtraction x = extract_lights(lesson(), env);
  ASSERT_EQ(x.lights.size(), 1u) << x.note;
  EXPECT_LT(angle_deg(x.lights[0].direction, sun.dir), 0.3);
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(x.lights[0].power[c], want[c], 0.01 * want[c]);
  EXPECT_EQ(x.residual.layout(), EnvLayout::Cubemap);
  expect_conserved(env, x);
}

TEST(LightExtraction, OvercastGivesNoLightAndAnUnchangedMap) {
  const EnvMap env = latlong_with({});
  const LightExtraction x = extract_lights(lesson(), env);
  EXPECT_TRUE(x.lights.empty());
  EXPECT_NE(x.note.find("no texel left brighter"), std::string::npos) << x.note;
  EXPECT_EQ(x.residual.pixels(), env.pixels());
  // A faint, broad glow: bright enough to be a peak, too weak to pass the 5% threshold.
  const EnvMap glow = latlong_with({{dir_deg(60, 0), 1.5, {10, 10, 10}}});
  const LightExtraction g = extract_lights(lesson(), glow);
  EXPECT_TRUE(g.lights.empty()) << g.note;
  EXPECT_NE(g.note.find("< threshold"), std::string::npos) << g.note;
  EXPECT_EQ(extract_lights(lesson(), glow, {1, 0.05, 20}).lights.size(), 1u);  // asked for: taken
}

TEST(LightExtraction, TwoSunsFarApartAreTwoLightsBrightestFirst) {
  const Disc a{dir_deg(50, 20), 2.5, {1500, 1500, 1500}},
      b{dir_deg(20, 200), 3.0, {3000, 2500, 2000}};
  const EnvMap env = latlong_with({a, b});
  const LightExtraction x = extract_lights(lesson(), env);
  ASSERT_EQ(x.lights.size(), 2u) << x.note;
  EXPECT_LT(angle_deg(x.lights[0].direction, b.dir), 0.3);  // b carries more
  EXPECT_LT(angle_deg(x.lights[1].direction, a.dir), 0.3);
  expect_conserved(env, x);
  LightExtractionOptions one;
  one.count = 1;
  const LightExtraction y = extract_lights(lesson(), env, one);
  ASSERT_EQ(y.lights.size(), 1u);
  EXPECT_LT(angle_deg(y.lights[0].direction, b.dir), 0.3);
  expect_conserved(env, y);
  LightExtractionOptions none;
  none.count = 0;
  EXPECT_TRUE(extract_lights(lesson(), env, none).lights.empty());
}

TEST(LightExtraction, TwoSunsCloseTogetherMergeIntoOne) {  // the documented failure case
  const Disc a{dir_deg(45, 0), 1.5, {2000, 2000, 2000}}, b{dir_deg(45, 6), 1.5, {2000, 2000, 2000}};
  const EnvMap env = latlong_with({a, b});
  const LightExtraction x = extract_lights(lesson(), env);
  ASSERT_EQ(x.lights.size(), 1u) << x.note;
  const glm::dvec3 mid = glm::normalize(a.dir + b.dir);
  EXPECT_LT(angle_deg(x.lights[0].direction, mid), 0.5);
  const glm::dvec3 both = expected_power(a) + expected_power(b);
  EXPECT_NEAR(x.lights[0].power.x, both.x, 0.01 * both.x);
  expect_conserved(env, x);
}

TEST(LightExtraction, BlenderCityHasOneSun) {
  const std::string path = "assets/envmaps/city.exr";
  if (!std::filesystem::exists(path)) GTEST_SKIP() << path << " not present (make envmaps)";
  const EnvMap env = load_envmap(path);
  const LightExtraction x = extract_lights(lesson(), env);
  ASSERT_GE(x.lights.size(), 1u) << x.note;
  // The peak texel of city.exr lies 47.6° up, 36° from −Z towards +X (measured on the file).
  EXPECT_LT(angle_deg(x.lights[0].direction, dir_deg(47.6, 36.0)), 1.0);
  EXPECT_GT(x.lights[0].energy_fraction, 0.2);
  EXPECT_LT(x.lights[0].angular_radius * 180 / std::numbers::pi, 3.0);
  expect_conserved(env, x);
}

}  // namespace
}  // namespace prt
