// Tests of the headless renderer (render/renderer.h) on lavapipe, all under the validation
// layer: any validation message throws, so every test that passes is validation-clean.
// Long on purpose: the renderer's cases share one Vulkan context and the expected-value
// helpers below (pixel rays, the sphere's closed-form radiance); one binary, one file.
//
// Expected values come from outside the renderer:
//   background  the colored-faces map's face colours (envmap/procedural_envmap.h's table) at
//               pixel rays computed here from the camera formula in render/camera.h;
//   sphere      unshadowed transfer built here from the zonal form T_lm = (ρ/π) A_l Y_lm(n),
//               and the expected radiance from Ramamoorthi–Hanrahan's quadratic form
//               (ρ/π) nᵀM n at the exact sphere normal of each pixel (sh/sh_irradiance.h) —
//               a different formula for the same quantity.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <numbers>
#include <optional>
#include <sstream>

#include <glm/geometric.hpp>
#include <glm/mat3x3.hpp>
#include <gtest/gtest.h>

#include "core/error.h"
#include "core/todo.h"
#include "envmap/procedural_envmap.h"
#include "mesh/procedural_mesh.h"
#include "render/mesh_pass.h"
#include "render/renderer.h"
#include "render/vk_check.h"
#include "render/vk_context.h"
#include "sh/sh.h"
#include "sh/sh_irradiance.h"
#include "sh/sh_rotation.h"

