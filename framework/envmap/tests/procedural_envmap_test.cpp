// Tests for envmap/procedural_envmap.h. Expected values are from the parameter table in the
// header, worked out by hand.
#include "envmap/procedural_envmap.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

#include <glm/geometric.hpp>
#include <gtest/gtest.h>

#include "core/error.h"
#include "envmap/cube_faces.h"
#include "envmap/envmap.h"
#include "envmap/texel_weights.h"
#include "sh/sh.h"

namespace prt {
namespace {

TEST(ProceduralEnvmap, ConstantMap) {
  const EnvMap m = make_procedural_envmap("constant", 8, {{"r", 2}, {"g", 0.5}});
  for (size_t i = 0; i < m.texel_count(); ++i) {
    const EnvTexel t = m.texel(i);
    EXPECT_NEAR(t.radiance.x, 2.0, 1e-6);
    EXPECT_NEAR(t.radiance.y, 0.5, 1e-6);
    EXPECT_NEAR(t.radiance.z, 1.0, 1e-6);  // default b
  }
  EXPECT_NEAR(envmap_stats(m).power.x, 8 * std::numbers::pi, 1e-5);
  const EnvMap ll = make_procedural_envmap("constant", 8, {}, EnvLayout::LatLong);
  EXPECT_EQ(ll.width(), 32);
  EXPECT_EQ(ll.height(), 16);
  EXPECT_NEAR(envmap_stats(ll).power.y, 4 * std::numbers::pi, 1e-5);
}

TEST(ProceduralEnvmap, ColoredFacesFollowTheFaceTable) {
  const EnvMap m = make_procedural_envmap("colored-faces", 4, {{"intensity", 2}});
  const glm::dvec3 expected[6] = {{2, 0, 0}, {0, 2, 2}, {0, 2, 0}, {2, 0, 2}, {0, 0, 2}, {2, 2, 0}};
  for (int f = 0; f < 6; ++f)
    for (int k = 0; k < 16; ++k)
      for (int c = 0; c < 3; ++c)
        EXPECT_EQ(m.face(f)[3 * k + c], expected[f][c]) << cube_face_name(f);
  // In world terms: looking along +Y sees green, along −Z yellow.
  EXPECT_EQ(m.lookup({0, 1, 0}), glm::dvec3(0, 2, 0));
  EXPECT_EQ(m.lookup({0, 0, -1}), glm::dvec3(2, 2, 0));
}

TEST(ProceduralEnvmap, SkySunIsWhereTheParametersSay) {
  // el 35°, az 30° → ω = (cos35 sin30, sin35, −cos35 cos30) = (0.40958, 0.57358, −0.70940).
  const glm::dvec3 sun_dir(0.40957602, 0.57357644, -0.70940648);
  const std::map<std::string, double> params = {{"sun_elevation_deg", 35},
                                                {"sun_azimuth_deg", 30},
                                                {"sun_radius_deg", 5},
                                                {"sun_intensity", 200}};
  std::map<std::string, double> no_sun = params;
  no_sun["sun_intensity"] = 0;
  for (EnvLayout layout : {EnvLayout::Cubemap, EnvLayout::LatLong}) {
    const EnvMap sky = make_procedural_envmap("sky", 48, params, layout);
    const EnvMap bare = make_procedural_envmap("sky", 48, no_sun, layout);
    glm::dvec3 c(0.0);
    double power = 0;
    for (size_t i = 0; i < sky.texel_count(); ++i) {
      const EnvTexel t = sky.texel(i);
      const double extra = t.radiance.x - bare.texel(i).radiance.x;
      c += extra * t.solid_angle * t.dir;
      power += extra * t.solid_angle;
    }
    // Sun power I·2π(1 − cos r); 4×4 sub-samples resolve the rim to ~1% at this size.
    EXPECT_NEAR(power / (200 * 2 * std::numbers::pi * (1 - std::cos(5 * std::numbers::pi / 180))),
                1.0, 0.02);
    EXPECT_LT(
        std::acos(std::min(1.0, glm::dot(glm::normalize(c), sun_dir))) * 180 / std::numbers::pi,
        0.3);
  }
  // Lat-long: the sun texel is at u = 0.5 + 30/360, v = (90 − 35)/180 (envmap.h).
  const EnvMap ll = make_procedural_envmap("sky", 48, params, EnvLayout::LatLong);  // 192×96
  const int col = static_cast<int>((0.5 + 30.0 / 360) * 192),
            row = static_cast<int>(55.0 / 180 * 96);
  EXPECT_GT(ll.pixels()[3 * (static_cast<size_t>(row) * 192 + col)], 100.0f);
}

TEST(ProceduralEnvmap, SkyGradientAndGround) {
  const EnvMap m = make_procedural_envmap("sky", 16, {{"sun_intensity", 0}});
  // Zenith texel ≈ zenith colour (0.3, 0.5, 1.0); nadir = ground (0.25, 0.22, 0.2).
  EXPECT_NEAR(m.lookup({0, 1, 0}).x, 0.3, 0.02);
  EXPECT_NEAR(m.lookup({0, -1, 0}).y, 0.22, 1e-6);
}

TEST(ProceduralEnvmap, StudioLightsAndBackground) {
  const EnvMap m = make_procedural_envmap("studio", 32, {});
  EXPECT_NEAR(m.lookup({0, 1, 0}).x, 0.03, 1e-6);  // straight up: no light
  // Key light centre: el 30°, az 45° → (cos30 sin45, sin30, −cos30 cos45).
  const glm::dvec3 key(0.61237244, 0.5, -0.61237244);
  EXPECT_NEAR(m.lookup(key).x, 10.03, 1e-5);
  // Fill: el 10°, az −70° → (cos10 sin(−70), sin10, −cos10 cos(−70)).
  const glm::dvec3 fill(-0.92541658, 0.17364818, -0.33682409);
  EXPECT_NEAR(m.lookup(fill).x, 3.03, 1e-5);
}

TEST(ProceduralEnvmap, DeterministicBytes) {
  const EnvMap a = make_procedural_envmap("studio", 16, {{"key", 7}});
  const EnvMap b = make_procedural_envmap("studio", 16, {{"key", 7}});
  for (int f = 0; f < 6; ++f) EXPECT_EQ(a.face(f), b.face(f));
}

TEST(ProceduralEnvmap, BadNamesAndParameters) {
  try {
    make_procedural_envmap("sky", 8, {{"sunn_intensity", 3}}, EnvLayout::Cubemap, "scene.json");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), "scene.json");
    EXPECT_EQ(e.field(), "/envmap/params/sunn_intensity");
    EXPECT_NE(e.reason().find("sun_intensity"), std::string::npos)
        << e.what();  // lists the valid names
  }
  EXPECT_THROW(make_procedural_envmap("skye", 8, {}), InputError);
  EXPECT_THROW(make_procedural_envmap("constant", 8, {{"r", -1}}), InputError);
  EXPECT_THROW(make_procedural_envmap("sky", 8, {{"sun_radius_deg", 0}}), InputError);
  EXPECT_THROW(make_procedural_envmap("sky", 0, {}), InputError);
  EXPECT_THROW(make_procedural_envmap("constant", 8, {{"g", NAN}}), InputError);
}

