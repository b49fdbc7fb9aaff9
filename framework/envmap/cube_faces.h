// prtlab/envmap/cube_faces.h — the one cube-map face convention (Vulkan / OpenGL).
//
// References
//   [VkSpec]  The Vulkan 1.3 specification, §16.5.4 "Cube Map Face Selection" (Table 26 in
//             1.3.2xx) — the same table as the OpenGL 4.6 core spec, §8.13, Table 8.19.
//
// Faces are numbered 0..5 = +X, −X, +Y, −Y, +Z, −Z (the layer order of a VkImage cube and of
// GL_TEXTURE_CUBE_MAP_POSITIVE_X + i). For a direction r = (rx, ry, rz) the face is the axis of
// largest |component| (the major axis, ma); then [VkSpec, Table "Cube map face selection"]:
//
//     face   major axis    sc     tc     ma
//     0 +X   +rx           −rz    −ry    rx
//     1 −X   −rx           +rz    −ry    rx
//     2 +Y   +ry           +rx    +rz    ry
//     3 −Y   −ry           +rx    −rz    ry
//     4 +Z   +rz           +rx    −ry    rz
//     5 −Z   −rz           −rx    −ry    rz
//
//     s = (sc/|ma| + 1)/2,   t = (tc/|ma| + 1)/2,   s, t ∈ [0, 1]
//
// A face is stored row-major, res×res texels, row 0 at t = 0 and column 0 at s = 0: texel
// (row i, column j) covers s ∈ [j/res, (j+1)/res), t ∈ [i/res, (i+1)/res); its centre is at
// s = (j+0.5)/res, t = (i+0.5)/res. These are the bytes a VkImage cube layer holds, so the
// renderer's skybox and the SH projection read the same texels the same way.
//
// Unfolded, each face drawn with s to the right and t downwards (row 0 at the top), the faces
// meet edge to edge in this horizontal cross (exr_io.h reads it; see there for the vertical one):
//
//                +-------+
//                |  +Y   |   s → +x, t → +z
//                |   2   |
//        +-------+-------+-------+-------+
//        |  −X   |  +Z   |  +X   |  −Z   |   sides: t → −y (top row looks up)
//        |   1   |   4   |   0   |   5   |   s on +Z → +x, on +X → −z, on −Z → −x, on −X → +z
//        +-------+-------+-------+-------+
//                |  −Y   |   s → +x, t → −z
//                |   3   |
//                +-------+
//
// Note: a cube map is a left-handed picture of a right-handed world: seen from the centre, the
// side strip runs −X, +Z, +X, −Z to the right, which is mirrored with respect to a +Y-up
// right-handed viewer. That is the specification, not a bug: sample a cube map only through
// direction_to_face / face_to_direction and both agree with every GPU.
//
// Ties (|rx| = |ry| etc., on face edges and corners) go to the first axis in the order x, y, z;
// any choice is fine as long as it is one choice: texel centres never tie.
#pragma once

#include <glm/vec3.hpp>

namespace prt {

enum CubeFace : int {
  kFacePosX = 0,
  kFaceNegX = 1,
  kFacePosY = 2,
  kFaceNegY = 3,
  kFacePosZ = 4,
  kFaceNegZ = 5
};

/// "+X", "-X", "+Y", "-Y", "+Z", "-Z" for faces 0..5.
const char* cube_face_name(int face);

/// A point on the cube: face index and face coordinates (s, t) ∈ [0, 1]².
struct CubeCoord {
  int face;
  double s, t;
};

/// The face and (s, t) a direction hits [VkSpec, cube map face selection]. dir need not be unit
/// but must not be zero (precondition, PRT_ASSERT).
CubeCoord direction_to_face(const glm::dvec3& dir);

/// The inverse of direction_to_face: the unit direction through (s, t) on face f. s and t may
/// lie outside [0, 1] (the face plane continues), which bilinear filtering never needs.
glm::dvec3 face_to_direction(int face, double s, double t);

/// The unit direction through the centre of texel (row, col) of a res×res face.
glm::dvec3 texel_center_direction(int face, int row, int col, int res);

/// The texel (row, col) of a res×res face that contains (s, t); s = 1 or t = 1 clamp to res−1.
void face_texel(double s, double t, int res, int* row, int* col);

}  // namespace prt
