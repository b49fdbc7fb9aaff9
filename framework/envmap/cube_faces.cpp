#include "envmap/cube_faces.h"

#include <algorithm>
#include <cmath>

#include <glm/geometric.hpp>

#include "core/error.h"

namespace prt {

const char* cube_face_name(int face) {
  static const char* const names[6] = {"+X", "-X", "+Y", "-Y", "+Z", "-Z"};
  return (face >= 0 && face < 6) ? names[face] : "?";
}

CubeCoord direction_to_face(const glm::dvec3& d) {
  const double ax = std::abs(d.x), ay = std::abs(d.y), az = std::abs(d.z);
  PRT_ASSERT(ax + ay + az > 0.0, "direction_to_face: zero direction");
  int face;
  double sc, tc, ma;
  // Major axis, ties to the first of x, y, z. Rows of the table in cube_faces.h [VkSpec].
  if (ax >= ay && ax >= az) {
    ma = ax;
    if (d.x >= 0) {
      face = kFacePosX;
      sc = -d.z;
      tc = -d.y;
    } else {
      face = kFaceNegX;
      sc = +d.z;
      tc = -d.y;
    }
  } else if (ay >= az) {
    ma = ay;
    if (d.y >= 0) {
      face = kFacePosY;
      sc = +d.x;
      tc = +d.z;
    } else {
      face = kFaceNegY;
      sc = +d.x;
      tc = -d.z;
    }
  } else {
    ma = az;
    if (d.z >= 0) {
      face = kFacePosZ;
      sc = +d.x;
      tc = -d.y;
    } else {
      face = kFaceNegZ;
      sc = -d.x;
      tc = -d.y;
    }
  }
  return {face, 0.5 * (sc / ma + 1.0), 0.5 * (tc / ma + 1.0)};
}

glm::dvec3 face_to_direction(int face, double s, double t) {
  const double sc = 2.0 * s - 1.0, tc = 2.0 * t - 1.0;
  glm::dvec3 d;
  // The table inverted with |ma| = 1: each row solves sc, tc for the two minor components.
  switch (face) {
    case kFacePosX:
      d = {1.0, -tc, -sc};
      break;
    case kFaceNegX:
      d = {-1.0, -tc, sc};
      break;
    case kFacePosY:
      d = {sc, 1.0, tc};
      break;
    case kFaceNegY:
      d = {sc, -1.0, -tc};
      break;
    case kFacePosZ:
      d = {sc, -tc, 1.0};
      break;
    case kFaceNegZ:
      d = {-sc, -tc, -1.0};
      break;
    default:
      PRT_ASSERT(false, "face_to_direction: face must be in 0..5");
      return {};
  }
  return glm::normalize(d);
}

glm::dvec3 texel_center_direction(int face, int row, int col, int res) {
  return face_to_direction(face, (col + 0.5) / res, (row + 0.5) / res);
}

void face_texel(double s, double t, int res, int* row, int* col) {
  *col = std::clamp(static_cast<int>(std::floor(s * res)), 0, res - 1);
  *row = std::clamp(static_cast<int>(std::floor(t * res)), 0, res - 1);
}

}  // namespace prt
