// The shipped mesh assets (written by tools/make_mesh_assets.py) load, validate, and are the
// closed, outward-facing surfaces the script promises. Runs from the repository root (ctest).
#include <filesystem>
#include <map>
#include <tuple>

#include <glm/geometric.hpp>
#include <gtest/gtest.h>

#include "mesh/mesh.h"

namespace prt {
namespace {

/// V − E + F after welding positions equal to 1e-5; also counts edges not shared by exactly two
/// triangles.
std::pair<long, long> euler_and_open_edges(const Mesh& m) {
  std::map<std::tuple<long, long, long>, long> id_of;
  std::vector<long> id(m.vertex_count());
  for (size_t i = 0; i < m.vertex_count(); ++i) {
    const glm::vec3 p = m.positions[i];
    id[i] = id_of
                .emplace(std::make_tuple(std::lround(p.x * 1e5), std::lround(p.y * 1e5),
                                         std::lround(p.z * 1e5)),
                         long(id_of.size()))
                .first->second;
  }
  std::map<std::pair<long, long>, int> edges;
  for (size_t t = 0; t < m.triangle_count(); ++t)
    for (int k = 0; k < 3; ++k) {
      const long a = id[m.indices[3 * t + k]], b = id[m.indices[3 * t + (k + 1) % 3]];
      ++edges[{std::min(a, b), std::max(a, b)}];
    }
  long open = 0;
  for (const auto& [e, n] : edges) open += n != 2;
  return {long(id_of.size()) - long(edges.size()) + long(m.triangle_count()), open};
}

void expect_winding_matches_normals(const Mesh& m) {
  for (size_t t = 0; t < m.triangle_count(); ++t) {
    const glm::vec3 a = m.positions[m.indices[3 * t]], b = m.positions[m.indices[3 * t + 1]],
                    c = m.positions[m.indices[3 * t + 2]];
    for (int k = 0; k < 3; ++k)
      ASSERT_GT(glm::dot(glm::cross(b - a, c - a), m.normals[m.indices[3 * t + k]]), 0.f) << t;
  }
}

TEST(MeshAssets, Blob) {
  const std::string path = "assignments/scenes/meshes/blob.glb";
  ASSERT_TRUE(std::filesystem::exists(path)) << "run from the repository root";
  std::vector<std::string> warnings;
  const Mesh m = load_mesh(path, &warnings);
  EXPECT_TRUE(warnings.empty());
  EXPECT_EQ(m.vertex_count(), 2562u);    // icosphere, 4 subdivisions: 10·4⁴ + 2
  EXPECT_EQ(m.triangle_count(), 5120u);  // 20·4⁴
  EXPECT_EQ(euler_and_open_edges(m), std::make_pair(2L, 0L));
  expect_winding_matches_normals(m);
  EXPECT_NEAR(m.bounds().lo.y, 0.0, 1e-6);  // rests on y = 0 after its node's translation
}

TEST(MeshAssets, Knot) {
  const std::string path = "assignments/scenes/meshes/knot.obj";
  ASSERT_TRUE(std::filesystem::exists(path)) << "run from the repository root";
  std::vector<std::string> warnings;
  const Mesh m = load_mesh(path, &warnings);
  EXPECT_TRUE(warnings.empty());
  EXPECT_EQ(m.vertex_count(), 192u * 16u);  // one vn per v: pairs are not split
  EXPECT_EQ(m.triangle_count(), 2u * 192u * 16u);
  EXPECT_EQ(euler_and_open_edges(m), std::make_pair(0L, 0L));  // a tube closed on itself
  expect_winding_matches_normals(m);
}

}  // namespace
}  // namespace prt
