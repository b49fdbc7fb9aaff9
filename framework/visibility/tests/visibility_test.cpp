// Tests of the shadow-ray machinery: self-intersection, thin gaps, far-from-origin scenes,
// hit records. Expected values are geometric facts (which rays must hit what), not outputs.
#include "visibility/visibility.h"

#include <cmath>
#include <numbers>
#include <vector>

#include <glm/geometric.hpp>
#include <glm/mat3x3.hpp>
#include <gtest/gtest.h>

#include "core/error.h"

namespace prt {
namespace {

// A tilted frame: axis-aligned planes are too easy (a float origin on y = 1e5 rounds back
// exactly into the plane); tilted ones put rounding errors on both sides of the surface.
// Rows: tangent, normal, bitangent (orthonormal: a rotation by 0.7 rad about (1,2,3)/√14).
glm::dmat3 tilt() {
  const glm::dvec3 a = glm::dvec3(1, 2, 3) / std::sqrt(14.0);
  const double c = std::cos(0.7), s = std::sin(0.7);
  glm::dmat3 r;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      r[j][i] = (i == j ? c : 0) + (1 - c) * a[i] * a[j] +
                s * (i == 0   ? (j == 1   ? -a.z
                                 : j == 2 ? a.y
                                          : 0)
                     : i == 1 ? (j == 0   ? a.z
                                 : j == 2 ? -a.x
                                          : 0)
                              : (j == 0   ? -a.y
                                 : j == 1 ? a.x
                                          : 0));
  return r;
}
const glm::dmat3 kTilt = tilt();
glm::dvec3 up() { return kTilt * glm::dvec3(0, 1, 0); }
// Local (x, y, z) around centre c → world.
glm::dvec3 local(glm::dvec3 c, double x, double y, double z) {
  return c + kTilt * glm::dvec3(x, y, z);
}

// A square of side 2·half in the tilted plane through c, normal up().
void add_quad(Mesh& m, glm::dvec3 c, double half) {
  const uint32_t base = static_cast<uint32_t>(m.positions.size());
  const double xs[4] = {-half, half, half, -half}, zs[4] = {-half, -half, half, half};
  for (int i = 0; i < 4; ++i) {
    m.positions.emplace_back(glm::vec3(local(c, xs[i], 0, zs[i])));
    m.normals.emplace_back(glm::vec3(up()));
    m.vertex_material.push_back(0);
  }
  // Counter-clockwise seen from +Y.
  for (uint32_t t : {0u, 2u, 1u, 0u, 3u, 2u}) m.indices.push_back(base + t);
}

// Deterministic directions over the hemisphere around up(), cos θ from 1 down to min_cos
// (grazing rays are the hardest case for self-intersection).
std::vector<glm::dvec3> upper_hemisphere(int n_theta, int n_phi, double min_cos = 1e-4) {
  std::vector<glm::dvec3> d;
  for (int i = 0; i < n_theta; ++i) {
    double c = 1.0 - (1.0 - min_cos) * i / (n_theta - 1);
    double s = std::sqrt(1 - c * c);
    for (int j = 0; j < n_phi; ++j) {
      double p = 2 * std::numbers::pi * (j + 0.37) / n_phi;
      d.push_back(kTilt * glm::dvec3(s * std::cos(p), c, s * std::sin(p)));
    }
  }
  return d;
}

// Points on the quad whose corners are mesh vertices base..base+3, interpolated in double from
// the float corners: far from the origin the corners are rounded (by up to 4e-3 at 1e5), and
// a PRT ray starts on the mesh as stored, not on the ideal plane.
std::vector<glm::dvec3> quad_points(const Mesh& m, uint32_t base) {
  std::vector<glm::dvec3> p;
  const glm::dvec3 c0(m.positions[base]), c1(m.positions[base + 1]), c2(m.positions[base + 2]),
      c3(m.positions[base + 3]);
  for (double a : {0.0, 0.13, 0.5, 1.0})
    for (double b : {0.0, 0.29, 0.5, 1.0}) {
      if (a + b > 1) continue;
      // Triangles (0, 2, 1) and (0, 3, 2).
      p.push_back((1 - a - b) * c0 + a * c2 + b * c1);
      p.push_back((1 - a - b) * c0 + a * c3 + b * c2);
    }
  return p;
}

size_t count_occluded(const Visibility& vis, const std::vector<glm::dvec3>& points,
                      const std::vector<glm::dvec3>& dirs, glm::dvec3 n) {
  std::vector<VisRay> rays;
  for (auto& p : points)
    for (auto& d : dirs) rays.push_back({vis.offset_origin(p, n), d, 1e30});
  std::vector<uint8_t> occ(rays.size());
  vis.occluded_stream(rays.data(), rays.size(), occ.data());
  size_t k = 0;
  for (uint8_t o : occ) k += o;
  return k;
}

// min_cos: far from the origin the stored corners are rounded off the plane (≤ 0.0068 at 1e5),
// so the two triangles of the quad meet at a fold of up to ~0.01 rad: rays flatter than that
// may really hit the other triangle of the stored mesh. 0.03 stays clear of it.
void check_single_quad_does_not_shadow_itself(glm::dvec3 centre, double min_cos) {
  Mesh m;
  add_quad(m, centre, 1.0);
  Visibility vis(m);
  auto dirs = upper_hemisphere(40, 64, min_cos);
  EXPECT_EQ(count_occluded(vis, quad_points(m, 0), dirs, up()), 0u);
}

void check_thin_gap_shadows(glm::dvec3 centre, double gap, double min_cos) {
  Mesh m;
  add_quad(m, centre, 1.0);
  add_quad(m, local(centre, 0, gap, 0), 1.0);
  Visibility vis(m);
  ASSERT_LT(vis.ray_offset(), 0.1 * gap) << "offset too large for this test";
  // From the lower quad, every steep upward ray must hit the upper one (grazing rays from near
  // the edge escape through the side, so only directions within 60° of the normal count, from
  // points at most 0.9 from the centre: they cross the upper plane within 0.9 + √3·gap < 1).
  std::vector<glm::dvec3> interior;
  for (const auto& p : quad_points(m, 0)) {
    glm::dvec3 q = glm::transpose(kTilt) * (p - centre);  // local coordinates
    if (std::abs(q.x) <= 0.9 && std::abs(q.z) <= 0.9) interior.push_back(p);
  }
  ASSERT_GT(interior.size(), 4u);
  auto steep = upper_hemisphere(6, 16);  // cos θ ≥ 1e-4 … but restrict to steep ones:
  std::vector<glm::dvec3> dirs;
  for (auto& d : steep)
    if (glm::dot(d, up()) > 0.5) dirs.push_back(d);
  ASSERT_FALSE(dirs.empty());
  EXPECT_EQ(count_occluded(vis, interior, dirs, up()), interior.size() * dirs.size());
  // From the top of the upper quad nothing is above: no ray is occluded.
  EXPECT_EQ(count_occluded(vis, quad_points(m, 4), upper_hemisphere(20, 32, min_cos), up()), 0u);
}

TEST(Visibility, OffsetFormula) {
  Mesh m;
  m.positions = {{0, 0, 0}, {2, 0, 0}, {0, 0, 2}};  // bounds 2×0×2: diagonal 2√2
  m.normals = {{0, 1, 0}, {0, 1, 0}, {0, 1, 0}};
  m.indices = {0, 1, 2};
  Visibility vis(m);
  EXPECT_DOUBLE_EQ(vis.ray_offset(), 128.0 * std::ldexp(1.0, -23) * 2.0 * std::sqrt(2.0));
}

TEST(Visibility, SingleQuadDoesNotShadowItself) {
  check_single_quad_does_not_shadow_itself({0, 0, 0}, 1e-4);
}

TEST(Visibility, ThinGapIsShadowed) { check_thin_gap_shadows({0, 0, 0}, 1e-3, 1e-4); }

// 1e5 from the origin float positions are spaced 2⁻⁷ ≈ 0.0078 apart, so a 1e-3 gap cannot be
// represented; 0.05 can. Without recentring, float rounding at 1e5 (~4e-3) exceeds the
// offset (~4e-5) and the quad shadows itself.
TEST(Visibility, FarFromOriginSingleQuad) {
  check_single_quad_does_not_shadow_itself({1e5, 1e5, -1e5}, 0.03);
}
TEST(Visibility, FarFromOriginThinGap) { check_thin_gap_shadows({1e5, 1e5, -1e5}, 0.05, 0.03); }

// A floor y = 0 meeting a wall x = 0 (an inner corner). The floor's vertices on the shared
// edge lie in the wall's plane: rays from them into the wall (x < 0) must be blocked, rays
// away from it free. Offsetting along the normal alone leaves such origins on the wall,
// where the hit at t = 0 does not count and the corner leaks light.
TEST(Visibility, ConcaveEdgeVerticesSeeTheAdjacentWall) {
  Mesh m;
  const int n = 4;
  auto grid = [&](glm::dvec3 o, glm::dvec3 du, glm::dvec3 dv, glm::vec3 normal) {
    const uint32_t base = static_cast<uint32_t>(m.positions.size());
    for (int j = 0; j <= n; ++j)
      for (int i = 0; i <= n; ++i) {
        m.positions.emplace_back(glm::vec3(o + du * (double(i) / n) + dv * (double(j) / n)));
        m.normals.push_back(normal);
      }
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        const uint32_t a = base + j * (n + 1) + i;
        for (uint32_t t : {a, a + 1, a + n + 2, a, a + n + 2, a + n + 1}) m.indices.push_back(t);
      }
  };
  grid({0, 0, -1}, {2, 0, 0}, {0, 0, 2}, {0, 1, 0});  // floor x ∈ [0, 2], vertices 0..24
  grid({0, 0, -1}, {0, 2, 0}, {0, 0, 2}, {1, 0, 0});  // wall y ∈ [0, 2]
  m.vertex_material.assign(m.positions.size(), 0);
  Visibility vis(m);
  for (int j = 1; j < n; ++j) {  // floor vertices on the edge x = 0 (not the corners)
    const size_t v = size_t(j) * size_t(n + 1);
    ASSERT_EQ(m.positions[v].x, 0.0f);
    const glm::dvec3 o = vis.vertex_origin(v);
    EXPECT_GT(o.x, 0.0);  // moved into the floor's fan, off the wall
    EXPECT_GT(o.y, 0.0);  // and above the floor
    for (double a : {0.1, 0.5, 0.9}) {
      const glm::dvec3 into_wall = glm::normalize(glm::dvec3(-1, a, 0.2));
      const glm::dvec3 away = glm::normalize(glm::dvec3(1, a, 0.2));
      EXPECT_TRUE(vis.occluded({o, into_wall, 1e30})) << "vertex " << v << " a " << a;
      EXPECT_FALSE(vis.occluded({o, away, 1e30})) << "vertex " << v << " a " << a;
    }
  }
  // Inside the floor the fan is symmetric: the origin is p + δ·n exactly.
  const size_t inner = 2 * (n + 1) + 2;
  const glm::dvec3 p(m.positions[inner]);
  EXPECT_EQ(vis.vertex_origin(inner), p + vis.ray_offset() * glm::dvec3(0, 1, 0));
}

TEST(Visibility, IntersectReturnsTriangleAndBarycentrics) {
  Mesh m;
  m.positions = {{0, 0, 0}, {1, 0, 0}, {0, 0, 1}};
  m.normals = {{0, 1, 0}, {0, 1, 0}, {0, 1, 0}};
  m.vertex_material = {0, 0, 0};
  m.indices = {0, 1, 2};
  add_quad(m, {5, 0, 5}, 0.5);  // a second, far-away part: triangles 1 and 2
  Visibility vis(m);
  // Point (0.25, 0, 0.5) = (1−u−v)·p0 + u·p1 + v·p2 with u = 0.25, v = 0.5; shoot down at it.
  VisRay r{{0.25, 2.0, 0.5}, {0, -1, 0}, 1e30};
  VisHit h = vis.intersect(r);
  ASSERT_EQ(h.triangle, 0u);
  EXPECT_NEAR(h.u, 0.25f, 1e-6f);
  EXPECT_NEAR(h.v, 0.5f, 1e-6f);
  EXPECT_NEAR(h.t, 2.0f, 1e-5f);
  EXPECT_TRUE(vis.occluded(r));
  // tfar before the surface: no hit.
  r.tfar = 1.5;
  EXPECT_FALSE(vis.occluded(r));
  EXPECT_EQ(vis.intersect(r).triangle, UINT32_MAX);
  // Into the far quad.
  VisHit q = vis.intersect({{5.2, 1.0, 4.9}, {0, -1, 0}, 1e30});
  EXPECT_TRUE(q.triangle == 1u || q.triangle == 2u);
  // Missing everything.
  EXPECT_EQ(vis.intersect({{0.25, 2.0, 0.5}, {0, 1, 0}, 1e30}).triangle, UINT32_MAX);
}

TEST(Visibility, StreamsLongerThanOneChunk) {
  Mesh m;
  add_quad(m, {0, 1, 0}, 1.0);
  Visibility vis(m);
  // 1000 rays (several chunks) from 1 below the quad, alternating towards and away from it.
  std::vector<VisRay> rays;
  for (int i = 0; i < 1000; ++i)
    rays.push_back({local({0, 1, 0}, -0.9 + 1.8 * (i % 37) / 36.0, -1, 0.1),
                    ((i % 2) ? 1.0 : -1.0) * up(), 1e30});
  std::vector<uint8_t> occ(rays.size());
  std::vector<VisHit> hits(rays.size());
  vis.occluded_stream(rays.data(), rays.size(), occ.data());
  vis.intersect_stream(rays.data(), rays.size(), hits.data());
  for (int i = 0; i < 1000; ++i) {
    EXPECT_EQ(occ[i], (i % 2) ? 1 : 0) << i;
    EXPECT_EQ(hits[i].triangle != UINT32_MAX, (i % 2) == 1) << i;
  }
}

// The in-place Embree-layout paths (what TransferSolver::shadowed traces) on rays built by
// hand: the expected flags are the geometry's (a ray from below the quad towards it is
// blocked, away from it escapes), independent of the VisRay path.
TEST(Visibility, EmbreeLayoutStreamsInPlace) {
  Mesh m;
  add_quad(m, {0, 1, 0}, 1.0);
  Visibility vis(m);
  const glm::dvec3 c = vis.embree_origin();
  const int n = 2500;  // several kStreamChunk pieces
  std::vector<EmbreeRay> rays(n);
  std::vector<EmbreeRayHit> hit_rays(n);
  for (int i = 0; i < n; ++i) {
    const glm::dvec3 o = local({0, 1, 0}, -0.9 + 1.8 * (i % 37) / 36.0, -1, 0.1) - c;
    const double s = (i % 2) ? 1.0 : -1.0;
    const glm::dvec3 d = s * up();
    EmbreeRay& r = rays[i];
    r.org_x = float(o.x), r.org_y = float(o.y), r.org_z = float(o.z), r.tnear = 0;
    r.dir_x = float(d.x), r.dir_y = float(d.y), r.dir_z = float(d.z), r.time = 0;
    r.tfar = INFINITY, r.mask = 0xFFFFFFFFu, r.id = 0, r.flags = 0;
    hit_rays[i].ray = r;
    hit_rays[i].geom_id = hit_rays[i].prim_id = hit_rays[i].inst_id = UINT32_MAX;
  }
  vis.occlude_embree(rays.data(), rays.size());
  vis.intersect_embree(hit_rays.data(), hit_rays.size());
  for (int i = 0; i < n; ++i) {
    const bool blocked = (i % 2) == 1;
    EXPECT_EQ(rays[i].tfar < 0.0f, blocked) << i;
    EXPECT_EQ(hit_rays[i].geom_id != UINT32_MAX, blocked) << i;
    if (blocked) {
      EXPECT_LT(hit_rays[i].prim_id, vis.triangle_count()) << i;
      // The quad is 1 above the origin row: the hit distance is 1 (float rounding only).
      EXPECT_NEAR(hit_rays[i].ray.tfar, 1.0f, 1e-5f) << i;
    }
  }
}

TEST(Visibility, BadMeshIsInputError) {
  Mesh empty;
  empty.source = "empty.obj";
  EXPECT_THROW(Visibility{empty}, InputError);
  Mesh bad;
  bad.source = "bad.obj";
  bad.positions = {{0, 0, 0}, {1, 0, 0}, {0, 0, 1}};
  bad.indices = {0, 1, 7};
  EXPECT_THROW(Visibility{bad}, InputError);
}

TEST(Visibility, MoveKeepsTheScene) {
  Mesh m;
  add_quad(m, {0, 1, 0}, 1.0);
  Visibility a(m);
  Visibility b(std::move(a));
  EXPECT_TRUE(b.occluded({local({0, 1, 0}, 0, -1, 0), up(), 1e30}));
}

}  // namespace
}  // namespace prt
