// The hybrid on the GPU (render/shadow_pass.h, Shading::Hybrid / Lights) against the CPU's
// hybrid_reference.h on the same shading, under the validation layer (any message throws).
//
// Scene: a ball on a floor under one synthetic sun — a 5° disc of radiance 1000 on a constant sky
// (0.5, 0.6, 0.8), a 24² cubemap, as reference/prt/tests/hybrid_test.cpp — split by
// extract_lights, with a stand-in for the lesson's Part 7 (sun_sky_lesson), into one light and
// the residual. The transfer is any per-vertex T (here the
// unshadowed zonal form (ρ/π) A_l Y_lm(n)): both sides are given the same T and the residual's SH
// (projected here by a texel sum), so what differs is only the lights' visibility: PCF over a
// shadow map on the GPU, 16 shadow rays over the light's disc on the CPU.
//
// Tolerances (why a shadow map may be compared with ray-traced visibility at all):
//   away from shadow edges — pixels whose CPU visibility is exactly 0 or 1 in a 5×5
//   neighbourhood — both sides compute the same sum: V agrees exactly, the Gouraud PRT equals
//   the barycentric prt_pixels (linear in T), and the lights' ρ max(0, n·ω_j) is the same
//   interpolation of the same vertex terms; left are float32 and the polygonal surface, as in
//   render_test.cpp's kSphereTol (2e-3 absolute on radiances ~0.2–1), here taken relative:
//   2e-3 · max(1, |B|).
//   over the whole image the penumbrae differ (16 rays quantise V to 1/16; PCF's kernel is the
//   PCSS estimate tan θ (d_r − d_b), with bias): relative RMS ≤ 2%, issue 14's bound for the
//   hybrid against the truth, which a shadow map must meet to be worth having. The lights' part
//   alone gets ≤ 5% (it is the whole of the difference, on a ~3× smaller norm).
#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <fstream>
#include <numbers>

#include <glm/geometric.hpp>
#include <gtest/gtest.h>

#include "analysis/hybrid_reference.h"
#include "analysis/pixel_reference.h"
#include "envmap/procedural_envmap.h"
#include "lights/light_extraction.h"
#include "mesh/procedural_mesh.h"
#include "render/renderer.h"
#include "render/shadow_pass.h"
#include "sh/sh.h"
#include "sh/sh_irradiance.h"
#include "sh/sh_rotation.h"
#include "visibility/visibility.h"

namespace prt {
namespace {

const char* kReferenceShaders = "reference/shaders";
const glm::dvec3 kSunDir = glm::normalize(glm::dvec3(0.45, 0.75, 0.5));
constexpr double kAlbedo = 0.7;
constexpr int kOrder = 2, kCoeffs = 9;

bool reference_shaders_present() {
  return std::ifstream(std::string(kReferenceShaders) + "/prt_diffuse.glsl").good();
}

/// The disc's radiance keeps its power that of the 5° disc of radiance 1000 (∝ 1/r²).
EnvMap sun_sky(double radius_deg, int res) {
  const double radiance = 1000 * (5 / radius_deg) * (5 / radius_deg);
  auto fn = [=](const glm::dvec3& d) {
    const double a = std::atan2(glm::length(glm::cross(d, kSunDir)), glm::dot(d, kSunDir));
    return a < radius_deg * std::numbers::pi / 180 ? glm::dvec3(radiance)
                                                   : glm::dvec3(0.5, 0.6, 0.8);
  };
  return bake_envmap(fn, EnvLayout::Cubemap, res, 4, "test:sun-sky");
}

/// Part 7 for sun_sky only, by construction (a stand-in for a lesson: this framework test has
/// none): the texels brighter than the sky are the sun, cut back to the sky; direction kSunDir,
/// angular radius the disc's.
Lesson sun_sky_lesson(double radius_deg) {
  Lesson l;
  l.name = "sun-sky";
  l.extract_light = [radius_deg](const EnvMap& env, const LightSearch& s, float* res,
                                 FoundLight* f) {
    const glm::vec3 sky(0.5f, 0.6f, 0.8f);
    for (size_t i = 0, n = env.texel_count(); i < n; ++i) {
      if (s.skip[i]) continue;
      const EnvTexel x = env.texel(i);
      if (x.radiance.x <= 1.0) continue;
      f->peak = i;
      f->power += (x.radiance - glm::dvec3(sky)) * x.solid_angle;
      for (int c = 0; c < 3; ++c) res[3 * i + c] = sky[c];
    }
    if (f->peak == FoundLight::kNoTexel) {
      f->peak = 0;  // the sky: the framework's peak test stops there
      return;
    }
    f->cone_radius = std::min(s.max_radius, 1.5 * radius_deg * std::numbers::pi / 180);
    f->direction = kSunDir;
    f->angular_radius = radius_deg * std::numbers::pi / 180;
  };
  return l;
}

/// L_k = Σ_texels L(ω) Y_k(ω) ΔΩ, [K, 3].
std::vector<double> project(const EnvMap& env) {
  std::vector<double> l(kCoeffs * 3, 0.0);
  double y[kCoeffs];
  for (size_t i = 0, n = env.texel_count(); i < n; ++i) {
    const EnvTexel x = env.texel(i);
    eval_sh(kOrder, x.dir, y);
    const glm::dvec3 weighted = x.radiance * x.solid_angle;  // L ΔΩ
    for (int k = 0; k < kCoeffs; ++k)
      for (int c = 0; c < 3; ++c) l[3 * k + c] += weighted[c] * y[k];
  }
  return l;
}

struct SunScene {
  Mesh mesh = make_sphere_on_plane(1.0, 6.0, 48, 32, 16);
  std::vector<double> albedo = std::vector<double>(mesh.vertex_count(), kAlbedo);
  std::vector<double> transfer;  // [V, 9] double for the CPU
  PrtArrays prt;
  LightExtraction split;
  std::vector<double> residual;
  Camera camera;
  int width = 128, height = 96;

