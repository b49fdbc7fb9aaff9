// Tests for EnvMap (envmap.h): texel order and weights, nearest and bilinear lookup, the
// lat-long convention and the stats. Expected positions are worked out by hand from the
// conventions in envmap.h and cube_faces.h.
#include "envmap/envmap.h"

#include <cmath>
#include <numbers>
#include <vector>

#include <glm/geometric.hpp>
#include <gtest/gtest.h>

#include "envmap/cube_faces.h"

namespace prt {
namespace {

std::array<std::vector<float>, 6> zero_faces(int res) {
  std::array<std::vector<float>, 6> f;
  for (auto& v : f) v.assign(static_cast<size_t>(res) * res * 3, 0.0f);
  return f;
}

void put(std::vector<float>& img, int width, int row, int col, glm::vec3 v) {
  const size_t i = 3 * (static_cast<size_t>(row) * width + col);
  img[i] = v.x, img[i + 1] = v.y, img[i + 2] = v.z;
}

// A light in direction d shows up at d: one bright texel placed by hand at the texel the table
// says, then found by lookup(d). Axes hit face centres; diagonals (ties go to ±X) hit corners.
TEST(EnvMap, CubemapLightAtAxisAndDiagonalIsFoundThere) {
  const int n = 8;
  struct Case {
    glm::dvec3 d;
    int face, row, col;
  };
  std::vector<Case> cases = {
      {{1, 0, 0}, 0, 4, 4},  {{-1, 0, 0}, 1, 4, 4}, {{0, 1, 0}, 2, 4, 4},
      {{0, -1, 0}, 3, 4, 4}, {{0, 0, 1}, 4, 4, 4},  {{0, 0, -1}, 5, 4, 4},
  };
  // Diagonals (sx, sy, sz) → face ±X; +X: col 0 if sz > 0 (sc = −rz), row 0 if sy > 0 (tc = −ry);
  // −X: col n−1 if sz > 0 (sc = +rz), row 0 if sy > 0.
  for (int sx : {-1, 1})
    for (int sy : {-1, 1})
      for (int sz : {-1, 1}) {
        const int face = sx > 0 ? 0 : 1;
        const int row = sy > 0 ? 0 : n - 1;
        const int col = (sx > 0) == (sz > 0) ? 0 : n - 1;
        cases.push_back({{double(sx), double(sy), double(sz)}, face, row, col});
      }
  for (const Case& c : cases) {
    auto faces = zero_faces(n);
    put(faces[c.face], n, c.row, c.col, glm::vec3(100.0f));
    const EnvMap map = EnvMap::cubemap(n, faces, "test");
    EXPECT_EQ(map.lookup(glm::normalize(c.d)).x, 100.0) << c.d.x << " " << c.d.y << " " << c.d.z;
    // And the texel() view of the same texel points (within the texel) at d.
    const size_t idx = static_cast<size_t>(c.face) * n * n + static_cast<size_t>(c.row) * n + c.col;
    const EnvTexel t = map.texel(idx);
    EXPECT_EQ(t.radiance.x, 100.0);
    EXPECT_LT(std::acos(std::min(1.0, glm::dot(t.dir, glm::normalize(c.d)))),
              2 * std::numbers::pi / (4 * n));
  }
}

// Lat-long positions by hand: −Z at u = 0.5, +X at 0.75, −X at 0.25, +Z at u = 0; +Y row 0.
TEST(EnvMap, LatLongLightAtAxisIsFoundThere) {
  const int w = 16, h = 8;
  struct Case {
    glm::dvec3 d;
    int row, col;
  };
  const double s = 1 / std::sqrt(3.0);
  const std::vector<Case> cases = {
      {{0, 0, -1}, 4, 8},
      {{1, 0, 0}, 4, 12},
      {{-1, 0, 0}, 4, 4},
      {{0, 0, 1}, 4, 0},
      {{0, 1, 0}, 0, 8},
      {{0, -1, 0}, 7, 8},
      // (1, 1, −1)/√3: φ = atan2(1, 1) + π = 5π/4 → u = 0.625 → col 10; θ = 54.7° → v = 0.304 → row
      // 2
      {{s, s, -s}, 2, 10},
      // (−1, −1, 1)/√3: φ = atan2(−1, −1) + π = π/4 → u = 0.125 → col 2; θ = 125.3° → row 5
      {{-s, -s, s}, 5, 2},
  };
  for (const Case& c : cases) {
    std::vector<float> img(static_cast<size_t>(w) * h * 3, 0.0f);
    // The poles touch every column; put the light at the column lookup will pick for φ.
    put(img, w, c.row, c.col, glm::vec3(100.0f));
    const EnvMap map = EnvMap::latlong(w, h, img, "test");
    if (std::abs(c.d.y) == 1.0) continue;  // φ undefined at the poles; row checked below
    EXPECT_EQ(map.lookup(c.d).x, 100.0) << c.d.x << " " << c.d.y << " " << c.d.z;
  }
  double u, v;
  direction_to_latlong({0, 1, 0}, &u, &v);
  EXPECT_EQ(v, 0.0);
  direction_to_latlong({0, -1, 0}, &u, &v);
  EXPECT_EQ(v, 1.0);
  direction_to_latlong({0, 0, 1}, &u, &v);
  EXPECT_EQ(u, 0.0);  // φ = 2π wraps to 0
}

TEST(EnvMap, LatLongDirectionRoundTrip) {
  for (double u = 0.01; u < 1; u += 0.037)
    for (double v = 0.02; v < 1; v += 0.041) {
      const glm::dvec3 d = latlong_to_direction(u, v);
      EXPECT_NEAR(glm::length(d), 1.0, 1e-15);
      double u2, v2;
      direction_to_latlong(d, &u2, &v2);
      EXPECT_NEAR(u2, u, 1e-13);
      EXPECT_NEAR(v2, v, 1e-13);
    }
  // u = 0.75, v = 0.5 → +X exactly as the header says.
  const glm::dvec3 px = latlong_to_direction(0.75, 0.5);
  EXPECT_NEAR(px.x, 1.0, 1e-15);
  EXPECT_NEAR(latlong_to_direction(0.5, 0.5).z, -1.0, 1e-15);
}

TEST(EnvMap, TexelOrderAndWeights) {
  const int n = 4;
  auto faces = zero_faces(n);
  for (int f = 0; f < 6; ++f)
    for (int k = 0; k < n * n; ++k) faces[f][3 * k] = static_cast<float>(f * 100 + k);
  const EnvMap cube = EnvMap::cubemap(n, faces, "test");
  ASSERT_EQ(cube.texel_count(), 6u * n * n);
  double sum = 0;
  for (size_t i = 0; i < cube.texel_count(); ++i) {
    const EnvTexel t = cube.texel(i);
    EXPECT_EQ(t.radiance.x, (i / (n * n)) * 100 + i % (n * n));  // face-major, row, column
    EXPECT_EQ(direction_to_face(t.dir).face, static_cast<int>(i / (n * n)));
    sum += t.solid_angle;
  }
  EXPECT_NEAR(sum, 4 * std::numbers::pi, 1e-13);

  const int w = 8, h = 4;
  std::vector<float> img(static_cast<size_t>(w) * h * 3);
  for (int k = 0; k < w * h; ++k) img[3 * k] = static_cast<float>(k);
  const EnvMap ll = EnvMap::latlong(w, h, img, "test");
  sum = 0;
  for (size_t i = 0; i < ll.texel_count(); ++i) {
    const EnvTexel t = ll.texel(i);
    EXPECT_EQ(t.radiance.x, static_cast<double>(i));
    sum += t.solid_angle;
  }
  EXPECT_NEAR(sum, 4 * std::numbers::pi, 1e-13);
  // Row 0 is the top: its centre direction points up.
  EXPECT_GT(ll.texel(0).dir.y, 0.9);
}

TEST(EnvMap, BilinearInterpolatesBetweenTexelCentres) {
  const int w = 8, h = 4;
  std::vector<float> img(static_cast<size_t>(w) * h * 3, 0.0f);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) put(img, w, y, x, glm::vec3(float(x), float(y), 1.0f));
  const EnvMap ll = EnvMap::latlong(w, h, img, "test");
  // Halfway between the centres of columns 2 and 3 of row 1: u = 3/8, v = 1.5/4.
  const glm::dvec3 v = ll.lookup_bilinear(latlong_to_direction(3.0 / 8, 1.5 / 4));
  EXPECT_NEAR(v.x, 2.5, 1e-9);
  EXPECT_NEAR(v.y, 1.0, 1e-9);
  // Wrap in φ: halfway between column 7 and column 0 → (7 + 0)/2.
  EXPECT_NEAR(ll.lookup_bilinear(latlong_to_direction(0.0, 1.5 / 4)).x, 3.5, 1e-9);
  // At a texel centre, bilinear = nearest.
  EXPECT_NEAR(ll.lookup_bilinear(latlong_to_direction(5.5 / 8, 2.5 / 4)).x, 5.0, 1e-9);

