// OBJ loader tests on files written here; expected counts and normals worked out by hand.
#include "mesh/obj_loader.h"

#include <fstream>

#include <glm/geometric.hpp>
#include <gtest/gtest.h>

#include "core/error.h"

namespace prt {
namespace {

std::string write_obj(const std::string& name, const std::string& text) {
  const std::string path = ::testing::TempDir() + "/" + name;
  std::ofstream(path, std::ios::binary) << text;
  return path;
}

// Unit cube [0,1]³, quads wound counter-clockwise seen from outside.
const char* kCubeV = "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 0 0 1\nv 1 0 1\nv 1 1 1\nv 0 1 1\n";

TEST(ObjLoader, CubeWithFaceNormalsSplitsVertices) {
  const std::string text = std::string(kCubeV) +
                           "vn 0 0 -1\nvn 0 0 1\nvn 0 -1 0\nvn 0 1 0\nvn -1 0 0\nvn 1 0 0\n"
                           "f 1//1 4//1 3//1 2//1\n"   // z = 0
                           "f 5//2 6//2 7//2 8//2\n"   // z = 1
                           "f 1//3 2//3 6//3 5//3\n"   // y = 0
                           "f 4//4 8//4 7//4 3//4\n"   // y = 1
                           "f 1//5 5//5 8//5 4//5\n"   // x = 0
                           "f 2//6 3//6 7//6 6//6\n";  // x = 1
  const Mesh m = load_obj(write_obj("cube_n.obj", text));
  // 6 faces × 4 distinct (position, normal) pairs; each quad → 2 triangles.
  EXPECT_EQ(m.vertex_count(), 24u);
  EXPECT_EQ(m.triangle_count(), 12u);
  EXPECT_NEAR(surface_area(m), 6.0, 1e-12);
  for (size_t t = 0; t < m.triangle_count(); ++t) {
    const glm::vec3 a = m.positions[m.indices[3 * t]], b = m.positions[m.indices[3 * t + 1]],
                    c = m.positions[m.indices[3 * t + 2]];
    const glm::vec3 face = glm::normalize(glm::cross(b - a, c - a));
    for (int k = 0; k < 3; ++k)
      EXPECT_NEAR(glm::dot(face, m.normals[m.indices[3 * t + k]]), 1.0f, 1e-6f);
  }
}

TEST(ObjLoader, CubeWithoutNormalsGetsAreaWeightedOutwardNormals) {
  const std::string text =
      std::string(kCubeV) + "f 1 4 3 2\nf 5 6 7 8\nf 1 2 6 5\nf 4 8 7 3\nf 1 5 8 4\nf 2 3 7 6\n";
  const Mesh m = load_obj(write_obj("cube.obj", text));
  EXPECT_EQ(m.vertex_count(), 8u);  // positions shared
  EXPECT_EQ(m.triangle_count(), 12u);
  for (size_t i = 0; i < 8; ++i) {
    // Each corner touches 3 faces; whatever the fan's diagonals, the weighted sum has a positive
    // component along each outward axis, so it points into the corner's octant.
    const glm::vec3 out = m.positions[i] - glm::vec3(0.5f);
    EXPECT_GT(m.normals[i].x * out.x, 0.f);
    EXPECT_GT(m.normals[i].y * out.y, 0.f);
    EXPECT_GT(m.normals[i].z * out.z, 0.f);
    EXPECT_NEAR(glm::length(m.normals[i]), 1.0f, 1e-6f);
  }
}

TEST(ObjLoader, PartialNormalsFallBackWithWarning) {
  const std::string text =
      "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nvn 0 0 1\n"
      "f 1//1 2//1 3//1\nf 2 4 3\n";
  std::vector<std::string> warnings;
  const Mesh m = load_obj(write_obj("partial.obj", text), &warnings);
  EXPECT_EQ(m.vertex_count(), 4u);
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_NE(warnings[0].find("partial.obj"), std::string::npos);
  for (const auto& n : m.normals) EXPECT_NEAR(n.z, 1.0f, 1e-6f);
}

TEST(ObjLoader, PolygonTriangulatedAndNegativeIndices) {
  // A convex pentagon in z = 0 → a fan of 3 triangles; then one triangle by relative indices.
  const std::string text =
      "v 0 0 0\nv 2 0 0\nv 3 1 0\nv 1 2 0\nv -1 1 0\nf 1 2 3 4 5\n"
      "v 0 0 1\nv 1 0 1\nv 0 1 1\nf -3 -2 -1\n";
  const Mesh m = load_obj(write_obj("poly.obj", text));
  EXPECT_EQ(m.triangle_count(), 4u);
  // Pentagon area by the shoelace formula ½ Σ (x_i y_{i+1} − x_{i+1} y_i):
  // (0·0−2·0) + (2·1−3·0) + (3·2−1·1) + (1·1−(−1)·2) + (−1·0−0·1) = 0+2+5+3+0 = 10 → 5;
  // the extra triangle is half a unit square.
  EXPECT_NEAR(surface_area(m), 5.0 + 0.5, 1e-12);
}

TEST(ObjLoader, Errors) {
  auto field_of = [](const std::string& path) {
    try {
      load_obj(path);
    } catch (const InputError& e) {
      EXPECT_EQ(e.file(), path);
      return e.field();
    }
    return std::string("(no error)");
  };
  EXPECT_EQ(field_of(write_obj("oor.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 9\n")), "face 1");
  EXPECT_EQ(
      field_of(write_obj("noor.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nvn 0 0 1\nf 1//1 2//1 3//4\n")),
      "face 1");
  EXPECT_EQ(field_of(write_obj("empty.obj", "")), "f");
  EXPECT_EQ(field_of(write_obj("nofaces.obj", "v 0 0 0\nv 1 0 0\n")), "f");
  EXPECT_EQ(field_of(::testing::TempDir() + "/nonexistent.obj"), "");
  // Overflowing coordinates must not turn into Inf silently.
  const std::string inf =
      field_of(write_obj("inf.obj", "v 1e999 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n"));
  EXPECT_TRUE(inf == "v 1" || inf == "positions[0]") << inf;
}

}  // namespace
}  // namespace prt
