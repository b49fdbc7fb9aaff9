#include "visibility/visibility.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <embree3/rtcore.h>
#include <glm/common.hpp>
#include <glm/geometric.hpp>

#include "core/error.h"

namespace prt {
namespace {

// Embree reports errors through a callback inside the failing API call; throwing through its C
// frames is undefined, so the callback records the message and check() throws after the call.
thread_local std::string t_embree_message;

void error_callback(void*, RTCError code, const char* message) {
  t_embree_message = std::string("Embree error ") + std::to_string(static_cast<int>(code)) + ": " +
                     (message ? message : "(no message)");
}

void check(RTCDevice device, const char* what) {
  RTCError code = rtcGetDeviceError(device);
  if (code == RTC_ERROR_NONE) return;
  std::string msg =
      t_embree_message.empty() ? "Embree error " + std::to_string(int(code)) : t_embree_message;
  t_embree_message.clear();
  throw std::runtime_error(std::string(what) + ": " + msg);
}

// EmbreeRay / EmbreeRayHit (visibility.h) are RTCRay / RTCRayHit spelled without rtcore.h;
// buffers of them go to rtcOccluded1M / rtcIntersect1M as they are.
#define PRT_SAME_FIELD(A, B, a, b) \
  static_assert(offsetof(A, a) == offsetof(B, b) && sizeof(A::a) == sizeof(B::b), #a)
PRT_SAME_FIELD(EmbreeRay, RTCRay, org_x, org_x);
PRT_SAME_FIELD(EmbreeRay, RTCRay, org_y, org_y);
PRT_SAME_FIELD(EmbreeRay, RTCRay, org_z, org_z);
PRT_SAME_FIELD(EmbreeRay, RTCRay, tnear, tnear);
PRT_SAME_FIELD(EmbreeRay, RTCRay, dir_x, dir_x);
PRT_SAME_FIELD(EmbreeRay, RTCRay, dir_y, dir_y);
PRT_SAME_FIELD(EmbreeRay, RTCRay, dir_z, dir_z);
PRT_SAME_FIELD(EmbreeRay, RTCRay, time, time);
PRT_SAME_FIELD(EmbreeRay, RTCRay, tfar, tfar);
PRT_SAME_FIELD(EmbreeRay, RTCRay, mask, mask);
PRT_SAME_FIELD(EmbreeRay, RTCRay, id, id);
PRT_SAME_FIELD(EmbreeRay, RTCRay, flags, flags);
PRT_SAME_FIELD(EmbreeRayHit, RTCRayHit, ray, ray);
PRT_SAME_FIELD(EmbreeRayHit, RTCRayHit, ng_x, hit.Ng_x);
PRT_SAME_FIELD(EmbreeRayHit, RTCRayHit, ng_y, hit.Ng_y);
PRT_SAME_FIELD(EmbreeRayHit, RTCRayHit, ng_z, hit.Ng_z);
PRT_SAME_FIELD(EmbreeRayHit, RTCRayHit, u, hit.u);
PRT_SAME_FIELD(EmbreeRayHit, RTCRayHit, v, hit.v);
PRT_SAME_FIELD(EmbreeRayHit, RTCRayHit, prim_id, hit.primID);
PRT_SAME_FIELD(EmbreeRayHit, RTCRayHit, geom_id, hit.geomID);
PRT_SAME_FIELD(EmbreeRayHit, RTCRayHit, inst_id, hit.instID);
#undef PRT_SAME_FIELD
// Two asserts each: clang-tidy's misc-redundant-expression sees `a == b && c == d` whose sides
// evaluate to the same constants as one expression repeated.
static_assert(sizeof(EmbreeRay) == sizeof(RTCRay));
static_assert(alignof(EmbreeRay) == alignof(RTCRay));
static_assert(sizeof(EmbreeRayHit) == sizeof(RTCRayHit));
static_assert(alignof(EmbreeRayHit) == alignof(RTCRayHit));
static_assert(RTC_INVALID_GEOMETRY_ID == UINT32_MAX);

RTCIntersectContext incoherent_context() {
  RTCIntersectContext ctx;
  rtcInitIntersectContext(&ctx);
  ctx.flags = RTC_INTERSECT_CONTEXT_FLAG_INCOHERENT;
  return ctx;
}

inline void fill_ray(EmbreeRay& r, const VisRay& in, const glm::dvec3& centre) {
  glm::dvec3 o = in.origin - centre;
  r.org_x = static_cast<float>(o.x);
  r.org_y = static_cast<float>(o.y);
  r.org_z = static_cast<float>(o.z);
  r.tnear = 0.0f;
  r.dir_x = static_cast<float>(in.dir.x);
  r.dir_y = static_cast<float>(in.dir.y);
  r.dir_z = static_cast<float>(in.dir.z);
  r.time = 0.0f;
  r.tfar = in.tfar >= 3e38 ? std::numeric_limits<float>::infinity() : static_cast<float>(in.tfar);
  r.mask = 0xFFFFFFFFu;
  r.id = 0;
  r.flags = 0;
}

}  // namespace

Visibility::Visibility(const Mesh& mesh) {
  triangles_ = mesh.triangle_count();
  if (triangles_ == 0) throw InputError(mesh.source, "", "visibility needs at least one triangle");
  glm::dvec3 lo(std::numeric_limits<double>::max()), hi(-std::numeric_limits<double>::max());
  for (const auto& p : mesh.positions) {
    glm::dvec3 q(p);
    lo = glm::min(lo, q);
    hi = glm::max(hi, q);
  }
  centre_ = 0.5 * (lo + hi);
  double diagonal = glm::length(hi - lo);
  if (!std::isfinite(diagonal)) throw InputError(mesh.source, "positions", "not finite");
  // A degenerate (all-points-equal) mesh still gets a positive offset.
  offset_ = kOffsetUlps * kFloatEpsilon * std::max(diagonal, 1e-30);

  device_ = rtcNewDevice(nullptr);
  if (!device_) throw std::runtime_error("Embree: rtcNewDevice failed: " + t_embree_message);
  rtcSetDeviceErrorFunction(device_, error_callback, nullptr);
  try {
    scene_ = rtcNewScene(device_);
    check(device_, "rtcNewScene");
    rtcSetSceneBuildQuality(scene_, RTC_BUILD_QUALITY_HIGH);
    RTCGeometry geom = rtcNewGeometry(device_, RTC_GEOMETRY_TYPE_TRIANGLE);
    check(device_, "rtcNewGeometry");
    auto* v = static_cast<float*>(rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_VERTEX, 0,
                                                          RTC_FORMAT_FLOAT3, 3 * sizeof(float),
                                                          mesh.positions.size()));
    auto* idx = static_cast<unsigned*>(rtcSetNewGeometryBuffer(
        geom, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, 3 * sizeof(unsigned), triangles_));
    if (!v || !idx) {
      rtcReleaseGeometry(geom);
      check(device_, "rtcSetNewGeometryBuffer");
      throw std::runtime_error("Embree: cannot allocate geometry buffers");
    }
    for (size_t i = 0; i < mesh.positions.size(); ++i) {
      glm::dvec3 q = glm::dvec3(mesh.positions[i]) - centre_;
      v[3 * i + 0] = static_cast<float>(q.x);
      v[3 * i + 1] = static_cast<float>(q.y);
      v[3 * i + 2] = static_cast<float>(q.z);
    }
    const size_t nv = mesh.positions.size();
    for (size_t i = 0; i < 3 * triangles_; ++i) {
      if (mesh.indices[i] >= nv) {
        rtcReleaseGeometry(geom);
        throw InputError(mesh.source, "indices/" + std::to_string(i),
                         "vertex index " + std::to_string(mesh.indices[i]) + " out of range");
      }
      idx[i] = mesh.indices[i];
    }
    rtcCommitGeometry(geom);
    rtcAttachGeometry(scene_, geom);
    rtcReleaseGeometry(geom);
    rtcCommitScene(scene_);
    check(device_, "rtcCommitScene");
  } catch (...) {
    release();
    throw;
  }
  compute_vertex_origins(mesh);
}

void Visibility::compute_vertex_origins(const Mesh& mesh) {
  const size_t nv = mesh.positions.size();
  std::vector<glm::dvec3> mean(nv, glm::dvec3(0.0));
  std::vector<double> spread(nv, 0.0);
  std::vector<uint32_t> count(nv, 0);
  for (size_t t = 0; t < triangles_; ++t) {
    const uint32_t* i = &mesh.indices[3 * t];
    const glm::dvec3 c = (glm::dvec3(mesh.positions[i[0]]) + glm::dvec3(mesh.positions[i[1]]) +
                          glm::dvec3(mesh.positions[i[2]])) /
                         3.0;
    for (int k = 0; k < 3; ++k) {
      mean[i[k]] += c;
      spread[i[k]] += glm::length(c - glm::dvec3(mesh.positions[i[k]]));
      ++count[i[k]];
    }
  }
  vertex_origins_.resize(nv);
  for (size_t v = 0; v < nv; ++v) {
    const glm::dvec3 p(mesh.positions[v]);
    glm::dvec3 n = v < mesh.normals.size() ? glm::dvec3(mesh.normals[v]) : glm::dvec3(0, 1, 0);
    n = glm::length(n) > 0 ? glm::normalize(n) : glm::dvec3(0, 1, 0);
    glm::dvec3 o = p + offset_ * n;
    if (count[v] > 0) {
      // Tangential part of (mean centroid − p); ignored when it is small against the fan's
      // size (a symmetric fan: a grid's interior, a sphere's pole), where it is only rounding.
      glm::dvec3 d = mean[v] / double(count[v]) - p;
      d -= glm::dot(d, n) * n;
      const double len = glm::length(d), size = spread[v] / count[v];
      if (len > 0.05 * size) o += offset_ * (d / len);
    }
    vertex_origins_[v] = o;
  }
}

glm::dvec3 Visibility::vertex_origin(size_t v) const {
  PRT_ASSERT(v < vertex_origins_.size(), "vertex index in range");
  return vertex_origins_[v];
}

Visibility::~Visibility() { release(); }

void Visibility::release() {
  if (scene_) rtcReleaseScene(scene_);
  if (device_) rtcReleaseDevice(device_);
  scene_ = nullptr;
  device_ = nullptr;
}

Visibility::Visibility(Visibility&& o) noexcept
    : device_(std::exchange(o.device_, nullptr)),
      scene_(std::exchange(o.scene_, nullptr)),
      centre_(o.centre_),
      vertex_origins_(std::move(o.vertex_origins_)),
      offset_(o.offset_),
      triangles_(o.triangles_) {}

Visibility& Visibility::operator=(Visibility&& o) noexcept {
  if (this != &o) {
    release();
    device_ = std::exchange(o.device_, nullptr);
    scene_ = std::exchange(o.scene_, nullptr);
    centre_ = o.centre_;
    vertex_origins_ = std::move(o.vertex_origins_);
    offset_ = o.offset_;
    triangles_ = o.triangles_;
  }
  return *this;
}

void Visibility::occlude_embree(EmbreeRay* rays, size_t n) const {
  RTCIntersectContext ctx = incoherent_context();
  for (size_t b = 0; b < n; b += kStreamChunk) {
    const size_t m = std::min(kStreamChunk, n - b);
    rtcOccluded1M(scene_, &ctx, reinterpret_cast<RTCRay*>(rays + b), static_cast<unsigned>(m),
                  sizeof(RTCRay));
  }
  check(device_, "rtcOccluded1M");
}

void Visibility::intersect_embree(EmbreeRayHit* rays, size_t n) const {
  RTCIntersectContext ctx = incoherent_context();
  for (size_t b = 0; b < n; b += kStreamChunk) {
    const size_t m = std::min(kStreamChunk, n - b);
    rtcIntersect1M(scene_, &ctx, reinterpret_cast<RTCRayHit*>(rays + b), static_cast<unsigned>(m),
                   sizeof(RTCRayHit));
  }
  check(device_, "rtcIntersect1M");
}

void Visibility::occluded_stream(const VisRay* rays, size_t n, uint8_t* occluded) const {
  EmbreeRay buf[kStreamChunk];
  for (size_t b = 0; b < n; b += kStreamChunk) {
    const size_t m = std::min(kStreamChunk, n - b);
    for (size_t i = 0; i < m; ++i) fill_ray(buf[i], rays[b + i], centre_);
    occlude_embree(buf, m);
    for (size_t i = 0; i < m; ++i) occluded[b + i] = buf[i].tfar < 0.0f ? 1 : 0;
  }
}

void Visibility::intersect_stream(const VisRay* rays, size_t n, VisHit* hits) const {
  EmbreeRayHit buf[kStreamChunk];
  for (size_t b = 0; b < n; b += kStreamChunk) {
    const size_t m = std::min(kStreamChunk, n - b);
    for (size_t i = 0; i < m; ++i) {
      fill_ray(buf[i].ray, rays[b + i], centre_);
      buf[i].geom_id = buf[i].prim_id = buf[i].inst_id = UINT32_MAX;
    }
    intersect_embree(buf, m);
    for (size_t i = 0; i < m; ++i) {
      VisHit& h = hits[b + i];
      if (buf[i].geom_id == UINT32_MAX) {
        h = VisHit{};
      } else {
        h.triangle = buf[i].prim_id;
        h.u = buf[i].u;
        h.v = buf[i].v;
        h.t = buf[i].ray.tfar;
      }
    }
  }
}

bool Visibility::occluded(const VisRay& ray) const {
  uint8_t o = 0;
  occluded_stream(&ray, 1, &o);
  return o != 0;
}

VisHit Visibility::intersect(const VisRay& ray) const {
  VisHit h;
  intersect_stream(&ray, 1, &h);
  return h;
}

}  // namespace prt
