// The framework's side of light extraction: the cone helper Part 7 is given (ConeTexels), the
// driver (extract_lights) with lessons made up here — a stub, one that returns bad numbers, one
// that reports a canned light — and the shading of the lights. The method itself (peaks, cones,
// powers on known maps) is tested on the reference lesson: reference/prt/tests/.
#include "lights/light_extraction.h"

#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>

#include <glm/geometric.hpp>
#include <gtest/gtest.h>

#include "core/error.h"
#include "envmap/envmap.h"
#include "lights/cone_texels.h"

namespace prt {
namespace {

EnvMap constant_map(const glm::vec3& c, int W = 64, int H = 32) {
  std::vector<float> rgb;
  for (int i = 0; i < W * H; ++i) rgb.insert(rgb.end(), {c.x, c.y, c.z});
  return EnvMap::latlong(W, H, std::move(rgb), "test");
}

TEST(ConeTexels, SortedByAngleWithTheRingMeanAsFill) {
  const EnvMap env = constant_map({0.5f, 1.0f, 2.0f});
  const glm::dvec3 axis = glm::normalize(glm::dvec3(0.3, 0.8, -0.5));
  const double max_angle = 0.6;
  const ConeTexels near(env, axis, max_angle);
  ASSERT_GT(near.size(), 10u);
  size_t inside = 0;  // every texel within max_angle, counted directly
  for (size_t i = 0; i < env.texel_count(); ++i)
    if (angle_between(env.texel(i).dir, axis) <= max_angle) ++inside;
  EXPECT_EQ(near.size(), inside);
  for (size_t k = 1; k < near.size(); ++k) EXPECT_LE(near.angle(k - 1), near.angle(k));
  for (size_t k = 0; k < near.size(); ++k) {
    EXPECT_EQ(near.texel(k).dir, env.texel(near.index(k)).dir);
    EXPECT_NEAR(near.angle(k), angle_between(near.texel(k).dir, axis), 1e-15);
  }
  EXPECT_EQ(near.count_within(near.angle(3)), 4u);  // ties aside: angles are distinct here
  glm::dvec3 f(-1.0);
  ASSERT_TRUE(near.fill(0.3, &f));  // a constant map's ring mean is the constant
  EXPECT_NEAR(f.x, 0.5, 1e-12);
  EXPECT_NEAR(f.z, 2.0, 1e-12);
  EXPECT_FALSE(near.fill(0.5, &f));   // the ring (0.5, 0.75] reaches past max_angle
  EXPECT_FALSE(near.fill(1e-6, &f));  // no texel in a ring that thin
}

TEST(ConeTexels, FillIsSolidAngleWeighted) {
  // Two bands of a lat-long map: rows 0-15 radiance 1, rows 16-31 radiance 3. About the equator
  // the ring's mean is (1·Ω_north + 3·Ω_south) / (Ω_north + Ω_south), Ω summed from the texels.
  std::vector<float> rgb;
  for (int y = 0; y < 32; ++y)
    for (int x = 0; x < 64; ++x) {
      const float v = y < 16 ? 1.0f : 3.0f;
      rgb.insert(rgb.end(), {v, v, v});
    }
  const EnvMap env = EnvMap::latlong(64, 32, std::move(rgb), "bands");
  const glm::dvec3 axis = env.texel(16 * 64 + 5).dir;  // just south of the equator
  const ConeTexels near(env, axis, 1.0);
  double wn = 0, ws = 0;
  for (size_t i = 0; i < env.texel_count(); ++i) {
    const double a = angle_between(env.texel(i).dir, axis);
    if (a > 0.4 && a <= 0.6) (env.texel(i).radiance.x < 2 ? wn : ws) += env.texel(i).solid_angle;
  }
  glm::dvec3 f;
  ASSERT_TRUE(near.fill(0.4, &f));
  EXPECT_NEAR(f.x, (wn + 3 * ws) / (wn + ws), 1e-12);
}

Lesson lesson_with(std::function<void(const EnvMap&, const LightSearch&, float*, FoundLight*)> fn) {
  Lesson l;
  l.name = "test";
  l.extract_light = std::move(fn);
  return l;
}

TEST(ExtractLights, AStubExtractsNothingAndLeavesTheMap) {
  const EnvMap env = constant_map({1, 1, 1});
  int calls = 0;
  const Lesson stub = lesson_with([&](const EnvMap&, const LightSearch&, float*, FoundLight*) {
    ++calls;  // a stub: warns (PRT_TODO) and returns the FoundLight as given
  });
  const LightExtraction x = extract_lights(stub, env, {1, 0.05, 20});
  EXPECT_EQ(calls, 1);
  EXPECT_TRUE(x.lights.empty());
  EXPECT_NE(x.note.find("found no peak (not implemented yet?)"), std::string::npos) << x.note;
  EXPECT_EQ(x.residual.pixels(), env.pixels());
  EXPECT_THROW(extract_lights(Lesson{}, env), std::logic_error);  // no part at all
}

TEST(ExtractLights, BadNumbersFromTheLessonNameThePart) {
  const EnvMap env = constant_map({1, 1, 1});
  const auto with = [&](FoundLight f, float texel0 = 1.0f) {
    return lesson_with([=](const EnvMap&, const LightSearch&, float* res, FoundLight* out) {
      *out = f;
      res[0] = texel0;
    });
  };
  FoundLight nan;
  nan.peak = 3, nan.cone_radius = 0.1, nan.direction = {0, 1, 0};
  nan.power = {std::numeric_limits<double>::quiet_NaN(), 0, 0};
  FoundLight off_map;
  off_map.peak = env.texel_count();
  FoundLight not_unit = nan;
  not_unit.power = {1, 1, 1}, not_unit.direction = {0, 2, 0};
  FoundLight past_cap = not_unit;
  past_cap.direction = {0, 1, 0}, past_cap.cone_radius = 1.0;  // the cap is 20° = 0.35 rad
  for (const FoundLight& f : {nan, off_map, not_unit, past_cap}) {
    try {
      extract_lights(with(f), env, {1, 0.05, 20});
      ADD_FAILURE() << "no error for peak " << f.peak;
    } catch (const NumericError& e) {
      EXPECT_NE(std::string(e.what()).find("extract_light"), std::string::npos) << e.what();
    }
  }
  FoundLight fine = not_unit;
  fine.direction = {0, 1, 0};
  EXPECT_THROW(
      extract_lights(with(fine, std::numeric_limits<float>::infinity()), env, {1, 0.05, 20}),
      NumericError);
}

TEST(ExtractLights, TheLessonsLightAndResidualAreKeptAndTheSearchMovesOn) {
  // A made-up lesson on a map with two bright texels: call 1 reports the first as not compact
  // (the framework must then skip its whole cone), call 2 reports the second as a light with a
  // made-up cone and power and zeroes it in the residual, call 3 must see the map without it
  // and reports a dim texel (the framework's peak test stops there).
  std::vector<float> rgb(64 * 32 * 3, 1.0f);
  const size_t a = 10 * 64 + 20, b = 20 * 64 + 50;
  for (int c = 0; c < 3; ++c) rgb[3 * a + c] = 1000.0f, rgb[3 * b + c] = 900.0f;
  const EnvMap env = EnvMap::latlong(64, 32, rgb, "test");
  int calls = 0;
  const Lesson fake =
      lesson_with([&](const EnvMap& so_far, const LightSearch& s, float* res, FoundLight* f) {
        ++calls;
        EXPECT_NEAR(s.max_radius, 20 * std::numbers::pi / 180, 1e-15);
        if (calls == 1) {
          EXPECT_EQ(s.skip[a], 0);
          f->peak = a;  // cone_radius 0: not compact
        } else if (calls == 2) {
          EXPECT_EQ(s.skip[a], 1);  // the examined cone (the cap, 20°) is skipped...
          EXPECT_EQ(s.skip[a + 1], 1);
          EXPECT_EQ(s.skip[b], 0);  // ...and nothing far from it
          EXPECT_EQ(so_far.texel(b).radiance.x, 900.0);
          f->peak = b, f->cone_radius = 0.05, f->direction = so_far.texel(b).dir;
          f->power = {7, 8, 9}, f->angular_radius = 0.01;
          for (int c = 0; c < 3; ++c) res[3 * b + c] = 0.0f;
        } else {
          EXPECT_EQ(s.skip[b], 0);  // a light kept is cut out of the map, not skipped
          EXPECT_EQ(so_far.texel(b).radiance.x, 0.0);
          f->peak = 0;  // radiance 1 < 10x the mean: the search stops
        }
      });
  const LightExtraction x = extract_lights(fake, env, {2, 0.05, 20});
  EXPECT_EQ(calls, 3);
  ASSERT_EQ(x.lights.size(), 1u) << x.note;
  const ExtractedLight& L = x.lights[0];
  EXPECT_EQ(L.power, glm::dvec3(7, 8, 9));
  EXPECT_EQ(L.peak_texel, b);
  EXPECT_EQ(L.cone_radius, 0.05);
  EXPECT_NEAR(L.solid_angle, 2 * std::numbers::pi * (1 - std::cos(0.01)), 1e-15);
  EXPECT_NEAR(L.energy_fraction, rgb_luminance({7, 8, 9}) / x.map_energy, 1e-15);
  ASSERT_EQ(x.examined.size(), 1u);
  EXPECT_EQ(x.examined[0].peak_texel, a);
  EXPECT_EQ(x.examined[0].cone_radius, 0.0);
  EXPECT_EQ(x.residual.texel(b).radiance, glm::dvec3(0.0));
  EXPECT_EQ(x.residual.texel(a).radiance, glm::dvec3(1000.0));  // not compact: left to PRT
  EXPECT_NE(x.note.find("no texel left brighter"), std::string::npos) << x.note;
}

TEST(ExtractLights, ShadeLightsIsTheLambertSum) {
  ExtractedLight a, b;
  a.direction = {0, 1, 0}, a.power = {3, 2, 1};
  b.direction = glm::normalize(glm::dvec3(1, 1, 0)), b.power = {1, 1, 1};
  const glm::dvec3 n(0, 1, 0);
  const glm::dvec3 s = shade_lights({a, b}, n, 0.5, {1.0, 0.25});
  const glm::dvec3 want =
      0.5 / std::numbers::pi * (glm::dvec3(3, 2, 1) + 0.25 * std::sqrt(0.5) * glm::dvec3(1));
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(s[c], want[c], 1e-15);
  EXPECT_EQ(shade_lights({a}, -n, 0.5), glm::dvec3(0.0));  // below the horizon: clamped
  const auto r = rotate_lights({a}, glm::dmat3(1, 0, 0, 0, 0, 1, 0, -1, 0));  // +90° about X
  EXPECT_NEAR(glm::length(r[0].direction - glm::dvec3(0, 0, 1)), 0, 1e-15);
}

}  // namespace
}  // namespace prt
