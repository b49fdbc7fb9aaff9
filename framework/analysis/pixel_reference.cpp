// prtlab/analysis/pixel_reference.cpp — camera rays, brute-force and PRT shading per pixel.
#include "analysis/pixel_reference.h"

#include <cmath>
#include <numbers>

#include <glm/geometric.hpp>
#include <glm/matrix.hpp>

#include "core/error.h"
#include "core/parallel.h"
#include "sh/sh.h"
#include "transfer/brute_force.h"

namespace prt {

CameraRays::CameraRays(const Camera& cam, int width, int height)
    : fwd_(glm::normalize(cam.target - cam.eye)),
      right_(glm::normalize(glm::cross(fwd_, cam.up))),
      up_(glm::cross(right_, fwd_)),
      tan_half_(std::tan(cam.fov_deg * std::numbers::pi / 360.0)),
      aspect_(double(width) / height),
      width_(width),
      height_(height) {}

glm::dvec3 CameraRays::direction(int x, int y) const {
  const double sx = (2.0 * (x + 0.5) / width_ - 1.0) * tan_half_ * aspect_;
  const double sy = (1.0 - 2.0 * (y + 0.5) / height_) * tan_half_;
  return glm::normalize(fwd_ + sx * right_ + sy * up_);
}

Image view_image(const std::vector<PixelSurface>& px, const std::vector<glm::dvec3>& shaded,
                 const EnvMap& env, const Camera& cam, int width, int height, const glm::dmat3& R) {
  PRT_ASSERT(px.size() == static_cast<size_t>(width) * height && shaded.size() == px.size(),
             "view_image: one pixel surface and one shaded value per pixel");
  const glm::dmat3 env_from_world = glm::transpose(R);
  const CameraRays rays(cam, width, height);
  Image img(width, height);
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x) {
      const size_t i = static_cast<size_t>(y) * width + x;
      img.set(x, y,
              glm::vec3(px[i].hit ? shaded[i]
                                  : env.lookup_bilinear(env_from_world * rays.direction(x, y))));
    }
  return img;
}

std::vector<PixelSurface> trace_camera(const Mesh& mesh, const std::vector<double>& albedo,
                                       const Visibility& vis, const Camera& cam, int width,
                                       int height) {
  PRT_ASSERT(albedo.size() == mesh.vertex_count(), "trace_camera: one albedo per vertex");
  std::vector<PixelSurface> px(static_cast<size_t>(width) * height);
  const CameraRays rays(cam, width, height);
  parallel_for(px.size(), 64, [&](size_t b, size_t e, int) {
    for (size_t i = b; i < e; ++i) {
      const int x = static_cast<int>(i % width), y = static_cast<int>(i / width);
      VisRay r{cam.eye, rays.direction(x, y), 1e30};
      const VisHit h = vis.intersect(r);
      if (h.triangle == UINT32_MAX) continue;
      const uint32_t* tri = &mesh.indices[3 * static_cast<size_t>(h.triangle)];
      const double w0 = 1.0 - h.u - h.v, w1 = h.u, w2 = h.v;
      PixelSurface& s = px[i];
      s.hit = true;
      s.triangle = h.triangle, s.u = h.u, s.v = h.v;
      s.position = w0 * glm::dvec3(mesh.positions[tri[0]]) +
                   w1 * glm::dvec3(mesh.positions[tri[1]]) +
                   w2 * glm::dvec3(mesh.positions[tri[2]]);
      glm::dvec3 n = w0 * glm::dvec3(mesh.normals[tri[0]]) + w1 * glm::dvec3(mesh.normals[tri[1]]) +
                     w2 * glm::dvec3(mesh.normals[tri[2]]);
      s.normal = glm::length(n) > 0 ? glm::normalize(n) : glm::dvec3(0, 1, 0);
      s.albedo = w0 * albedo[tri[0]] + w1 * albedo[tri[1]] + w2 * albedo[tri[2]];
    }
  });
  return px;
}

std::vector<glm::dvec3> brute_force_pixels(const std::vector<PixelSurface>& px, const EnvMap& env,
                                           const Visibility& vis) {
  std::vector<ShadingPoint> points;
  std::vector<size_t> pixel_of;  // points[j] is pixel pixel_of[j]
  for (size_t i = 0; i < px.size(); ++i) {
    if (!px[i].hit) continue;
    points.push_back({vis.offset_origin(px[i].position, px[i].normal), px[i].normal, px[i].albedo});
    pixel_of.push_back(i);
  }
  const std::vector<glm::dvec3> radiance = brute_force_radiance(points, env, &vis);
  std::vector<glm::dvec3> out(px.size(), glm::dvec3(0.0));
  for (size_t j = 0; j < points.size(); ++j) out[pixel_of[j]] = radiance[j];
  return out;
}

std::vector<glm::dvec3> prt_pixels(const std::vector<PixelSurface>& px, const Mesh& mesh,
                                   const std::vector<double>& transfer, int coeffs,
                                   const std::vector<double>& light, int order) {
  const size_t K = static_cast<size_t>(sh_count(order));
  PRT_ASSERT(static_cast<int>(K) <= coeffs && light.size() >= K * 3,
             "prt_pixels: order within the data");
  std::vector<glm::dvec3> out(px.size(), glm::dvec3(0.0));
  for (size_t i = 0; i < px.size(); ++i) {
    if (!px[i].hit) continue;
    const uint32_t* tri = &mesh.indices[3 * static_cast<size_t>(px[i].triangle)];
    const double w[3] = {1.0 - px[i].u - px[i].v, px[i].u, px[i].v};
    glm::dvec3 s(0.0);
    for (int c = 0; c < 3; ++c) {
      const double* T = &transfer[static_cast<size_t>(tri[c]) * coeffs];
      for (size_t k = 0; k < K; ++k)
        s += w[c] * T[k] * glm::dvec3(light[k * 3], light[k * 3 + 1], light[k * 3 + 2]);
    }
    out[i] = s;
  }
  return out;
}

double image_error(const std::vector<PixelSurface>& px, const std::vector<glm::dvec3>& test,
                   const std::vector<glm::dvec3>& ref) {
  double num = 0, den = 0;
  for (size_t i = 0; i < px.size(); ++i) {
    if (!px[i].hit) continue;
    const glm::dvec3 d = test[i] - ref[i];
    num += glm::dot(d, d);
    den += glm::dot(ref[i], ref[i]);
  }
  return den > 0 ? std::sqrt(num / den) : std::sqrt(num);
}

}  // namespace prt