  const int n = 4;
  auto faces = zero_faces(n);
  for (int r = 0; r < n; ++r)
    for (int c = 0; c < n; ++c) put(faces[kFacePosZ], n, r, c, glm::vec3(float(c), float(r), 0.0f));
  const EnvMap cube = EnvMap::cubemap(n, faces, "test");
  const glm::dvec3 b = cube.lookup_bilinear(face_to_direction(kFacePosZ, 2.0 / 4, 1.0 / 4));
  EXPECT_NEAR(b.x, 1.5, 1e-9);
  EXPECT_NEAR(b.y, 0.5, 1e-9);
  // Clamped at the face edge.
  EXPECT_NEAR(cube.lookup_bilinear(face_to_direction(kFacePosZ, 0.999, 0.5)).x, 3.0, 1e-9);
}

TEST(EnvMap, StatsOfAConstantMap) {
  const int n = 8;
  auto faces = zero_faces(n);
  for (auto& f : faces)
    for (size_t i = 0; i < f.size(); i += 3) f[i] = 2.0f, f[i + 1] = 0.5f, f[i + 2] = 0.25f;
  const EnvMapStats s = envmap_stats(EnvMap::cubemap(n, faces, "test"));
  EXPECT_NEAR(s.power.x, 2.0 * 4 * std::numbers::pi, 1e-12);  // ∫ L dΩ = 4π L
  EXPECT_NEAR(s.mean.y, 0.5, 1e-14);
  EXPECT_EQ(s.min.z, 0.25);
  EXPECT_EQ(s.max.x, 2.0);
  EXPECT_EQ(s.texels, 6u * n * n);
  const std::string text = format_envmap_stats(s, "test.exr");
  EXPECT_NE(text.find("cubemap, 8 x 8 per face"), std::string::npos) << text;
}

}  // namespace
}  // namespace prt
