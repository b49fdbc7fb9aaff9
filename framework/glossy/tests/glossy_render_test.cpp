// The glossy shader on lavapipe (framework/glossy/shaders/prt_glossy_shade.glsl + the lesson's
// prt_glossy.glsl, through render/mesh_pass.h's PrtGlossy variant), under the validation layer.
//
// Expected values from outside the GPU: for every pixel, the ray of render/camera.h's formula
// is intersected with the mesh by Embree (visibility.h), and the pixel's expected radiance is
// the hit triangle's barycentric blend of the CPU radiances of its three vertices —
// glossy_radiance (glossy_transfer.h) at glossy vertices, Σ_k T_k L_k at diffuse ones. Ray
// barycentrics are exactly the perspective-correct barycentrics the rasteriser interpolates
// with, so the two agree to float rounding wherever the pixel centre is not on a triangle edge.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <memory>
#include <numbers>
#include <tuple>

#include <glm/geometric.hpp>
#include <gtest/gtest.h>

#include "core/half.h"
#include "envmap/procedural_envmap.h"
#include "glossy/glossy_materials.h"
#include "glossy/glossy_precompute.h"
#include "glossy/glossy_transfer.h"
#include "glossy/tests/matrix_product.h"
#include "half_bound.h"
#include "mesh/procedural_mesh.h"
#include "render/renderer.h"
#include "sampling/sample_set.h"
#include "scene/scene.h"
#include "sh/sh.h"
#include "visibility/visibility.h"

