// Mesh basics: bounds, append, area-weighted normals, validation, load_mesh dispatch.
#include "mesh/mesh.h"

#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include "core/error.h"

namespace prt {
namespace {

Mesh triangle() {
  Mesh m;
  m.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  m.indices = {0, 1, 2};
  m.vertex_material = {0, 0, 0};
  m.source = "test";
  compute_area_weighted_normals(m);
  return m;
}

TEST(Mesh, BoundsAndDiagonal) {
  Bounds empty;
  EXPECT_EQ(empty.diagonal(), 0.0);
  Mesh m = triangle();
  m.positions.push_back({-1, 2, 2});
  const Bounds b = m.bounds();
  EXPECT_EQ(b.lo, glm::dvec3(-1, 0, 0));
  EXPECT_EQ(b.hi, glm::dvec3(1, 2, 2));
  EXPECT_DOUBLE_EQ(b.diagonal(), 2 * std::sqrt(3.0));  // |(2, 2, 2)|
}

TEST(Mesh, AppendOffsetsIndicesAndKeepsMaterials) {
  Mesh a = triangle(), b = triangle();
  b.vertex_material = {2, 2, 2};
  a.append(b);
  EXPECT_EQ(a.vertex_count(), 6u);
  EXPECT_EQ(a.indices, (std::vector<uint32_t>{0, 1, 2, 3, 4, 5}));
  EXPECT_EQ(a.vertex_material, (std::vector<uint32_t>{0, 0, 0, 2, 2, 2}));
  EXPECT_EQ(a.normals.size(), 6u);
  EXPECT_NO_THROW(validate_mesh(a));
}

TEST(Mesh, AreaWeightedNormalsCountIsolatedVertices) {
  Mesh m = triangle();
  m.positions.push_back({5, 5, 5});  // no triangle
  m.positions.push_back({1, 1, 0});
  m.indices.insert(m.indices.end(), {0, 1, 1});  // degenerate: repeats a vertex
  m.vertex_material.resize(5, 0);
  EXPECT_EQ(compute_area_weighted_normals(m), 2u);  // vertices 3 and 4
  EXPECT_EQ(m.normals[3], glm::vec3(0, 1, 0));
  EXPECT_EQ(m.normals[0], glm::vec3(0, 0, 1));
  const MeshStats st = validate_mesh(m);
  EXPECT_EQ(st.zero_area_triangles, 1u);
  EXPECT_EQ(st.unreferenced_vertices, 2u);
}

TEST(Mesh, ValidateRejects) {
  auto field_of = [](const Mesh& m) {
    try {
      validate_mesh(m);
    } catch (const InputError& e) {
      return e.field();
    }
    return std::string("(no error)");
  };
  Mesh m = triangle();
  m.indices[2] = 7;
  EXPECT_EQ(field_of(m), "indices[2]");
  m = triangle();
  m.positions[1].y = std::numeric_limits<float>::quiet_NaN();
  EXPECT_EQ(field_of(m), "positions[1]");
  m = triangle();
  m.normals[0] = {0, 0, 2};
  EXPECT_EQ(field_of(m), "normals[0]");
  m = triangle();
  m.normals[0].x = std::numeric_limits<float>::infinity();
  EXPECT_EQ(field_of(m), "normals[0]");
  m = triangle();
  m.indices.push_back(0);
  EXPECT_EQ(field_of(m), "indices");
  m = triangle();
  m.indices.clear();
  EXPECT_EQ(field_of(m), "indices");
  m = triangle();
  m.vertex_material.pop_back();
  EXPECT_EQ(field_of(m), "vertex_material");
  EXPECT_EQ(field_of(triangle()), "(no error)");
}

TEST(Mesh, SurfaceArea) { EXPECT_DOUBLE_EQ(surface_area(triangle()), 0.5); }

TEST(Mesh, LoadMeshRejectsUnknownExtension) {
  try {
    load_mesh("scenes/bunny.ply");
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), "scenes/bunny.ply");
    EXPECT_NE(std::string(e.what()).find(".gltf, .glb, .obj"), std::string::npos) << e.what();
  }
  EXPECT_THROW(load_mesh("noextension"), InputError);
}

}  // namespace
}  // namespace prt