namespace prt {
namespace {

const char* kReferenceShaders = "reference/shaders";

bool reference_shaders_present() {
  return std::ifstream(std::string(kReferenceShaders) + "/prt_diffuse.glsl").good();
}

/// The lesson shaders the tests compile against: the reference where it exists, else the
/// student's copy (a student release has no reference/; the tests that need the solution's
/// output skip there, the others — background, Lambert — only need the file to compile).
std::string default_lesson_shaders() {
  return reference_shaders_present() ? kReferenceShaders : "assignments/shaders";
}

RendererOptions options(const std::string& lesson_dir = default_lesson_shaders()) {
  RendererOptions o;
  o.validate = true;
  o.shaders = ShaderLibrary(lesson_dir, {});  // the framework's GLSL is built in
  return o;
}

/// The pixel ray of render/camera.h's formula, written out independently of the matrices.
glm::dvec3 pixel_ray(const Camera& cam, int w, int h, int x, int y) {
  glm::dvec3 f = glm::normalize(cam.target - cam.eye);
  glm::dvec3 r = glm::normalize(glm::cross(f, cam.up));
  glm::dvec3 u = glm::cross(r, f);
  double t = std::tan(cam.fov_deg * std::numbers::pi / 360.0);
  double sx = (2.0 * (x + 0.5) / w - 1.0) * t * w / h;
  double sy = (2.0 * (y + 0.5) / h - 1.0) * t;
  return glm::normalize(f + sx * r - sy * u);
}

/// colored-faces: +X red, −X cyan, +Y green, −Y magenta, +Z blue, −Z yellow.
glm::dvec3 face_colour(const glm::dvec3& d) {
  glm::dvec3 a = glm::abs(d);
  if (a.x >= a.y && a.x >= a.z) return d.x > 0 ? glm::dvec3(1, 0, 0) : glm::dvec3(0, 1, 1);
  if (a.y >= a.z) return d.y > 0 ? glm::dvec3(0, 1, 0) : glm::dvec3(1, 0, 1);
  return d.z > 0 ? glm::dvec3(0, 0, 1) : glm::dvec3(1, 1, 0);
}

/// Largest |component| over the second largest: > 1.15 keeps a ray ≥ ~4° from any face edge,
/// where bilinear filtering of the constant-coloured faces gives the face colour exactly.
double face_margin(const glm::dvec3& d) {
  // max and middle without std::sort of a double[3] (clang-analyzer misreads that as garbage)
  const double x = std::abs(d.x), y = std::abs(d.y), z = std::abs(d.z);
  const double hi = std::max({x, y, z}), mid = x + y + z - hi - std::min({x, y, z});
  return hi / std::max(mid, 1e-12);
}

EnvMap black_envmap() {
  return make_procedural_envmap("constant", 4, {{"r", 0}, {"g", 0}, {"b", 0}});
}

// ---- background ------------------------------------------------------------------------------

TEST(RenderBackground, AxisPixelsShowTheFaceColours) {
  HeadlessRenderer r(options());
  EnvMap env = make_procedural_envmap("colored-faces", 16, {});
  r.set_envmap(env);
  const glm::dvec3 axes[6] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
  for (const auto& d : axes) {
    FrameSettings f;
    f.width = f.height = 33;  // odd: the centre pixel (16, 16) looks exactly along d
    f.camera.eye = {0, 0, 0};
    f.camera.target = d;
    f.camera.up = std::abs(d.y) > 0.5 ? glm::dvec3(0, 0, -1) : glm::dvec3(0, 1, 0);
    f.camera.fov_deg = 60;
    f.background_only = true;
    Image img = r.render(f);
    glm::vec3 c = img.at(16, 16);
    glm::dvec3 want = face_colour(d);
    glm::dvec3 lookup = env.lookup(d);  // the envmap's own answer for "light from d"
    for (int k = 0; k < 3; ++k) {
      EXPECT_NEAR(c[k], want[k], 1e-6) << "axis (" << d.x << "," << d.y << "," << d.z << ")";
      EXPECT_NEAR(c[k], lookup[k], 1e-6);
    }
  }
}

TEST(RenderBackground, RotatedBackgroundIsTheEnvmapAtInverseRotation) {
  HeadlessRenderer r(options());
  r.set_envmap(make_procedural_envmap("colored-faces", 16, {}));
  const glm::dmat3 R = rotation_from_euler_xyz_deg({30, 45, 60});
  FrameSettings f;
  f.width = 96;
  f.height = 64;
  f.camera.eye = {0, 0, 0};
  f.camera.target = {0.3, 0.2, -1};
  f.camera.fov_deg = 100;
  f.background_only = true;
  f.light_rotation = R;
  Image img = r.render(f);
  int checked = 0, differs_from_unrotated = 0;
  for (int y = 0; y < f.height; ++y)
    for (int x = 0; x < f.width; ++x) {
      glm::dvec3 w = pixel_ray(f.camera, f.width, f.height, x, y);
      glm::dvec3 q = glm::transpose(R) * w;  // L'(ω) = L(R⁻¹ω)
      // Stay away from face edges in the rotated lookup and from the pixel-ray's own
      // quantisation (a pixel spans ~1.5°, well inside the 4° margin).
      if (face_margin(q) < 1.15) continue;
      ++checked;
      glm::dvec3 want = face_colour(q);
      glm::vec3 got = img.at(x, y);
      for (int k = 0; k < 3; ++k) ASSERT_NEAR(got[k], want[k], 1e-5) << "pixel " << x << "," << y;
      if (face_margin(w) > 1.15 && face_colour(w) != want) ++differs_from_unrotated;
    }
  EXPECT_GT(checked, f.width * f.height / 3);
  EXPECT_GT(differs_from_unrotated, 100);  // the rotation really changed the picture
}

// ---- the sphere under an analytic light ------------------------------------------------------

struct SphereCase {
  Mesh mesh = make_sphere(1.0, 192, 96);
  double albedo = 0.8;
  double L[9 * 3];  // order-2 light, distinct channels
  PrtArrays prt;
  SphereCase() {
    for (int k = 0; k < 9; ++k)
      for (int c = 0; c < 3; ++c) L[k * 3 + c] = 0.0;
    // A smooth, positive-ish light: strong DC, some linear and quadratic terms per channel.
    const double vals[9][3] = {{1.0, 0.8, 0.6},   {0.3, -0.2, 0.1},    {0.5, 0.4, -0.3},
                               {-0.2, 0.3, 0.25}, {0.1, 0.05, -0.1},   {-0.15, 0.1, 0.2},
                               {0.2, -0.1, 0.05}, {0.05, 0.15, -0.05}, {-0.1, 0.2, 0.1}};
    std::memcpy(L, vals, sizeof L);
    prt.coeffs = 9;
    prt.vertices = mesh.vertex_count();
    prt.transfer.resize(prt.vertices * 9);
    prt.light.assign(L, L + 27);
    prt.transfer_file = "analytic transfer";
    prt.light_file = "analytic light";
    double y[9];
    for (size_t v = 0; v < prt.vertices; ++v) {
      eval_sh(2, glm::dvec3(mesh.normals[v]), y);
      for (int l = 0; l <= 2; ++l)
        for (int m = -l; m <= l; ++m)
          prt.transfer[v * 9 + sh_index(l, m)] = static_cast<float>(
              albedo / std::numbers::pi * clamped_cosine_factor(l) * y[sh_index(l, m)]);
    }
  }
  /// (ρ/π)·E(n) by [RH01a, eq. 12]: a quadratic form, not the SH sum the shader computes.
  glm::dvec3 expected(const glm::dvec3& n) const {
    glm::dvec3 out;
    for (int c = 0; c < 3; ++c)
      out[c] = albedo / std::numbers::pi * eval_irradiance_matrix(irradiance_matrix(L + c, 3), n);
    return out;
  }
  /// The sphere with this transfer over a black background, so only the PRT shading lights it.
  void load_into(HeadlessRenderer& r) const {
    r.set_envmap(black_envmap());
    r.set_mesh(mesh);
    r.set_prt(prt);
  }
  FrameSettings frame() const {
    FrameSettings f;
    f.width = f.height = 64;
    f.camera.eye = {0.5, 0.8, 4.0};
    f.camera.target = {0, 0, 0};
    f.camera.fov_deg = 35;
    return f;
  }
};

/// The unit sphere's normal where pixel (x, y)'s ray first meets it, if it meets it head-on
/// (n·(−ray) ≥ 0.5, away from the silhouette); none otherwise.
std::optional<glm::dvec3> head_on_sphere_normal(const FrameSettings& f, int x, int y) {
  glm::dvec3 d = pixel_ray(f.camera, f.width, f.height, x, y);
  glm::dvec3 o = f.camera.eye;
  double b = glm::dot(o, d), c = glm::dot(o, o) - 1.0, disc = b * b - c;
  if (disc <= 0) return std::nullopt;
  glm::dvec3 n = glm::normalize(o + (-b - std::sqrt(disc)) * d);
  if (glm::dot(n, -d) < 0.5) return std::nullopt;
  return n;
}

/// Compare the rendered sphere with want(n) at the pixels of head_on_sphere_normal. Returns the
/// number of pixels compared.
template <typename Want>
int compare_sphere(const Image& img, const FrameSettings& f, const Want& want, double tol) {
  int n_checked = 0;
  for (int y = 0; y < f.height; ++y)
    for (int x = 0; x < f.width; ++x) {
      std::optional<glm::dvec3> n = head_on_sphere_normal(f, x, y);
      if (!n) continue;
      glm::dvec3 e = want(*n);
      glm::vec3 g = img.at(x, y);
      for (int k = 0; k < 3; ++k)
        if (std::abs(g[k] - e[k]) > tol) {
          ADD_FAILURE() << "pixel " << x << "," << y << " channel " << k << ": got " << g[k]
                        << ", expected " << e[k];
          return n_checked;
        }
      ++n_checked;
    }
  return n_checked;
}

// Tolerance: Gouraud shading interpolates B linearly across triangles of angular size
// h ≈ 2π/192 ≈ 0.033 rad; for a band-2 function the interpolation error is ≤ h²/8·|B''| with
// |B''| ≲ l(l+1)·|B_2| ≈ 6·0.1, i.e. ≈ 1e-4, plus the polygonal surface (inset 1−cos(h/2) ≈
// 1.4e-4 shifts the hit point) and float32 (1e-6). 2e-3 (≈ 1% of the smallest B on the lit
// side, ≈ 0.2) is 10x that and far below the mistakes it must catch (a missing or extra 1/π, a
// dropped band, swapped channels: all ≥ 0.02).
constexpr double kSphereTol = 2e-3;

TEST(RenderPrt, ReferenceShaderMatchesAnalyticIrradiance) {
  if (!reference_shaders_present()) GTEST_SKIP() << "no reference/shaders (student release)";
  SphereCase s;
  HeadlessRenderer r(options());
  s.load_into(r);
  FrameSettings f = s.frame();
  Image img = r.render(f);
  int n = compare_sphere(
      img, f, [&](const glm::dvec3& nn) { return s.expected(nn); }, kSphereTol);
  EXPECT_GT(n, 400);
  // Off the sphere: the black background, exactly.
  EXPECT_EQ(img.at(0, 0), glm::vec3(0.0f));
}

TEST(RenderPrt, OrderTruncationUsesTheFirstCoefficientsOnly) {
  if (!reference_shaders_present()) GTEST_SKIP() << "no reference/shaders (student release)";
  SphereCase s;
  HeadlessRenderer r(options());
  s.load_into(r);
  FrameSettings f = s.frame();
  f.order = 1;
  Image img = r.render(f);
  // Bands 0 and 1 only, by the hard-coded band-1 forms (sh.h: Y_1^{-1} = −c·y, Y_1^0 = c·z,
  // Y_1^1 = −c·x, c = √(3/4π); Y_0^0 = 1/(2√π)), with A_0 = π and A_1 = 2π/3.
  auto want = [&](const glm::dvec3& n) {
    const double c1 = std::sqrt(3.0 / (4.0 * std::numbers::pi)),
                 y0 = 0.5 / std::sqrt(std::numbers::pi);
    glm::dvec3 out;
    for (int c = 0; c < 3; ++c) {
      double e =
          std::numbers::pi * s.L[0 * 3 + c] * y0 +
          2.0 * std::numbers::pi / 3.0 *
              (-c1 * n.y * s.L[1 * 3 + c] + c1 * n.z * s.L[2 * 3 + c] - c1 * n.x * s.L[3 * 3 + c]);
      out[c] = s.albedo / std::numbers::pi * e;
    }
    return out;
  };
  EXPECT_GT(compare_sphere(img, f, want, kSphereTol), 400);
  f.order = 3;  // the data has order 2
  EXPECT_THROW(r.render(f), InputError);
}

TEST(RenderPrt, LightRotationTurnsTheShadingLikeTheBackground) {
  if (!reference_shaders_present()) GTEST_SKIP() << "no reference/shaders (student release)";
  SphereCase s;
  HeadlessRenderer r(options());
  s.load_into(r);
  FrameSettings f = s.frame();
  f.light_rotation = rotation_from_euler_xyz_deg({20, -70, 35});
  Image img = r.render(f);
  // The environment turned by R gives B'(n) = B(R⁻¹ n).
  auto want = [&](const glm::dvec3& n) { return s.expected(glm::transpose(f.light_rotation) * n); };
  EXPECT_GT(compare_sphere(img, f, want, kSphereTol), 400);
}

TEST(RenderPrt, StubShaderRendersBlackAndWarnsOnce) {
  // The student copy as tools/make_assignments.py writes it (or the generated file itself).
  char tmpl[] = "/tmp/prtlab_stub_shader_XXXXXX";
  std::string dir = mkdtemp(tmpl);
  std::ifstream generated("assignments/shaders/prt_diffuse.glsl");
  std::ostringstream text;
  if (generated)
    text << generated.rdbuf();
  else
    text << "vec3 prt_shade_diffuse(uint vertex, uint coeffs) {\n"
            "  // TODO(prt_shade_diffuse): not implemented — see docs/handout.md#part-5\n"
            "  return vec3(0.0);\n}\n";
  ASSERT_NE(text.str().find("TODO(prt_shade_diffuse)"), std::string::npos);
  std::ofstream(dir + "/prt_diffuse.glsl") << text.str();

  SphereCase s;
  const int before = todo_warning_count();
  HeadlessRenderer r(options(dir));
  s.load_into(r);
  Image a = r.render(s.frame());
  HeadlessRenderer r2(options(dir));  // a second pipeline build: still one warning
  s.load_into(r2);
  Image b = r2.render(s.frame());
  EXPECT_EQ(todo_warning_count(), before + 1);
  for (float v : a.rgb) ASSERT_EQ(v, 0.0f);
  EXPECT_EQ(a.rgb, b.rgb);
}

// ---- determinism, validation, errors ---------------------------------------------------------

TEST(Render, SameInputsGiveTheSameBytes) {
  if (!reference_shaders_present()) GTEST_SKIP() << "no reference/shaders (student release)";
  SphereCase s;
  EnvMap env = make_procedural_envmap("sky", 16, {}, EnvLayout::LatLong);
  auto render_once = [&] {
    HeadlessRenderer r(options());
    r.set_envmap(env);
    r.set_mesh(s.mesh);
    r.set_prt(s.prt);
    FrameSettings f = s.frame();
    f.light_rotation = rotation_from_euler_xyz_deg({0, 40, 0});
    return r.render(f);
  };
  Image a = render_once(), b = render_once();
  ASSERT_EQ(a.rgb.size(), b.rgb.size());
  EXPECT_EQ(0, std::memcmp(a.rgb.data(), b.rgb.data(), a.rgb.size() * sizeof(float)));
}

TEST(Render, LambertVariantShadesMaxNDotL) {
  SphereCase s;
  HeadlessRenderer r(options());
  r.set_envmap(black_envmap());
  r.set_mesh(s.mesh);
  FrameSettings f = s.frame();
  f.shading = Shading::Lambert;
  f.lambert_dir = glm::normalize(glm::dvec3(0.3, 1.0, 0.5));
  Image img = r.render(f);
  // max(0, n·l) has a kink at the terminator, where Gouraud shading rounds it off; compare
  // where n·l > 0.2, where it is smooth and kSphereTol's derivation applies.
  int checked = 0;
  for (int y = 0; y < f.height; ++y)
    for (int x = 0; x < f.width; ++x) {
      std::optional<glm::dvec3> n = head_on_sphere_normal(f, x, y);
      if (!n) continue;
      double v = glm::dot(*n, f.lambert_dir);
      if (v < 0.2) continue;
      EXPECT_NEAR(img.at(x, y).x, v, kSphereTol);
      ++checked;
    }
  EXPECT_GT(checked, 200);
}

TEST(Render, ValidationMessagesAreErrors) {
  // A deliberately invalid call (a zero-sized buffer violates VUID-VkBufferCreateInfo-size-00912)
  // must surface as a VulkanError from check_validation, not scroll by.
  HeadlessRenderer ok(options());  // a clean setup does not throw
  vk::HeadlessContext ctx(true);
  VkBufferCreateInfo ci{VK_STRUCTURE_TYPE_BUFFER_CREATE_INFO};
  ci.size = 0;
  ci.usage = VK_BUFFER_USAGE_STORAGE_BUFFER_BIT;
  VkBuffer buf = VK_NULL_HANDLE;
  vkCreateBuffer(ctx.device.handle(), &ci, nullptr, &buf);
  EXPECT_THROW(ctx.instance.check_validation("in the test"), vk::VulkanError);
  if (buf) vkDestroyBuffer(ctx.device.handle(), buf, nullptr);
}

TEST(Render, MismatchedVertexCountIsAnInputError) {
  SphereCase s;
  HeadlessRenderer r(options());
  r.set_envmap(black_envmap());
  r.set_mesh(make_sphere(1.0, 16, 8));
  try {
    r.set_prt(s.prt);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("vertices but the scene mesh has"), std::string::npos)
        << e.what();
  }
}

TEST(Render, OversizedStorageBufferNamesSizeLimitAndRemedy) {
  try {
    vk::check_storage_buffer_size(144u << 20, 128u << 20, "llvmpipe", "transfer", "t.npy");
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    std::string w = e.what();
    EXPECT_NE(w.find("144.0 MiB"), std::string::npos) << w;
    EXPECT_NE(w.find("128.0 MiB"), std::string::npos) << w;
    EXPECT_NE(w.find("--order"), std::string::npos) << w;
  }
  EXPECT_NO_THROW(vk::check_storage_buffer_size(1024, 128u << 20, "llvmpipe", "light", "l.npy"));
}

}  // namespace
}  // namespace prt