  explicit SunScene(double radius_deg = 5, int res = 24) {
    const EnvMap full = sun_sky(radius_deg, res);
    split = extract_lights(sun_sky_lesson(radius_deg), full);
    residual = project(split.residual);
    prt.light = project(full);
    prt.coeffs = kCoeffs;
    prt.vertices = mesh.vertex_count();
    prt.transfer_file = "zonal transfer";
    prt.light_file = "sun sky";
    transfer.resize(prt.vertices * kCoeffs);
    double y[kCoeffs];
    for (size_t v = 0; v < prt.vertices; ++v) {
      eval_sh(kOrder, glm::dvec3(mesh.normals[v]), y);
      for (int l = 0; l <= kOrder; ++l)
        for (int m = -l; m <= l; ++m)
          transfer[v * kCoeffs + sh_index(l, m)] =
              kAlbedo / std::numbers::pi * clamped_cosine_factor(l) * y[sh_index(l, m)];
    }
    prt.transfer.assign(transfer.begin(), transfer.end());
    camera.eye = {0, 3.2, 6};
    camera.target = {0, 0.5, 0};
    camera.fov_deg = 40;
  }
  void load_into(HeadlessRenderer& r) const {
    r.set_envmap(make_procedural_envmap("constant", 4, {{"r", 0}, {"g", 0}, {"b", 0}}));
    r.set_mesh(mesh);
    r.set_prt(prt);
    r.set_lights(split.lights, residual, albedo, "test lights");
  }
  FrameSettings frame(Shading s) const {
    FrameSettings f;
    f.camera = camera;
    f.width = width;
    f.height = height;
    f.shading = s;
    return f;
  }
};

RendererOptions options() {
  RendererOptions o;
  o.validate = true;
  o.shaders = ShaderLibrary(kReferenceShaders, {});
  return o;
}

struct Comparison {
  double rel_rms = 0;  ///< over hit pixels
  int away = 0;        ///< pixels compared away from shadow edges
  int away_bad = 0;    ///< of those, beyond 2e-3 · max(1, |B|)
  double away_worst = 0;
};

/// The pixels on a triangle that light direction l is above the horizon of at one vertex and
/// below it at another (the terminator): both sides shade the cosine interpolated from the
/// vertices (analysis/hybrid_reference.h), so it is positive there also where the surface
/// faces away, and then the shadow map must shadow the surface with its own depth at grazing
/// incidence, which its biases (shadow_pass.h) do not promise: measured 3.2e-3 of leak at one
/// such pixel of the turned sun. Kept out of the pixels compared "away from edges".
std::vector<uint8_t> terminator(const std::vector<PixelSurface>& px, const Mesh& mesh,
                                const glm::dvec3& l) {
  std::vector<uint8_t> t(px.size(), 0);
  for (size_t i = 0; i < px.size(); ++i) {
    if (!px[i].hit) continue;
    int above = 0;
    for (int k = 0; k < 3; ++k)
      above += glm::dot(glm::dvec3(mesh.normals[mesh.indices[3 * px[i].triangle + k]]), l) > 0;
    t[i] = above == 1 || above == 2;
  }
  return t;
}

/// GPU image vs CPU pixels; `v`: the CPU's visibility per pixel (one light); `skip`: pixels
/// (and their neighbours) left out of the comparison away from edges.
Comparison compare(const Image& img, const std::vector<PixelSurface>& px,
                   const std::vector<glm::dvec3>& cpu, const std::vector<double>& v, int w, int h,
                   const std::vector<uint8_t>& skip = {}) {
  Comparison c;
  std::vector<glm::dvec3> gpu(px.size());
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) gpu[y * w + x] = glm::dvec3(img.at(x, y));
  c.rel_rms = image_error(px, gpu, cpu);
  for (int y = 2; y < h - 2; ++y)
    for (int x = 2; x < w - 2; ++x) {
      bool edge = false;
      for (int dy = -2; dy <= 2 && !edge; ++dy)
        for (int dx = -2; dx <= 2 && !edge; ++dx) {
          const size_t j = (y + dy) * w + (x + dx);
          edge = !px[j].hit || (v[j] != 0.0 && v[j] != 1.0) || v[j] != v[y * w + x] ||
                 (!skip.empty() && skip[j]);
        }
      if (edge) continue;
      const size_t i = y * w + x;
      ++c.away;
      const double d = glm::length(gpu[i] - cpu[i]) / std::max(1.0, glm::length(cpu[i]));
      c.away_worst = std::max(c.away_worst, d);
      if (d > 2e-3) ++c.away_bad;
    }
  return c;
}

TEST(RenderHybrid, MatchesTheCpuHybridOnASyntheticSun) {
  if (!reference_shaders_present()) GTEST_SKIP() << "no reference/shaders (student release)";
  SunScene s;
  ASSERT_EQ(s.split.lights.size(), 1u) << s.split.note;
  HeadlessRenderer r(options());
  s.load_into(r);
  const Image hybrid = r.render(s.frame(Shading::Hybrid));
  const Image lights = r.render(s.frame(Shading::Lights));

  Visibility vis(s.mesh);
  const auto px = trace_camera(s.mesh, s.albedo, vis, s.camera, s.width, s.height);
  const std::vector<double> v = light_visibility(px, s.split.lights, &vis, 16);
  const auto cpu_lights = light_pixels(px, s.mesh, s.albedo, s.split.lights, v);
  const auto cpu_hybrid = hybrid_pixels(px, s.mesh, s.albedo, s.transfer, kCoeffs, s.residual,
                                        kOrder, s.split.lights, &vis, 16);
  const Comparison h = compare(hybrid, px, cpu_hybrid, v, s.width, s.height);
  const Comparison l = compare(lights, px, cpu_lights, v, s.width, s.height);
  std::printf(
      "GPU vs CPU hybrid: relative RMS %.4f (lights alone %.4f); away from edges %d px, "
      "worst %.2e\n",
      h.rel_rms, l.rel_rms, h.away, h.away_worst);
  EXPECT_GT(h.away, 3000);
  EXPECT_EQ(h.away_bad, 0) << "worst " << h.away_worst;
  EXPECT_EQ(l.away_bad, 0) << "worst " << l.away_worst;
  EXPECT_LT(h.rel_rms, 0.02);
  EXPECT_LT(l.rel_rms, 0.05);
  // The shadow is there at all: some lit floor pixels are shadowed on both sides.
  int shadowed = 0;
  for (size_t i = 0; i < px.size(); ++i)
    shadowed += px[i].hit && v[i] == 0.0 && glm::dot(px[i].normal, kSunDir) > 0.5;
  EXPECT_GT(shadowed, 100);  // measured 191
}

TEST(RenderHybrid, LightsTurnWithTheEnvironment) {
  if (!reference_shaders_present()) GTEST_SKIP() << "no reference/shaders (student release)";
  SunScene s;
  HeadlessRenderer r(options());
  s.load_into(r);
  FrameSettings f = s.frame(Shading::Lights);
  f.light_rotation = rotation_from_euler_xyz_deg({0, 70, 0});
  const Image img = r.render(f);
  Visibility vis(s.mesh);
  const auto px = trace_camera(s.mesh, s.albedo, vis, s.camera, s.width, s.height);
  const auto turned = rotate_lights(s.split.lights, f.light_rotation);
  const std::vector<double> v = light_visibility(px, turned, &vis, 16);
  const Comparison c = compare(img, px, light_pixels(px, s.mesh, s.albedo, turned, v), v, s.width,
                               s.height, terminator(px, s.mesh, turned[0].direction));
  EXPECT_EQ(c.away_bad, 0) << "worst " << c.away_worst;
  EXPECT_LT(c.rel_rms, 0.05);
}

// The split of shadow_pass.h ("Triangles without taps"): the triangles the classification pass
// finds fully lit (or facing away) for every light are drawn per vertex without the taps; the
// image must be the one drawing every triangle with the taps, and both lists must be used
// (the sphere's shadow on the floor needs taps, the open floor none). Same triangles, same
// order in both: only the pipelines differ. Tolerance: 2e-4 of max(1, |B|). The lit pipeline
// interpolates one sum (PRT + the lights) where the taps interpolate the PRT radiance and
// ρ max(0, n·ω) apart, and lavapipe's attribute interpolation is not exact: measured up to
// 6.1e-5 on the sphere's bright pixels, with signs that differ between R, G and B (a V_j < 1
// would scale all three alike). A triangle wrongly split loses its shadow: seen failing with
// the classification's texel test disabled (every facing triangle whose box fits "lit": 69 more
// triangles, worst 2.3e-3; the penumbra's wide kernels exceed the box limit and stay taps).
TEST(RenderHybrid, TrianglesWithoutTapsDrawTheSameImage) {
  if (!reference_shaders_present()) GTEST_SKIP() << "no reference/shaders (student release)";
  SunScene s;
  HeadlessRenderer r(options());
  s.load_into(r);
  const size_t triangles = s.mesh.indices.size() / 3;
  for (Shading shading : {Shading::Hybrid, Shading::Lights})
    for (double turn : {0.0, 70.0}) {
      FrameSettings f = s.frame(shading);
      f.light_rotation = rotation_from_euler_xyz_deg({0, turn, 0});
      // The first frame after the lights turned draws the maps and splits nothing; the second
      // keeps them and splits.
      r.render(f);
      EXPECT_EQ(r.hybrid_split()[0] + r.hybrid_split()[1], 0u);
      const Image split = r.render(f);
      const std::array<size_t, 2> n = r.hybrid_split();
      f.taps_everywhere = true;
      const Image taps = r.render(f);
      double worst = 0;
      for (int y = 0; y < s.height; ++y)
        for (int x = 0; x < s.width; ++x) {
          const glm::dvec3 a(split.at(x, y)), b(taps.at(x, y));
          worst = std::max(worst, glm::length(a - b) / std::max(1.0, glm::length(b)));
        }
      std::printf("%s, turned %.0f°: %zu triangles with taps, %zu without; worst %.2e\n",
                  shading == Shading::Hybrid ? "hybrid" : "lights", turn, n[0], n[1], worst);
      EXPECT_EQ(n[0] + n[1], triangles);
      EXPECT_GT(n[0], 0u);
      EXPECT_GT(n[1], triangles / 4);
      EXPECT_LT(worst, 2e-4);
    }
}

TEST(RenderHybrid, PrtFramesAreTheSameBytesWithTheHybridLoaded) {
  if (!reference_shaders_present()) GTEST_SKIP() << "no reference/shaders (student release)";
  SunScene s;
  HeadlessRenderer a(options());
  a.set_envmap(make_procedural_envmap("constant", 4, {{"r", 0}, {"g", 0}, {"b", 0}}));
  a.set_mesh(s.mesh);
  a.set_prt(s.prt);
  const Image before = a.render(s.frame(Shading::Prt));
  HeadlessRenderer b(options());
  s.load_into(b);
  b.render(s.frame(Shading::Hybrid));
  const Image after = b.render(s.frame(Shading::Prt));
  ASSERT_EQ(before.rgb.size(), after.rgb.size());
  EXPECT_EQ(std::memcmp(before.rgb.data(), after.rgb.data(), before.rgb.size() * sizeof(float)), 0);
  // With no lights the hybrid is PRT of its residual: here the full light, so the PRT image.
  b.set_prt(s.prt);
  b.set_lights({}, s.prt.light, s.albedo, "no lights");
  const Image none = b.render(s.frame(Shading::Hybrid));
  double worst = 0;
  for (size_t i = 0; i < none.rgb.size(); ++i)
    worst = std::max(worst, std::abs(double(none.rgb[i]) - before.rgb[i]));
  EXPECT_LT(worst, 1e-6);
}

TEST(RenderHybrid, PenumbraFollowsTheLightsSize) {
  // A 10° panel's shadow is softer than a 2° sun's: more partly lit floor pixels (a 48² cube,
  // so that the 2° disc is resolved: 1.9° texels).
  if (!reference_shaders_present()) GTEST_SKIP() << "no reference/shaders (student release)";
  auto partial = [](double radius_deg) {
    SunScene s(radius_deg, 48);
    EXPECT_GE(s.split.lights.size(), 1u) << radius_deg << "°: " << s.split.note;
    if (!s.split.lights.empty())
      std::printf("%.0f° disc: extracted radius %.2f°\n", radius_deg,
                  s.split.lights[0].angular_radius * 180 / std::numbers::pi);
    HeadlessRenderer r(options());
    s.load_into(r);
    const Image img = r.render(s.frame(Shading::Lights));
    Visibility vis(s.mesh);
    const auto px = trace_camera(s.mesh, s.albedo, vis, s.camera, s.width, s.height);
    const auto open = light_pixels(px, s.mesh, s.albedo, s.split.lights);  // V = 1
    int n = 0;
    for (int y = 0; y < s.height; ++y)
      for (int x = 0; x < s.width; ++x) {
        const size_t i = y * s.width + x;
        if (!px[i].hit || glm::length(open[i]) < 1e-3) continue;
        const double ratio = glm::length(glm::dvec3(img.at(x, y))) / glm::length(open[i]);
        n += ratio > 0.05 && ratio < 0.95;
      }
    return n;
  };
  const int crisp = partial(2.0), soft = partial(10.0);
  std::printf("penumbra pixels: 2° sun %d, 10° panel %d\n", crisp, soft);
  EXPECT_GT(soft, 2 * crisp);
}

TEST(ShadowFrame, FitsTheBoxAndTanHalfAngleInvertsTheCap) {
  const glm::dvec3 lo(-3, 0, -3), hi(3, 2, 3);
  const vk::ShadowFrame f = vk::fit_shadow_frame(kSunDir, lo, hi, 1024);
  for (int c = 0; c < 8; ++c) {
    const glm::dvec3 p(c & 1 ? hi.x : lo.x, c & 2 ? hi.y : lo.y, c & 4 ? hi.z : lo.z);
    const glm::vec4 q = f.clip_from_world * glm::vec4(glm::vec3(p), 1.0f);
    EXPECT_LT(std::abs(q.x), 1.0f);
    EXPECT_LT(std::abs(q.y), 1.0f);
    EXPECT_GT(q.z, 0.0f);
    EXPECT_LT(q.z, 1.0f);
  }
  // Nearer the light = smaller depth.
  const glm::vec4 a = f.clip_from_world * glm::vec4(0, 1, 0, 1);
  const glm::vec4 b = f.clip_from_world * glm::vec4(glm::vec3(glm::dvec3(0, 1, 0) + kSunDir), 1);
  EXPECT_LT(b.z, a.z);
  EXPECT_NEAR(f.texel * 1024, f.side, 1e-4);
  // A cap of half-angle θ has Ω = 2π(1 − cos θ).
  const double th = 5 * std::numbers::pi / 180;
  EXPECT_NEAR(vk::light_tan_half_angle(2 * std::numbers::pi * (1 - std::cos(th))), std::tan(th),
              1e-9);
  EXPECT_EQ(vk::light_tan_half_angle(0), 0.0);
}

}  // namespace
}  // namespace prt
