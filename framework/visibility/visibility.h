// prtlab/visibility/visibility.h — shadow and hit rays against the scene, through Embree 3.
//
// One Visibility object owns an Embree device and a scene built from a prt::Mesh (one triangle
// geometry, RTC_BUILD_QUALITY_HIGH: built once, traced millions of times). It is immutable after
// construction and safe to trace from many threads at once.
//
// Rays are traced in streams (rtcOccluded1M / rtcIntersect1M with the INCOHERENT flag), which
// Embree 3 cuts into packets of 8 consecutive rays. What a packet holds is the caller's choice:
// TransferSolver::shadowed orders a batch's rays sample by sample across neighbouring vertices
// (transfer_solver.h, "Ray order"), so a packet is ~8 nearly parallel rays from nearby origins.
// Measured on these machines (Embree 3.13.5): for one vertex's rays fanning over its
// hemisphere the stream path beat single rays by ~1.5x and the COHERENT flag was ~2.4x slower;
// on the sample-by-sample order COHERENT is still ~2x slower than INCOHERENT (`bench
// transfer`, CPU seconds). A ray's result (flag, triangle, u, v bits) does not depend on its
// packet mates in these tests: the solver's batched results equal single-ray ones
// (transfer_test.cpp).
//
// Precision: two things make a ray from a surface hit that same surface at t ≈ 0
// ("shadow acne"): float rounding in the triangle test, and positions far from the origin.
//   1. Recentring. The BVH is built from positions minus the bounds' centre (computed in
//      double, so the subtraction is exact for float inputs); rays are moved the same way.
//      A scene 1e5 away from the origin then traces exactly like the same scene at the origin:
//      float rounding scales with |coordinate| ≤ diagonal/2, not with the translation.
//   2. Origin offset along the normal (a vertex's own normal, oriented to the ray's side):
//          origin = p + δ·n,   δ = kOffsetUlps · ε · D,   ε = 2⁻²³ (float epsilon), D = diagonal
//      with kOffsetUlps = 128: Embree's watertight test errs by a few ulps of the coordinates
//      (≤ D/2 after recentring), so δ is a ~30x margin, and δ = 1.5e-5·D is far below any
//      feature a PRT scene resolves (geometry closer than δ above a surface is missed).
//      tnear = 0. Without the offset a vertex on a flat floor shadows itself on ~half its rays;
//      with an offset of, say, 1e-2·D a thin wall 1e-3 above the floor no longer shadows it.
//   3. Concave edges (vertex_origin only). A vertex on the edge where a floor meets a wall lies
//      in the wall's plane, so its rays into the wall would start on the wall and, hitting it
//      at t = 0, not count: light leaks along every inner corner (a closed box let ~20% of
//      its rays out). Vertex rays therefore also start δ into the vertex's own triangle fan:
//          origin_v = p + δ·n + δ·t̂,   t̂ = the unit tangent towards the mean of the centroids
//      of the triangles around v (0 where the fan is symmetric, e.g. inside a grid).
// Only rays with n·ω > 0 should be traced (the caller decides; these functions trace whatever
// they are given).
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include <glm/vec3.hpp>

#include "mesh/mesh.h"

// Embree's handles, without including rtcore.h in every user of this header.
typedef struct RTCDeviceTy* RTCDevice;
typedef struct RTCSceneTy* RTCScene;

