// The hybrid (docs/hybrid.md) on the CPU, with the reference lesson's transfer: the checks of
// issue 14 that need no GPU.
//   * A ball on a floor under one synthetic sun (a 5° disc on a constant sky): the hybrid image
//     (PRT of the residual at order 2 + the extracted light with exact shadow rays) against the
//     per-pixel brute force over every texel with visibility (pixel_reference.h) — within 2%
//     relative RMS, and at least 2.5x closer than PRT alone at order 2.
//   * A convex object: the hybrid with shadowed transfer and shadow rays equals the hybrid with
//     unshadowed transfer and no rays.
#include <cmath>
#include <numbers>
#include <vector>

#include <glm/geometric.hpp>
#include <gtest/gtest.h>

#include "analysis/hybrid_reference.h"
#include "analysis/pixel_reference.h"
#include "envmap/procedural_envmap.h"
#include "lights/light_extraction.h"
#include "mesh/procedural_mesh.h"
#include "test_helpers.h"
#include "transfer/light.h"

namespace prt {
namespace {

const glm::dvec3 kSunDir = glm::normalize(glm::dvec3(0.45, 0.75, 0.5));

/// Constant sky (0.5, 0.6, 0.8) with a 5° disc of radiance 1000 about kSunDir (3/4 of the
/// energy), a 24² cubemap supersampled 4x (the disc's edge texels are partial).
EnvMap sun_sky() {
  auto fn = [](const glm::dvec3& d) {
    const double a = std::atan2(glm::length(glm::cross(d, kSunDir)), glm::dot(d, kSunDir));
    return a < 5 * std::numbers::pi / 180 ? glm::dvec3(1000) : glm::dvec3(0.5, 0.6, 0.8);
  };
  return bake_envmap(fn, EnvLayout::Cubemap, 24, 4, "test:sun-sky");
}

Camera camera() {
  Camera c;
  c.eye = {0, 3.2, 6};
  c.target = {0, 0.5, 0};
  c.fov_deg = 40;
  return c;
}

TEST(Hybrid, SyntheticSunMatchesBruteForceAtOrder2) {
  const Mesh mesh = make_sphere_on_plane(1.0, 6.0, 48, 32, 16);
  const std::vector<double> albedo(mesh.vertex_count(), 0.7);
  const EnvMap env = sun_sky();
  Visibility vis(mesh);
  const std::vector<PixelSurface> px = trace_camera(mesh, albedo, vis, camera(), 64, 48);
  const std::vector<glm::dvec3> truth = brute_force_pixels(px, env, vis);

  const LightExtraction x = extract_lights(lesson(), env);
  ASSERT_EQ(x.lights.size(), 1u) << x.note;
  EXPECT_GT(x.lights[0].energy_fraction, 0.6);
  const SampleSet samples = make_sample_set(2, 1024, 1);
  TransferSolver solver(mesh, albedo, samples, &vis);
  const std::vector<double> T = solver.shadowed(lesson(), false);
  const std::vector<double> full = compute_light(lesson(), env, 2);
  const std::vector<double> residual = compute_light(lesson(), x.residual, 2);

  const double prt_alone = image_error(px, prt_pixels(px, mesh, T, 9, full, 2), truth);
  const double hybrid = image_error(
      px, hybrid_pixels(px, mesh, albedo, T, 9, residual, 2, x.lights, &vis, 16), truth);
  const double hybrid_delta =
      image_error(px, hybrid_pixels(px, mesh, albedo, T, 9, residual, 2, x.lights, &vis, 1), truth);
  RecordProperty("prt_alone", std::to_string(prt_alone));
  RecordProperty("hybrid", std::to_string(hybrid));
  std::printf("relative RMS vs brute force: PRT alone %.4f, hybrid %.4f (delta light %.4f)\n",
              prt_alone, hybrid, hybrid_delta);
  EXPECT_LT(hybrid, 0.02);  // issue 14's check (measured 0.008)
  // A delta light misses the 5° sun's penumbra (measured 0.036): the light's size matters,
  // which is why the renderer's PCF kernel follows the light's solid angle.
  EXPECT_GT(hybrid_delta, 2 * hybrid);
  EXPECT_LT(hybrid_delta, 0.05);
  EXPECT_GT(prt_alone, 2.5 * hybrid);  // its target for the real scene, here on the synthetic one
}

TEST(Hybrid, ConvexObjectShadowedEqualsUnshadowed) {
  const Mesh mesh = make_sphere(1.0, 48, 24);
  const std::vector<double> albedo(mesh.vertex_count(), 0.7);
  const EnvMap env = sun_sky();
  Visibility vis(mesh);
  Camera cam = camera();
  cam.target = {0, 0, 0};
  const std::vector<PixelSurface> px = trace_camera(mesh, albedo, vis, cam, 48, 48);
  const LightExtraction x = extract_lights(lesson(), env);
  ASSERT_EQ(x.lights.size(), 1u);
  const std::vector<double> R = compute_light(lesson(), x.residual, 2);
  const SampleSet samples = make_sample_set(2, 1024, 1);
  TransferSolver solver(mesh, albedo, samples, &vis);
  const auto shadowed = hybrid_pixels(px, mesh, albedo, solver.shadowed(lesson(), false), 9, R, 2,
                                      x.lights, &vis, 16);
  const auto unshadowed =
      hybrid_pixels(px, mesh, albedo, solver.unshadowed(lesson()), 9, R, 2, x.lights, nullptr);
  // Nothing occludes a convex object but its own facets at grazing angles (a ray leaving a
  // point just above its interpolated normal's horizon can clip a neighbouring facet): measured
  // 1.8e-3 relative RMS here. 5e-3 leaves room; the same comparison with a floor under the
  // ball (the control below) differs by far more.
  EXPECT_LT(image_error(px, shadowed, unshadowed), 5e-3);

  const Mesh both = make_sphere_on_plane(1.0, 6.0, 32, 48, 24);
  const std::vector<double> a2(both.vertex_count(), 0.7);
  Visibility vis2(both);
  const std::vector<PixelSurface> px2 = trace_camera(both, a2, vis2, camera(), 48, 36);
  TransferSolver s2(both, a2, samples, &vis2);
  const double control = image_error(
      px2, hybrid_pixels(px2, both, a2, s2.shadowed(lesson(), false), 9, R, 2, x.lights, &vis2, 16),
      hybrid_pixels(px2, both, a2, s2.unshadowed(lesson()), 9, R, 2, x.lights, nullptr));
  std::printf("convex 'shadowed vs unshadowed' control with a floor: %.4f\n", control);
  EXPECT_GT(control, 0.05);
}

}  // namespace
}  // namespace prt
