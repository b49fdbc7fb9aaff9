// prtlab/analysis/pixel_reference.h — per-pixel ground truth for a camera view, and the same
// view shaded by PRT on the CPU, so the report can compare final images.
//
// Camera rays (scene.h Camera: eye, target, up, vertical fov; pixel centres, row 0 at the top)
// find the first surface point with Embree (Visibility::intersect). At that point x, with the
// barycentrically interpolated normal n and albedo ρ:
//   brute force  B(x) = (ρ/π) Σ_texels L(ω_t) · V(x, ω_t) · max(0, n·ω_t) · ΔΩ_t
//                ("every texel per point" of the lecture; V by a shadow ray from x + δ·n)
//   PRT          B(x) = Σ_{k<K'} T_k(x) L_k, T interpolated from the hit triangle's vertices
//                (the renderer's Gouraud interpolation of per-vertex radiance is the same sum,
//                since the dot product is linear in T).
// Background pixels (no hit) are flagged and left 0; errors are taken over hit pixels only.
#pragma once

#include <cstdint>
#include <vector>

#include <glm/mat3x3.hpp>
#include <glm/vec3.hpp>

#include "envmap/envmap.h"
#include "image/image.h"
#include "mesh/mesh.h"
#include "scene/scene.h"
#include "visibility/visibility.h"

namespace prt {

struct PixelSurface {
  bool hit = false;
  glm::dvec3 position{0.0}, normal{0, 1, 0};
  double albedo = 0;
  uint32_t triangle = 0;
  float u = 0, v = 0;
};

/// The camera rays of a width × height view (row 0 at the top): the camera's basis and the
/// image plane's extent computed once, then one direction per pixel — what trace_camera traces
/// and view_image looks the background up along.
class CameraRays {
 public:
  CameraRays(const Camera& cam, int width, int height);
  /// The unit direction through the centre of pixel (x, y).
  glm::dvec3 direction(int x, int y) const;

 private:
  glm::dvec3 fwd_, right_, up_;
  double tan_half_ = 1, aspect_ = 1;
  int width_ = 1, height_ = 1;
};

/// A picture of the view: shaded[i] at hit pixels, elsewhere the environment along the view ray
/// turned by R, L(Rᵀd) (the background the renderer draws under light rotation R).
Image view_image(const std::vector<PixelSurface>& px, const std::vector<glm::dvec3>& shaded,
                 const EnvMap& env, const Camera& cam, int width, int height,
                 const glm::dmat3& R = glm::dmat3(1.0));

/// width × height pixel surfaces (row-major, row 0 at the top). albedo: per vertex.
std::vector<PixelSurface> trace_camera(const Mesh& mesh, const std::vector<double>& albedo,
                                       const Visibility& vis, const Camera& cam, int width,
                                       int height);

/// Brute-force radiance per pixel (RGB, row-major): transfer/brute_force.h's sum at each hit
/// pixel (rays from Visibility::offset_origin), 0 where nothing was hit; parallel over pixels.
std::vector<glm::dvec3> brute_force_pixels(const std::vector<PixelSurface>& px, const EnvMap& env,
                                           const Visibility& vis);

/// PRT radiance per pixel from per-vertex transfer T (V × coeffs, row-major) and light L
/// (coeffs_light × 3), using the first sh_count(order) coefficients of both.
std::vector<glm::dvec3> prt_pixels(const std::vector<PixelSurface>& px, const Mesh& mesh,
                                   const std::vector<double>& transfer, int coeffs,
                                   const std::vector<double>& light, int order);

/// Relative RMS of RGB over hit pixels: ‖a − b‖ / ‖b‖.
double image_error(const std::vector<PixelSurface>& px, const std::vector<glm::dvec3>& test,
                   const std::vector<glm::dvec3>& ref);

}  // namespace prt
