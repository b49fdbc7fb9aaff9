// prtlab/analysis/hybrid_reference.cpp — the hybrid's shading per pixel (hybrid_reference.h).
#include "analysis/hybrid_reference.h"

#include <cmath>
#include <numbers>

#include <glm/geometric.hpp>

#include "core/error.h"
#include "core/parallel.h"

namespace prt {
namespace {

constexpr double kGoldenAngle = 2.39996322972865332;  // π(3 − √5): a spiral with no rings

/// Unit directions over a cap of angular radius r about w: s-th point at polar angle
/// r·√((s+½)/n) (equal areas in the small-angle limit) and azimuth s·golden angle.
std::vector<glm::dvec3> disc_directions(const glm::dvec3& w, double r, int n) {
  if (n <= 1 || r <= 0) return {w};
  const glm::dvec3 a = std::abs(w.x) < 0.9 ? glm::dvec3(1, 0, 0) : glm::dvec3(0, 1, 0);
  const glm::dvec3 t = glm::normalize(glm::cross(a, w)), b = glm::cross(w, t);
  std::vector<glm::dvec3> d;
  for (int s = 0; s < n; ++s) {
    const double th = r * std::sqrt((s + 0.5) / n), ph = s * kGoldenAngle;
    d.push_back(
        glm::normalize(std::cos(th) * w + std::sin(th) * (std::cos(ph) * t + std::sin(ph) * b)));
  }
  return d;
}

}  // namespace

const char* to_string(HybridMode m) {
  switch (m) {
    case HybridMode::PrtOnly:
      return "prt";
    case HybridMode::Hybrid:
      return "hybrid";
    case HybridMode::LightsOnly:
      return "lights";
  }
  return "?";
}

bool parse_hybrid_mode(const std::string& name, HybridMode* out) {
  for (HybridMode m : {HybridMode::PrtOnly, HybridMode::Hybrid, HybridMode::LightsOnly})
    if (name == to_string(m)) return *out = m, true;
  return false;
}

std::vector<double> light_visibility(const std::vector<PixelSurface>& px,
                                     const std::vector<ExtractedLight>& lights,
                                     const Visibility* vis, int rays_per_light) {
  PRT_ASSERT(rays_per_light >= 1, "at least one ray per light");
  const size_t nl = lights.size();
  std::vector<double> v(px.size() * nl, 1.0);
  if (!vis || nl == 0) return v;
  std::vector<std::vector<glm::dvec3>> dirs;
  for (const auto& l : lights)
    dirs.push_back(disc_directions(l.direction, l.angular_radius, rays_per_light));
  parallel_for(px.size(), 32, [&](size_t b, size_t e, int) {
    std::vector<VisRay> rays;
    std::vector<uint8_t> occluded;
    for (size_t i = b; i < e; ++i) {
      if (!px[i].hit) continue;
      const glm::dvec3 o = vis->offset_origin(px[i].position, px[i].normal);
      for (size_t j = 0; j < nl; ++j) {
        rays.clear();
        for (const glm::dvec3& d : dirs[j]) rays.push_back({o, d, 1e30});
        occluded.assign(rays.size(), 0);
        vis->occluded_stream(rays.data(), rays.size(), occluded.data());
        size_t open = 0;
        for (uint8_t x : occluded) open += x == 0;
        v[i * nl + j] = static_cast<double>(open) / static_cast<double>(rays.size());
      }
    }
  });
  return v;
}

std::vector<glm::dvec3> light_pixels(const std::vector<PixelSurface>& px, const Mesh& mesh,
                                     const std::vector<double>& albedo,
                                     const std::vector<ExtractedLight>& lights,
                                     const std::vector<double>& visibility) {
  const size_t nl = lights.size();
  PRT_ASSERT(visibility.empty() || visibility.size() == px.size() * nl,
             "one visibility per pixel and light");
  PRT_ASSERT(albedo.size() == mesh.vertex_count(), "one albedo per vertex");
  std::vector<glm::dvec3> out(px.size(), glm::dvec3(0.0));
  std::vector<double> v(nl, 1.0);
  for (size_t i = 0; i < px.size(); ++i) {
    if (!px[i].hit) continue;
    if (!visibility.empty())
      v.assign(visibility.begin() + i * nl, visibility.begin() + (i + 1) * nl);
    // Σ_j E_j V_j (Σ_k w_k ρ_k max(0, n_k·ω_j)) / π = Σ_k w_k shade_lights(n_k, ρ_k, V).
    const uint32_t* tri = &mesh.indices[3 * static_cast<size_t>(px[i].triangle)];
    const double w[3] = {1.0 - px[i].u - px[i].v, px[i].u, px[i].v};
    for (int k = 0; k < 3; ++k) {
      const glm::dvec3 n = glm::normalize(glm::dvec3(mesh.normals[tri[k]]));
      out[i] += w[k] * shade_lights(lights, n, albedo[tri[k]], v);
    }
  }
  return out;
}

std::vector<glm::dvec3> hybrid_pixels(const std::vector<PixelSurface>& px, const Mesh& mesh,
                                      const std::vector<double>& albedo,
                                      const std::vector<double>& transfer, int coeffs,
                                      const std::vector<double>& residual_light, int order,
                                      const std::vector<ExtractedLight>& lights,
                                      const Visibility* vis, int rays_per_light) {
  std::vector<glm::dvec3> b = prt_pixels(px, mesh, transfer, coeffs, residual_light, order);
  const std::vector<glm::dvec3> l =
      light_pixels(px, mesh, albedo, lights, light_visibility(px, lights, vis, rays_per_light));
  for (size_t i = 0; i < b.size(); ++i) b[i] += l[i];
  return b;
}

}  // namespace prt