namespace prt {
namespace {

bool reference_shaders_present() {
  return std::ifstream("reference/shaders/prt_glossy.glsl").good();
}

glm::dvec3 pixel_ray(const Camera& cam, int w, int h, int x, int y) {  // render/camera.h
  glm::dvec3 f = glm::normalize(cam.target - cam.eye);
  glm::dvec3 r = glm::normalize(glm::cross(f, cam.up));
  glm::dvec3 u = glm::cross(r, f);
  double t = std::tan(cam.fov_deg * std::numbers::pi / 360.0);
  return glm::normalize(f + (2.0 * (x + 0.5) / w - 1.0) * t * w / h * r -
                        (2.0 * (y + 0.5) / h - 1.0) * t * u);
}

// float32 throughout the GPU path (M, light, SH by float recurrences ≤ 1e-6 at l ≤ 4,
// positions): relative error ~1e-5 of the radiance; 1e-3·max(B) + 2e-4 relative leaves room for
// pixels whose centre lies within rounding of an edge (then the rasteriser may pick the other
// triangle, whose blend differs by the radiance gradient times a rounding-size step).
constexpr double kRelTol = 2e-4;

/// A validating lavapipe renderer with the reference shaders, a black sky, the mesh and PRT.
std::unique_ptr<HeadlessRenderer> make_renderer(const Mesh& mesh, const PrtArrays& prt) {
  RendererOptions o;
  o.validate = true;
  o.shaders = ShaderLibrary("reference/shaders", {});
  auto r = std::make_unique<HeadlessRenderer>(o);
  r->set_envmap(make_procedural_envmap("constant", 4, {{"r", 0}, {"g", 0}, {"b", 0}}));
  r->set_mesh(mesh);
  r->set_prt(prt);
  return r;
}

/// binary16 bits of every entry plus one 0 half when the count is odd (glossy_arrays.h).
std::vector<uint16_t> half_bits(const std::vector<float>& m) {
  std::vector<uint16_t> h;
  for (float x : m) h.push_back(float_to_half(x));
  if (h.size() % 2) h.push_back(0);
  return h;
}

class GlossyRender : public ::testing::TestWithParam<std::tuple<int, bool>> {};

// Order 2 and 4: the light has bands ≤ 2 only, but M couples bands, so L' and the shader's SH
// evaluation reach band 4 too. float16 (docs/glossy.md#float16): the GPU reads the packed
// halves, the CPU the same values widened, so the same tolerance holds — a wrong half index
// (the pair's other half, a per-vertex offset) would be far outside it. The sphere has
// 2 + 48·23 = 1,106 vertices: Vg·K² is odd at order 2 and 4, so the pad half is exercised.
TEST_P(GlossyRender, ShaderMatchesCpuRadianceThroughTheRasteriser) {
  if (!reference_shaders_present()) GTEST_SKIP() << "no reference/shaders (student release)";
  Mesh mesh = make_sphere(1.0, 48, 24);
  const size_t n_sphere = mesh.vertex_count();
  Mesh floor = make_plane(6.0, 8);
  for (auto& p : floor.positions) p.y -= 1.0f;
  mesh.append(floor);
  for (size_t v = n_sphere; v < mesh.vertex_count(); ++v) mesh.vertex_material[v] = 1;
  const int order = std::get<0>(GetParam()), K = sh_count(order);
  const bool f16 = std::get<1>(GetParam());
  const double a[9] = {2.0, 0.3, -0.25, 0.2, 0.1, -0.12, 0.15, 0.08, -0.1};
  std::vector<double> light(K * 3);
  for (int k = 0; k < 9; ++k)
    light[3 * k] = a[k], light[3 * k + 1] = 0.7 * a[k],
              light[3 * k + 2] = (k % 2 ? -0.4 : 0.4) * a[k];
  const GlossyLobe lobe = make_phong_lobe(0.6, 6.0, order);

  std::vector<uint32_t> glossy(n_sphere);
  for (size_t v = 0; v < n_sphere; ++v) glossy[v] = uint32_t(v);
  const SampleSet samples = make_sample_set(order, 256, 3);
  GlossyMatrices gm = compute_glossy_matrices(mesh, glossy, samples, nullptr, false);
  if (f16) gm.data = test::round_to_half(gm.data);  // what a float16 file holds
  PrtArrays prt;  // diffuse transfer: some fixed, distinct values per floor vertex
  prt.coeffs = K;
  prt.vertices = mesh.vertex_count();
  prt.light = light;
  prt.transfer.assign(mesh.vertex_count() * K, 0.0f);
  for (size_t v = n_sphere; v < mesh.vertex_count(); ++v)
    for (int k = 0; k < K; ++k)
      prt.transfer[v * K + k] = float(0.05 * ((v + 3 * k) % 7) - 0.1 * (k == 0) + 0.2 * (k == 0));
  std::vector<int32_t> rows(mesh.vertex_count(), -1);
  for (size_t v = 0; v < n_sphere; ++v) rows[v] = int32_t(v);
  std::vector<float> factors;
  for (size_t v = 0; v < n_sphere; ++v)
    for (int l = 0; l <= order; ++l) factors.push_back(float(lobe.factors[l]));

  FrameSettings f;
  f.camera.eye = {0.4, 0.9, 3.2};
  f.camera.target = {0, -0.2, 0};
  f.width = f.height = 96;
  const std::unique_ptr<HeadlessRenderer> rp = make_renderer(mesh, prt);
  HeadlessRenderer& r = *rp;
  if (f16)
    r.set_glossy_f16(half_bits(gm.data), rows, factors, order + 1, "test");
  else
    r.set_glossy(gm.data, rows, factors, order + 1, "test");
  const Image img = r.render(f);

  // CPU radiance per vertex, in the GPU's float inputs.
  std::vector<glm::dvec3> b(mesh.vertex_count());
  std::vector<float> lf(light.begin(), light.end());
  for (size_t v = 0; v < mesh.vertex_count(); ++v) {
    const glm::dvec3 n = glm::normalize(glm::dvec3(mesh.normals[v]));
    if (v < n_sphere) {
      const glm::dvec3 view = glm::normalize(f.camera.eye - glm::dvec3(mesh.positions[v]));
      b[v] = glossy_radiance(lobe, test::matrix_product(), &gm.data[v * K * K], K, order,
                             light.data(), n, view);
    } else {
      for (int k = 0; k < K; ++k)
        b[v] +=
            double(prt.transfer[v * K + k]) * glm::dvec3(lf[3 * k], lf[3 * k + 1], lf[3 * k + 2]);
    }
  }
  const Visibility vis(mesh);
  double bmax = 0;
  for (const auto& x : b) bmax = std::max(bmax, std::max(x.x, std::max(x.y, x.z)));
  int glossy_px = 0, diffuse_px = 0, bad = 0;
  for (int y = 0; y < f.height; ++y)
    for (int x = 0; x < f.width; ++x) {
      const VisHit hit =
          vis.intersect({f.camera.eye, pixel_ray(f.camera, f.width, f.height, x, y), 1e30});
      if (hit.triangle == UINT32_MAX) continue;
      const uint32_t* t = &mesh.indices[3 * hit.triangle];
      const glm::dvec3 want =
          (1.0 - hit.u - hit.v) * b[t[0]] + double(hit.u) * b[t[1]] + double(hit.v) * b[t[2]];
      const glm::dvec3 got(img.at(x, y));
      const bool on_sphere = t[0] < n_sphere;
      (on_sphere ? glossy_px : diffuse_px)++;
      for (int c = 0; c < 3; ++c)
        if (std::fabs(got[c] - want[c]) > 1e-3 * bmax + kRelTol * std::fabs(want[c])) {
          if (++bad <= 5)
            ADD_FAILURE() << "pixel " << x << "," << y << (on_sphere ? " (glossy)" : " (diffuse)")
                          << " channel " << c << ": got " << got[c] << ", want " << want[c];
        }
    }
  EXPECT_GT(glossy_px, 1500);
  EXPECT_GT(diffuse_px, 500);
  EXPECT_EQ(bad, 0);
}

INSTANTIATE_TEST_SUITE_P(Orders, GlossyRender,
                         ::testing::Combine(::testing::Values(2, 4), ::testing::Bool()));

TEST(GlossyRenderF16, GlossySceneImageAgreesWithFloat32) {
  // assignments/scenes/glossy.json (ball 1,986 vertices, floor 4,225), its camera and lobe, at
  // order 4 with 64 samples, an SH light with every coefficient of bands ≤ 4 non-zero, a black
  // background; rendered with float32 and with float16 matrices. Same geometry, same raster:
  // each pixel blends the same three vertices with the same weights, so |Δpixel| ≤ max over
  // vertices of half_rounding_bound (half_bound.h) plus the GPU's float32 rounding of the two
  // sums, ~K·2⁻²⁴ of Σ|terms| ≈ K·2⁻¹³·bound (Σ|terms| = bound/2⁻¹¹): 0.3% of the bound at K =
  // 25, allowed as 1% + 1e-7 absolute.
  if (!reference_shaders_present()) GTEST_SKIP() << "no reference/shaders (student release)";
  const Scene scene = load_scene("assignments/scenes/glossy.json");
  const Mesh mesh = build_scene_mesh(scene);
  const int order = 4, K = sh_count(order);
  const std::vector<uint32_t> verts = glossy_vertices(mesh, glossy_material_mask(scene));
  const GlossyMatrices gm =
      compute_glossy_matrices(mesh, verts, make_sample_set(order, 64, 1), nullptr, false);
  const GlossyLobe lobe = scene_lobes(scene, order)[mesh.vertex_material[verts[0]]];
  std::vector<double> light(static_cast<size_t>(K) * 3);
  for (int k = 0; k < K; ++k)
    for (int c = 0; c < 3; ++c)
      light[3 * k + c] = (k == 0 ? 1.5 : 0.4 * std::cos(1.7 * k + c) / (1 + k));
  PrtArrays prt;
  prt.coeffs = K;
  prt.vertices = mesh.vertex_count();
  prt.light = light;
  prt.transfer.assign(mesh.vertex_count() * K, 0.0f);
  for (size_t v = verts.size(); v < mesh.vertex_count(); ++v) prt.transfer[v * K] = 0.3f;
  std::vector<int32_t> rows(mesh.vertex_count(), -1);
  std::vector<float> factors;
  double bound = 0;
  for (size_t g = 0; g < verts.size(); ++g) {
    rows[verts[g]] = int32_t(g);
    for (int l = 0; l <= order; ++l) factors.push_back(float(lobe.factors[l]));
    const glm::dvec3 n = glm::normalize(glm::dvec3(mesh.normals[verts[g]]));
    const glm::dvec3 view = glm::normalize(scene.camera.eye - glm::dvec3(mesh.positions[verts[g]]));
    const glm::dvec3 e =
        test::half_rounding_bound(lobe, &gm.data[g * K * K], K, order, light.data(), n, view);
    bound = std::max(bound, std::max(e.x, std::max(e.y, e.z)));
  }
  FrameSettings f;
  f.camera = scene.camera;
  f.width = f.height = 128;
  const std::unique_ptr<HeadlessRenderer> rp = make_renderer(mesh, prt);
  HeadlessRenderer& r = *rp;
  r.set_glossy(gm.data, rows, factors, order + 1, "f32");
  const Image img32 = r.render(f);
  r.set_glossy_f16(half_bits(gm.data), rows, factors, order + 1, "f16");
  const Image img16 = r.render(f);
  const double tol = 1.01 * bound + 1e-7;
  double max_diff = 0, max_px = 0;
  int differ = 0;
  for (int y = 0; y < f.height; ++y)
    for (int x = 0; x < f.width; ++x)
      for (int c = 0; c < 3; ++c) {
        const double a = img32.at(x, y)[c], b = img16.at(x, y)[c];
        max_diff = std::max(max_diff, std::fabs(a - b));
        max_px = std::max(max_px, std::fabs(a));
        differ += a != b;
      }
  EXPECT_LE(max_diff, tol);
  EXPECT_GT(differ, 100);  // the float16 buffer is really what the shader read
  std::printf(
      "glossy.json image, order %d: max |f16 - f32| = %.3g (tolerance %.3g), max pixel %.3g, "
      "%d channel values differ\n",
      order, max_diff, tol, max_px, differ);
}

}  // namespace
}  // namespace prt