namespace prt {

/// A ray in world space: origin o (already offset, see offset_origin), unit direction d,
/// segment [0, tfar).
struct VisRay {
  glm::dvec3 origin;
  glm::dvec3 dir;
  double tfar = 1e30;
};

/// A ray in Embree's own layout (RTCRay, embree3/rtcore_ray.h) and Embree's coordinates (world
/// minus embree_origin()), for callers that build their rays straight into the buffer Embree
/// traces (TransferSolver::shadowed): no VisRay, no double → float copy per ray.
/// visibility.cpp static_asserts that it matches RTCRay field by field. Fill every field:
/// tnear = 0, time = 0, mask = 0xFFFFFFFF, id = flags = 0 (what fill_ray writes for a VisRay).
struct alignas(16) EmbreeRay {
  float org_x, org_y, org_z, tnear;
  float dir_x, dir_y, dir_z, time;
  float tfar;  ///< after occlude_embree: −inf if occluded (Embree's marker), else unchanged
  uint32_t mask, id, flags;
};

/// Embree's RTCRayHit (ray + hit), likewise checked against rtcore_ray.h. Before
/// intersect_embree set geom_id = prim_id = inst_id = UINT32_MAX; after it, geom_id ==
/// UINT32_MAX means the ray escaped, else prim_id is the triangle and (u, v) its barycentrics.
struct alignas(16) EmbreeRayHit {
  EmbreeRay ray;
  float ng_x, ng_y, ng_z, u, v;
  uint32_t prim_id, geom_id, inst_id;
};

/// The first hit of a ray: triangle index into Mesh::indices/3 and Embree's barycentrics
/// (p = (1−u−v)·p0 + u·p1 + v·p2), or triangle == UINT32_MAX if it escaped.
struct VisHit {
  uint32_t triangle = UINT32_MAX;
  float u = 0, v = 0;
  float t = 0;  ///< hit distance (world units), meaningful only if triangle != UINT32_MAX
};

class Visibility {
 public:
  static constexpr double kOffsetUlps = 128.0;
  static constexpr double kFloatEpsilon = 1.0 / 8388608.0;  // 2⁻²³
  /// Streams are cut into pieces of this many rays (scratch on the stack: 48 KB of RTCRay,
  /// 80 KB of RTCRayHit). Measured on the bench mesh, one thread: 256 → 1024 raised the
  /// shadowed pass from 0.72 to 0.80 of raw Embree throughput.
  static constexpr size_t kStreamChunk = 1024;

  /// Builds the BVH (0.1–0.2 s for 100k triangles). Throws InputError(mesh.source, "", …) for a
  /// mesh with no triangles; Embree errors (e.g. out of memory) become std::runtime_error with
  /// Embree's message.
  explicit Visibility(const Mesh& mesh);
  ~Visibility();
  Visibility(const Visibility&) = delete;
  Visibility& operator=(const Visibility&) = delete;
  Visibility(Visibility&& other) noexcept;
  Visibility& operator=(Visibility&& other) noexcept;

  /// δ above, in world units.
  double ray_offset() const { return offset_; }
  /// p + δ·n (n unit): where a ray leaving the surface at an arbitrary point p starts.
  glm::dvec3 offset_origin(const glm::dvec3& p, const glm::dvec3& n) const {
    return p + offset_ * n;
  }
  /// Where the rays of mesh vertex v start: p + δ·n + δ·t̂ (point 3 above; n = the mesh normal).
  glm::dvec3 vertex_origin(size_t v) const;
  size_t triangle_count() const { return triangles_; }

  /// occluded[i] = 1 if rays[i] hits any triangle in [0, tfar), else 0. Thread safe.
  void occluded_stream(const VisRay* rays, size_t n, uint8_t* occluded) const;
  /// hits[i] = the closest hit of rays[i] (or escaped). Thread safe.
  void intersect_stream(const VisRay* rays, size_t n, VisHit* hits) const;

  /// The same two traces on rays already in Embree's layout, in place (no copies), in pieces of
  /// kStreamChunk rays. Thread safe.
  void occlude_embree(EmbreeRay* rays, size_t n) const;
  void intersect_embree(EmbreeRayHit* rays, size_t n) const;
  /// vertex_origin(v) in Embree's coordinates: float(origin_v − embree_origin()) per component,
  /// exactly the origin occluded_stream gives a VisRay starting at vertex_origin(v).
  glm::vec3 vertex_origin_embree(size_t v) const {
    const glm::dvec3 o = vertex_origin(v) - centre_;
    return glm::vec3(static_cast<float>(o.x), static_cast<float>(o.y), static_cast<float>(o.z));
  }

  /// Single-ray conveniences for tests and brute-force paths (slower: one ray per call).
  bool occluded(const VisRay& ray) const;
  VisHit intersect(const VisRay& ray) const;

  /// Raw stream access for `prtlab bench`: rays already in Embree's layout. See visibility.cpp.
  RTCScene embree_scene() const { return scene_; }
  /// The translation applied to world positions before they reach Embree (the bounds' centre).
  const glm::dvec3& embree_origin() const { return centre_; }

 private:
  void release();
  void compute_vertex_origins(const Mesh& mesh);

  RTCDevice device_ = nullptr;
  RTCScene scene_ = nullptr;
  glm::dvec3 centre_{0.0};
  std::vector<glm::dvec3> vertex_origins_;  ///< origin_v for every mesh vertex
  double offset_ = 0;
  size_t triangles_ = 0;
};

}  // namespace prt
