// Procedural shapes: topology (Euler characteristic after welding coincident positions, every
// edge shared by exactly two consistently oriented triangles), unit normals on the right side,
// winding agreeing with normals, vertex counts, and areas against closed-form values.
#include "mesh/procedural_mesh.h"

#include <cmath>
#include <cstdlib>
#include <map>
#include <numbers>
#include <tuple>

#include <glm/geometric.hpp>
#include <gtest/gtest.h>

#include "core/error.h"
#include "core/limits.h"

namespace prt {
namespace {

// Positions are float: a vertex of a shape of size ~1 is off by ≤ 2^-24 relative, so each
// triangle's area by ~1e-7 relative; summed areas agree with exact formulas to well below 1e-5.
constexpr double kAreaRel = 1e-5;
// Analytic normals are unit in double and rounded to float: |n| − 1 ≈ 1e-7.
constexpr float kUnitTol = 1e-6f;

struct Topology {
  long vertices = 0, edges = 0, faces = 0;
  long boundary_edges = 0;     ///< edges with one triangle
  long nonmanifold_edges = 0;  ///< edges with more than two
  long misoriented_edges = 0;  ///< a directed edge used twice (neighbours disagree on winding)
  long euler() const { return vertices - edges + faces; }
};

/// Topology of the mesh after welding positions that agree to 1e-4 (split box faces share
/// their edges' positions, computed along different paths, so they differ in the last bits).
Topology topology(const Mesh& m) {
  std::map<std::tuple<long, long, long>, long> id_of;
  std::vector<long> id(m.vertex_count());
  for (size_t i = 0; i < m.vertex_count(); ++i) {
    const glm::vec3 p = m.positions[i];
    const auto key =
        std::make_tuple(std::lround(p.x * 1e4), std::lround(p.y * 1e4), std::lround(p.z * 1e4));
    id[i] = id_of.emplace(key, long(id_of.size())).first->second;
  }
  std::map<std::pair<long, long>, int> undirected, directed;
  for (size_t t = 0; t < m.triangle_count(); ++t)
    for (int k = 0; k < 3; ++k) {
      const long a = id[m.indices[3 * t + k]], b = id[m.indices[3 * t + (k + 1) % 3]];
      ++undirected[{std::min(a, b), std::max(a, b)}];
      ++directed[{a, b}];
    }
  Topology top;
  top.vertices = long(id_of.size());
  top.edges = long(undirected.size());
  top.faces = long(m.triangle_count());
  for (const auto& [e, n] : undirected) {
    top.boundary_edges += n == 1;
    top.nonmanifold_edges += n > 2;
  }
  for (const auto& [e, n] : directed) top.misoriented_edges += n > 1;
  return top;
}

/// Every normal unit; every non-degenerate triangle's winding normal agrees with its vertices'.
void expect_normals_consistent(const Mesh& m) {
  for (const glm::vec3& n : m.normals) ASSERT_NEAR(glm::length(n), 1.0f, kUnitTol);
  for (size_t t = 0; t < m.triangle_count(); ++t) {
    const glm::vec3 a = m.positions[m.indices[3 * t]], b = m.positions[m.indices[3 * t + 1]],
                    c = m.positions[m.indices[3 * t + 2]];
    const glm::vec3 w = glm::cross(b - a, c - a);
    for (int k = 0; k < 3; ++k)
      ASSERT_GT(glm::dot(w, m.normals[m.indices[3 * t + k]]), 0.f) << "triangle " << t;
  }
  EXPECT_NO_THROW(validate_mesh(m));
}

/// Exact area of the UV-sphere polyhedron: its quads are planar isosceles trapezoids (mirror
/// symmetric about the mid-φ plane), its caps isosceles triangles.
double uv_sphere_area(double R, int segs, int rings) {
  const double h = std::sin(std::numbers::pi / segs),
               c = std::cos(std::numbers::pi / segs);  // sin, cos of Δφ/2
  const double t1 = std::numbers::pi / rings;
  const double base = 2 * R * std::sin(t1) * h;
  const double apex = std::hypot(R * std::sin(t1) * c, R - R * std::cos(t1));
  double area = 2 * segs * base * apex / 2;  // both caps
  for (int k = 1; k + 1 < rings; ++k) {
    const double ta = std::numbers::pi * k / rings, tb = std::numbers::pi * (k + 1) / rings;
    const double top = 2 * R * std::sin(ta) * h, bottom = 2 * R * std::sin(tb) * h;
    const double height =
        std::hypot(R * c * (std::sin(tb) - std::sin(ta)), R * (std::cos(ta) - std::cos(tb)));
    area += segs * (top + bottom) / 2 * height;
  }
  return area;
}

/// Exact area of the torus polyhedron (planar isosceles trapezoids, as for the sphere).
double torus_area(double R, double r, int segs, int sides) {
  const double h = std::sin(std::numbers::pi / segs), c = std::cos(std::numbers::pi / segs);
  double area = 0;
  for (int k = 0; k < sides; ++k) {
    const double pa = 2 * std::numbers::pi * k / sides, pb = 2 * std::numbers::pi * (k + 1) / sides;
    const double ra = R + r * std::cos(pa), rb = R + r * std::cos(pb);
    const double height = std::hypot(c * (rb - ra), r * (std::sin(pb) - std::sin(pa)));
    area += segs * (2 * ra * h + 2 * rb * h) / 2 * height;
  }
  return area;
}

TEST(ProceduralMesh, SphereTopologyNormalsArea) {
  const Mesh m = make_sphere(2.0, 64, 32);
  EXPECT_EQ(m.vertex_count(), size_t(2 + 64 * 31));
  EXPECT_EQ(m.triangle_count(), size_t(2 * 64 * 31));
  const Topology t = topology(m);
  EXPECT_EQ(t.euler(), 2);
  EXPECT_EQ(t.boundary_edges + t.nonmanifold_edges + t.misoriented_edges, 0);
  expect_normals_consistent(m);
  for (size_t i = 0; i < m.vertex_count(); ++i) {
    EXPECT_GT(glm::dot(m.normals[i], m.positions[i]), 0.f);  // outward from the centroid (origin)
    EXPECT_NEAR(glm::length(m.positions[i]), 2.0f, 2e-6f);
  }
  const double area = surface_area(m);
  EXPECT_NEAR(area, uv_sphere_area(2.0, 64, 32), kAreaRel * area);
  // Inscribed polyhedron: below 4πr² by a second-order chord error, O(Δθ² + Δφ²) with
  // Δθ = π/32, Δφ = 2π/64 here; the closed form above gives 2.0e-3 relative at 64 × 32.
  // 5e-3 leaves a factor 2.5 and still fails a shape that is visibly too small or large.
  const double exact = 4 * std::numbers::pi * 4.0;
  EXPECT_LT(area, exact);
  EXPECT_GT(area, exact * (1 - 5e-3));
  // Second order: doubling the resolution divides the deficit by ≈ 4.
  const double ratio = (exact - area) / (exact - surface_area(make_sphere(2.0, 128, 64)));
  EXPECT_GT(ratio, 3.5);
  EXPECT_LT(ratio, 4.5);
}

TEST(ProceduralMesh, PlaneGridAndNormal) {
  const Mesh m = make_plane(3.0, 10);
  EXPECT_EQ(m.vertex_count(), 121u);
  EXPECT_EQ(m.triangle_count(), 200u);
  for (size_t i = 0; i < m.vertex_count(); ++i) {
    EXPECT_EQ(m.positions[i].y, 0.f);
    EXPECT_EQ(m.normals[i], glm::vec3(0, 1, 0));
  }
  const Bounds b = m.bounds();
  EXPECT_NEAR(b.lo.x, -1.5, 1e-7);
  EXPECT_NEAR(b.hi.z, 1.5, 1e-7);
  expect_normals_consistent(m);
  EXPECT_NEAR(surface_area(m), 9.0, kAreaRel * 9);
  const Topology t = topology(m);
  EXPECT_EQ(t.euler(), 1);  // a disk
  EXPECT_EQ(t.boundary_edges, 40);
}

TEST(ProceduralMesh, BoxSplitFacesOutwardWatertight) {
  const Mesh m = make_box(2.0, 4);
  EXPECT_EQ(m.vertex_count(), size_t(6 * 25));
  EXPECT_EQ(m.triangle_count(), size_t(6 * 32));
  expect_normals_consistent(m);
  for (size_t i = 0; i < m.vertex_count(); ++i)
    EXPECT_GT(glm::dot(m.normals[i], m.positions[i]), 0.f);
  EXPECT_NEAR(surface_area(m), 24.0, kAreaRel * 24);
  const Topology t = topology(m);  // welded
  EXPECT_EQ(t.euler(), 2);
  EXPECT_EQ(t.boundary_edges + t.nonmanifold_edges + t.misoriented_edges, 0);
}

TEST(ProceduralMesh, TorusTopologyNormalsArea) {
  const double R = 1.0, r = 0.3;
  const Mesh m = make_torus(R, r, 48, 24);
  EXPECT_EQ(m.vertex_count(), size_t(48 * 24));
  EXPECT_EQ(m.triangle_count(), size_t(2 * 48 * 24));
  const Topology t = topology(m);
  EXPECT_EQ(t.euler(), 0);
  EXPECT_EQ(t.boundary_edges + t.nonmanifold_edges + t.misoriented_edges, 0);
  expect_normals_consistent(m);
  for (size_t i = 0; i < m.vertex_count(); ++i) {
    // Outward from the nearest point of the tube's centre circle.
    const glm::vec3 p = m.positions[i];
    const glm::vec3 centre = glm::normalize(glm::vec3(p.x, 0, p.z)) * float(R);
    EXPECT_GT(glm::dot(m.normals[i], p - centre), 0.f);
  }
  const double area = surface_area(m);
  EXPECT_NEAR(area, torus_area(R, r, 48, 24), kAreaRel * area);
  // Chord error as for the sphere: ≈ ((2π/48)²+(2π/24)²)/12 ≈ 7e-3 at most; 1.5e-2 bound.
  EXPECT_NEAR(area, 4 * std::numbers::pi * std::numbers::pi * R * r, 1.5e-2 * area);
}

TEST(ProceduralMesh, ClosedBoxHasInwardNormals) {
  const Mesh m = make_closed_box(2.0, 4);
  expect_normals_consistent(m);  // also checks the winding faces inward with the normals
  for (size_t i = 0; i < m.vertex_count(); ++i)
    EXPECT_LT(glm::dot(m.normals[i], m.positions[i]), 0.f);
  const Topology t = topology(m);
  EXPECT_EQ(t.euler(), 2);
  EXPECT_EQ(t.boundary_edges + t.nonmanifold_edges + t.misoriented_edges, 0);
  EXPECT_NEAR(surface_area(m), 24.0, kAreaRel * 24);
}

TEST(ProceduralMesh, OpenBoxWithSphere) {
  const double size = 2.0, radius = 0.5;
  const Mesh m = make_open_box_with_object(size, 4, radius, 16, 8);
  const size_t box_vertices = 5 * 25;
  ASSERT_EQ(m.vertex_count(), box_vertices + 2 + 16 * 7);
  expect_normals_consistent(m);
  Mesh box, sphere;
  box.positions.assign(m.positions.begin(), m.positions.begin() + box_vertices);
  box.normals.assign(m.normals.begin(), m.normals.begin() + box_vertices);
  box.indices.assign(m.indices.begin(), m.indices.begin() + 5 * 32 * 3);
  const Topology t = topology(box);
  EXPECT_EQ(t.euler(), 1);             // a box without its lid is a disk
  EXPECT_EQ(t.boundary_edges, 4 * 4);  // the rim at y = size
  const glm::dvec3 inside(0, size / 2, 0);
  for (size_t i = 0; i < box_vertices; ++i) {
    EXPECT_LT(glm::dot(glm::dvec3(box.normals[i]), glm::dvec3(box.positions[i]) - inside), 0.0);
    EXPECT_NE(box.normals[i], glm::vec3(0, -1, 0));  // no lid facing down into the box
  }
  const glm::dvec3 centre(0, radius, 0);
  double min_y = 1e9;
  for (size_t i = box_vertices; i < m.vertex_count(); ++i) {
    EXPECT_GT(glm::dot(glm::dvec3(m.normals[i]), glm::dvec3(m.positions[i]) - centre), 0.0);
    min_y = std::min(min_y, double(m.positions[i].y));
  }
  EXPECT_NEAR(min_y, 0.0, 1e-6);  // resting on the floor
  EXPECT_NEAR(surface_area(m), 5 * size * size + uv_sphere_area(radius, 16, 8), 1e-4);
  const Bounds b = m.bounds();
  EXPECT_NEAR(b.lo.y, 0.0, 1e-7);
  EXPECT_NEAR(b.hi.y, size, 1e-6);
}

TEST(ProceduralMesh, SphereOnPlane) {
  const Mesh m = make_sphere_on_plane(1.0, 6.0, 8, 16, 8);
  ASSERT_EQ(m.vertex_count(), size_t(81 + 2 + 16 * 7));
  expect_normals_consistent(m);
  const glm::dvec3 centre(0, 1, 0);
  double min_y = 1e9;
  for (size_t i = 81; i < m.vertex_count(); ++i) {
    EXPECT_GT(glm::dot(glm::dvec3(m.normals[i]), glm::dvec3(m.positions[i]) - centre), 0.0);
    min_y = std::min(min_y, double(m.positions[i].y));
  }
  EXPECT_NEAR(min_y, 0.0, 1e-6);
  for (size_t i = 0; i < 81; ++i) EXPECT_EQ(m.positions[i].y, 0.f);
  EXPECT_EQ(m.source, "procedural:sphere-on-plane");
}

TEST(ProceduralMesh, Deterministic) {
  const Mesh a = make_torus(1, 0.25, 32, 16), b = make_torus(1, 0.25, 32, 16);
  EXPECT_EQ(a.positions, b.positions);
  EXPECT_EQ(a.indices, b.indices);
}

TEST(PrimitiveRegistry, DefaultsAndParams) {
  const Mesh s = make_primitive("sphere", {}, "test");
  EXPECT_EQ(s.vertex_count(), size_t(2 + 64 * 31));  // documented defaults 64 × 32
  const Mesh s2 = make_primitive("sphere", {{"radius", 3}, {"segments", 8}, {"rings", 4}}, "test");
  EXPECT_EQ(s2.vertex_count(), size_t(2 + 8 * 3));
  EXPECT_NEAR(glm::length(s2.positions[0]), 3.0f, 1e-6f);
  for (const PrimitiveInfo& info : primitive_registry()) {
    const Mesh m = make_primitive(info.name, {}, "test");
    EXPECT_NO_THROW(validate_mesh(m)) << info.name;
    EXPECT_EQ(m.source, "procedural:" + info.name);
  }
  EXPECT_EQ(primitive_registry().size(), 7u);
}

TEST(PrimitiveRegistry, ErrorsNameTheSceneField) {
  auto error = [](const std::string& name, const std::map<std::string, double>& p) {
    try {
      make_primitive(name, p, "scene.json: /objects/2");
    } catch (const InputError& e) {
      EXPECT_EQ(e.file(), "scene.json");
      return e.field() + " | " + e.reason();
    }
    return std::string("(no error)");
  };
  std::string e = error("sphre", {});
  EXPECT_EQ(e.substr(0, e.find(" | ")), "/objects/2/primitive");
  EXPECT_NE(e.find("sphere, plane, box, torus, sphere-on-plane, open-box, closed-box"),
            std::string::npos)
      << e;
  e = error("sphere", {{"radus", 1}});
  EXPECT_EQ(e.substr(0, e.find(" | ")), "/objects/2/params/radus");
  EXPECT_NE(e.find("radius (default 1)"), std::string::npos) << e;
  e = error("sphere", {{"segments", 2.5}});
  EXPECT_EQ(e.substr(0, e.find(" | ")), "/objects/2/params/segments");
  e = error("sphere", {{"radius", -1}});
  EXPECT_EQ(e.substr(0, e.find(" | ")), "/objects/2/params/radius");
  // Before: accepted, every float32 position 0.
  e = error("sphere", {{"radius", 1e-300}});
  EXPECT_EQ(e, "/objects/2/params/radius | must be in [1e-6, 1e6], got 1e-300") << e;
  e = error("plane", {{"size", 1e7}});
  EXPECT_EQ(e, "/objects/2/params/size | must be in [1e-6, 1e6], got 1e+07") << e;
  e = error("torus", {{"minor_radius", 2}});
  EXPECT_EQ(e.substr(0, e.find(" | ")), "/objects/2/params/minor_radius");
  e = error("plane", {{"divisions", 1e7}});
  EXPECT_EQ(e.substr(0, e.find(" | ")), "/objects/2/params/divisions");
  e = error("open-box", {{"object_radius", 1.5}});
  EXPECT_EQ(e.substr(0, e.find(" | ")), "/objects/2/params/object_radius");
  // Counts within kMaxCount can still exceed the vertex limit: a box of 4096 divisions would
  // be 6·4097² = 6·16,785,409 = 100,712,454 vertices. Before: built in full (> 3 GB, killed
  // by a 3 GB RSS limit after 37 s under ASan) before any limit was checked.
  e = error("box", {{"divisions", 4096}});
  EXPECT_EQ(e, "/objects/2/params | \"box\" with these parameters has 100712454 vertices; " +
                   limit_note(Limit::MeshVertices))
      << e;
  e = error("open-box", {{"divisions", 2048}, {"segments", 4096}, {"rings", 4096}});
  EXPECT_NE(e.find("has " + std::to_string(5 * 2049 * 2049 + 2 + 4095 * 4096) + " vertices"),
            std::string::npos)
      << e;
  // Exact at the boundary, with each primitive's own count: a plane of n cells has (n+1)².
  ::setenv("PRTLAB_MAX_VERTICES", "9", 1);
  EXPECT_EQ(make_primitive("plane", {{"divisions", 2}}, "t").vertex_count(), 9u);
  EXPECT_EQ(error("plane", {{"divisions", 3}}).substr(0, 16), "/objects/2/param");
  ::setenv("PRTLAB_MAX_VERTICES", "26", 1);  // a sphere: 2 + (rings − 1)·segments
  EXPECT_EQ(make_primitive("sphere", {{"segments", 8}, {"rings", 4}}, "t").vertex_count(), 26u);
  EXPECT_EQ(error("sphere", {{"segments", 9}, {"rings", 4}}).substr(0, 16), "/objects/2/param");
  ::setenv("PRTLAB_MAX_VERTICES", "12", 1);  // a torus: segments·sides
  EXPECT_EQ(make_primitive("torus", {{"segments", 4}, {"sides", 3}}, "t").vertex_count(), 12u);
  EXPECT_EQ(error("torus", {{"segments", 4}, {"sides", 4}}).substr(0, 16), "/objects/2/param");
  ::setenv("PRTLAB_MAX_VERTICES", "24", 1);  // a box: 6·(n+1)²
  EXPECT_EQ(make_primitive("box", {{"divisions", 1}}, "t").vertex_count(), 24u);
  EXPECT_EQ(make_primitive("closed-box", {{"divisions", 1}}, "t").vertex_count(), 24u);
  EXPECT_EQ(error("closed-box", {{"divisions", 2}}).substr(0, 16), "/objects/2/param");
  ::setenv("PRTLAB_MAX_VERTICES", "34", 1);  // open box 5·4 + sphere 2 + 2·6; on plane 4 + 14 …
  EXPECT_EQ(make_primitive("open-box", {{"divisions", 1}, {"segments", 6}, {"rings", 3}}, "t")
                .vertex_count(),
            34u);
  EXPECT_EQ(make_primitive("sphere-on-plane",
                           {{"plane_divisions", 4}, {"segments", 7}, {"rings", 2}}, "t")
                .vertex_count(),
            34u);  // 5² + 2 + 1·7
  EXPECT_EQ(error("sphere-on-plane", {{"plane_divisions", 4}, {"segments", 8}, {"rings", 2}})
                .substr(0, 16),
            "/objects/2/param");
  ::unsetenv("PRTLAB_MAX_VERTICES");
  try {
    make_primitive("cube", {}, "inline");
    FAIL();
  } catch (const InputError& ex) {
    EXPECT_EQ(ex.file(), "inline");
    EXPECT_EQ(ex.field(), "primitive");
  }
}

}  // namespace
}  // namespace prt