TEST(ProceduralEnvmap, ShBasisMapHoldsTheBasisFunctionAtEachTexel) {
  // The map of Y_lm is Y_lm at each texel's centre direction (in float; eval_sh in double is the
  // definition). That it projects back to the unit vector e_k under exact weights is the
  // reference's Part 1 test (reference/prt/tests/light_precision_test.cpp).
  const int n = 8, lmax = 2;
  std::vector<double> y(sh_count(lmax));
  for (int l = 0; l <= lmax; ++l)
    for (int m = -l; m <= l; ++m) {
      const EnvMap map = sh_basis_envmap(n, l, m);
      for (size_t i = 0; i < map.texel_count(); ++i) {
        const EnvTexel t = map.texel(i);
        eval_sh(lmax, t.dir, y.data());
        ASSERT_NEAR(t.radiance.x, y[static_cast<size_t>(sh_index(l, m))], 1e-6)
            << l << " " << m << " " << i;
        ASSERT_EQ(t.radiance.x, t.radiance.y);
      }
    }
  // Band 1, m = 0 is c·z, c = √(3/4π) (sh.h): check one texel by hand.
  const EnvMap y10 = sh_basis_envmap(4, 1, 0);
  const EnvTexel t = y10.texel(4 * 16 + 5);  // face +Z
  EXPECT_NEAR(t.radiance.x, std::sqrt(3 / (4 * std::numbers::pi)) * t.dir.z, 1e-6);
  EXPECT_LT(*std::min_element(y10.face(kFaceNegZ).begin(), y10.face(kFaceNegZ).end()),
            0.0f);  // signed
}

}  // namespace
}  // namespace prt
