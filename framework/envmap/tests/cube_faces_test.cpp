// Tests for envmap/cube_faces.h: the Vulkan face table, written out independently below.
#include "envmap/cube_faces.h"

#include <cmath>

#include <glm/geometric.hpp>
#include <gtest/gtest.h>

namespace prt {
namespace {

// Round trips lose a few ulps in normalize and the divisions: 1e-14 is ~50 eps.
constexpr double kRoundTripTol = 1e-14;

TEST(CubeFaces, AxesHitFaceCentres) {
  const glm::dvec3 axes[6] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
  for (int f = 0; f < 6; ++f) {
    const CubeCoord c = direction_to_face(axes[f]);
    EXPECT_EQ(c.face, f) << cube_face_name(f);
    EXPECT_DOUBLE_EQ(c.s, 0.5);
    EXPECT_DOUBLE_EQ(c.t, 0.5);
  }
}

// Where each face's (s, t) = (0, 0) corner points, read off the Vulkan table by hand:
// sc = tc = −1 with ma = +1.
TEST(CubeFaces, FaceCornersMatchTheVulkanTable) {
  const glm::dvec3 corner00[6] = {
      {1, 1, 1},    // +X: sc = −rz = −1 → rz = 1; tc = −ry = −1 → ry = 1
      {-1, 1, -1},  // −X: sc = +rz → rz = −1; tc = −ry → ry = 1
      {-1, 1, -1},  // +Y: sc = +rx → rx = −1; tc = +rz → rz = −1
      {-1, -1, 1},  // −Y: sc = +rx → rx = −1; tc = −rz → rz = 1
      {-1, 1, 1},   // +Z: sc = +rx → rx = −1; tc = −ry → ry = 1
      {1, 1, -1},   // −Z: sc = −rx → rx = 1; tc = −ry → ry = 1
  };
  for (int f = 0; f < 6; ++f) {
    const glm::dvec3 d = face_to_direction(f, 0.0, 0.0);
    const glm::dvec3 e = glm::normalize(corner00[f]);
    EXPECT_NEAR(glm::length(d - e), 0.0, kRoundTripTol) << cube_face_name(f);
  }
  // s grows towards the +s column of the table, e.g. +Z: s → +x; +X: s → −z; −Y: t → −z.
  EXPECT_GT(face_to_direction(kFacePosZ, 0.9, 0.5).x, 0.0);
  EXPECT_LT(face_to_direction(kFacePosX, 0.9, 0.5).z, 0.0);
  EXPECT_LT(face_to_direction(kFaceNegY, 0.5, 0.9).z, 0.0);
  EXPECT_GT(face_to_direction(kFacePosY, 0.5, 0.9).z, 0.0);
  EXPECT_LT(face_to_direction(kFacePosZ, 0.5, 0.9).y, 0.0);  // t down = −y on the sides
}

TEST(CubeFaces, RoundTripEveryTexelCentre) {
  const int res = 16;
  for (int f = 0; f < 6; ++f)
    for (int r = 0; r < res; ++r)
      for (int c = 0; c < res; ++c) {
        const glm::dvec3 d = texel_center_direction(f, r, c, res);
        EXPECT_NEAR(glm::length(d), 1.0, kRoundTripTol);
        const CubeCoord cc = direction_to_face(d);
        ASSERT_EQ(cc.face, f);
        EXPECT_NEAR(cc.s, (c + 0.5) / res, kRoundTripTol);
        EXPECT_NEAR(cc.t, (r + 0.5) / res, kRoundTripTol);
        int rr, ccol;
        face_texel(cc.s, cc.t, res, &rr, &ccol);
        EXPECT_EQ(rr, r);
        EXPECT_EQ(ccol, c);
      }
}

TEST(CubeFaces, RoundTripArbitraryDirections) {
  // A fixed, deterministic spread of directions (golden-angle spiral).
  const int n = 2000;
  for (int i = 0; i < n; ++i) {
    const double z = 1.0 - 2.0 * (i + 0.5) / n, r = std::sqrt(1 - z * z);
    const double phi = 2.399963229728653 * i;
    const glm::dvec3 d{r * std::cos(phi), r * std::sin(phi), z};
    const CubeCoord c = direction_to_face(d);
    EXPECT_GE(c.s, 0.0);
    EXPECT_LE(c.s, 1.0);
    EXPECT_GE(c.t, 0.0);
    EXPECT_LE(c.t, 1.0);
    EXPECT_NEAR(glm::length(face_to_direction(c.face, c.s, c.t) - d), 0.0, kRoundTripTol);
  }
}

TEST(CubeFaces, DiagonalsAndEdgesAreConsistent) {
  // On edges and corners the face may be either neighbour, but the direction must come back.
  for (int sx = -1; sx <= 1; ++sx)
    for (int sy = -1; sy <= 1; ++sy)
      for (int sz = -1; sz <= 1; ++sz) {
        if (sx == 0 && sy == 0 && sz == 0) continue;
        const glm::dvec3 d = glm::normalize(glm::dvec3(sx, sy, sz));
        const CubeCoord c = direction_to_face(d);
        EXPECT_NEAR(glm::length(face_to_direction(c.face, c.s, c.t) - d), 0.0, kRoundTripTol);
        // Ties go to x, then y (documented): (1, 1, 0) → +X, (0, −1, 1) → −Y.
      }
  EXPECT_EQ(direction_to_face({1, 1, 0}).face, kFacePosX);
  EXPECT_EQ(direction_to_face({0, -1, 1}).face, kFaceNegY);
  EXPECT_EQ(direction_to_face({-1, -1, -1}).face, kFaceNegX);
}

TEST(CubeFaces, NeighbouringFacesMeetAlongEdges) {
  // Just inside the right edge of +Z and just inside the left edge of +X are the same place
  // (the horizontal cross in cube_faces.h); likewise +Y's bottom edge and +Z's top edge.
  const double e = 1e-9;
  EXPECT_NEAR(
      glm::length(face_to_direction(kFacePosZ, 1 - e, 0.3) - face_to_direction(kFacePosX, e, 0.3)),
      0, 1e-8);
  EXPECT_NEAR(
      glm::length(face_to_direction(kFacePosX, 1 - e, 0.3) - face_to_direction(kFaceNegZ, e, 0.3)),
      0, 1e-8);
  EXPECT_NEAR(
      glm::length(face_to_direction(kFaceNegZ, 1 - e, 0.3) - face_to_direction(kFaceNegX, e, 0.3)),
      0, 1e-8);
  EXPECT_NEAR(
      glm::length(face_to_direction(kFaceNegX, 1 - e, 0.3) - face_to_direction(kFacePosZ, e, 0.3)),
      0, 1e-8);
  EXPECT_NEAR(
      glm::length(face_to_direction(kFacePosY, 0.3, 1 - e) - face_to_direction(kFacePosZ, 0.3, e)),
      0, 1e-8);
  EXPECT_NEAR(
      glm::length(face_to_direction(kFaceNegY, 0.3, e) - face_to_direction(kFacePosZ, 0.3, 1 - e)),
      0, 1e-8);
}

TEST(CubeFaces, FaceTexelClampsAtTheEdge) {
  int r, c;
  face_texel(1.0, 1.0, 8, &r, &c);
  EXPECT_EQ(r, 7);
  EXPECT_EQ(c, 7);
  face_texel(0.0, 0.0, 8, &r, &c);
  EXPECT_EQ(r, 0);
  EXPECT_EQ(c, 0);
}

}  // namespace
}  // namespace prt
