// prtlab/apps/demos/lecture_demos.cpp — the lecture's figures as PNGs.
// Long on purpose: seven demos of ~30–70 lines each, one function a figure, sharing the
// image helpers at the top (latlong_image, compose, auto_exposure) and the gallery writer;
// one file per demo would be seven small files and a header of helpers used nowhere else.
#include "apps/demos/lecture_demos.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <numbers>

#include <glm/geometric.hpp>

#include "analysis/error_metrics.h"
#include "analysis/irradiance_compare.h"
#include "analysis/pixel_reference.h"
#include "analysis/sh_projection.h"
#include "apps/common/vulkan_frame.h"
#include "apps/demos/hybrid_demos.h"
#include "core/error.h"
#include "core/file_io.h"
#include "envmap/envmap_convert.h"
#include "envmap/exr_io.h"
#include "envmap/procedural_envmap.h"
#include "image/image.h"
#include "image/png_io.h"
#include "precompute/precompute.h"
#include "sampling/sample_set.h"
#include "scene/scene.h"
#include "sh/sh.h"
#include "sh/sh_irradiance.h"
#include "sh/sh_rotation.h"
#include "transfer/brute_force.h"
#include "transfer/light.h"
#include "transfer/light_rotation.h"
#include "transfer/transfer_solver.h"
#include "visibility/visibility.h"

namespace prt {
namespace {

namespace fs = std::filesystem;
constexpr int kMapW = 256, kMapH = 128;  // lat-long images of the demos

/// Blue (−1) – white (0) – red (+1), 8-bit sRGB-ish display colours.
glm::ivec3 diverging(double v) {
  v = std::clamp(v, -1.0, 1.0);
  const double a = std::abs(v);
  const glm::dvec3 end = v < 0 ? glm::dvec3(33, 102, 172) : glm::dvec3(178, 24, 43);
  const glm::dvec3 c = glm::dvec3(247) * (1 - a) + end * a;
  return glm::ivec3(c + 0.5);
}

/// Exposure (stops) that maps the 99th-percentile luminance to 0.8.
double auto_exposure(const Image& img) {
  std::vector<double> lum;
  for (size_t i = 0; i < img.pixel_count(); ++i)
    lum.push_back(luminance({img.rgb[3 * i], img.rgb[3 * i + 1], img.rgb[3 * i + 2]}));
  if (lum.empty()) return 0;
  std::nth_element(lum.begin(), lum.begin() + lum.size() * 99 / 100, lum.end());
  const double p = lum[lum.size() * 99 / 100];
  return p > 0 ? std::log2(0.8 / p) : 0.0;
}

/// A lat-long image of fn(direction) (texel centres, envmap.h convention).
Image latlong_image(const std::function<glm::dvec3(const glm::dvec3&)>& fn, int W = kMapW,
                    int H = kMapH) {
  Image img(W, H);
  for (int y = 0; y < H; ++y)
    for (int x = 0; x < W; ++x)
      img.set(x, y, glm::vec3(fn(latlong_to_direction((x + 0.5) / W, (y + 0.5) / H))));
  return img;
}

std::vector<glm::dvec3> latlong_dirs(int W, int H) {
  std::vector<glm::dvec3> d;
  for (int y = 0; y < H; ++y)
    for (int x = 0; x < W; ++x) d.push_back(latlong_to_direction((x + 0.5) / W, (y + 0.5) / H));
  return d;
}

Image from_values(const std::vector<glm::dvec3>& v, int W, int H) {
  Image img(W, H);
  for (int i = 0; i < W * H; ++i) img.set(i % W, i / W, glm::vec3(v[static_cast<size_t>(i)]));
  return img;
}

glm::dvec3 sh_rgb(const std::vector<double>& L, int order, const glm::dvec3& d) {
  const auto y = eval_sh(order, d);
  glm::dvec3 s(0.0);
  for (size_t k = 0; k < y.size(); ++k)
    s += y[k] * glm::dvec3(L[3 * k], L[3 * k + 1], L[3 * k + 2]);
  return s;
}

/// The demo envmap: a real HDR when assets/envmaps/ has one (demo_envmap_file), else the
/// procedural sky with a sun. Resampled to the demo size.
EnvMap demo_envmap(const std::string& root, std::string* name) {
  const std::string file = demo_envmap_file(root + "/assets/envmaps");
  if (!file.empty()) {
    *name = fs::path(file).stem().string() + ".exr";
    return resample_to_latlong(load_envmap(file), kMapW, kMapH, 4);
  }
  *name = "procedural sky";
  return resample_to_latlong(
      make_procedural_envmap("sky", 64, {{"sun_intensity", 300}}, EnvLayout::Cubemap), kMapW, kMapH,
      2);
}

struct SceneView {
  PrecomputeInputs in;
  Camera cam;
  std::unique_ptr<Visibility> vis;
  std::vector<PixelSurface> px;
  EnvMap env;  ///< small cubemap: brute force visits every texel
  int W = 0, H = 0;
};

SceneView load_view(const std::string& root, int W, const Lesson& lesson) {
  const Scene scene = load_scene(root + "/assignments/scenes/default.json");
  SceneView v{load_precompute_inputs(scene, lesson), scene.camera, nullptr, {}, EnvMap(), W, 0};
  v.H = W * scene.camera.height / scene.camera.width;
  v.vis = std::make_unique<Visibility>(v.in.mesh);
  v.px = trace_camera(v.in.mesh, v.in.albedo, *v.vis, v.cam, v.W, v.H);
  v.env = resample_to_cubemap(v.in.env, 16, 8);
  return v;
}

/// Background pixels show the envmap along the view ray (rotated by R).
Image compose(const SceneView& v, const std::vector<glm::dvec3>& shaded,
              const glm::dmat3& R = glm::dmat3(1.0)) {
  return view_image(v.px, shaded, v.in.env, v.cam, v.W, v.H, R);
}

std::string fmt(const char* f, double a, double b = 0, double c = 0) {
  char buf[256];
  std::snprintf(buf, sizeof buf, f, a, b, c);
  return buf;
}

DemoResult demo_sh_basis(const std::string& out) {
  constexpr int L = 4, tw = 96, th = 48, pad = 4;
  const int W = (2 * L + 1) * (tw + pad), H = (L + 1) * (th + pad);
  Image8 img{W, H, std::vector<unsigned char>(static_cast<size_t>(W) * H * 3, 255)};
  for (int l = 0; l <= L; ++l)
    for (int m = -l; m <= l; ++m) {
      const double peak =
          std::sqrt((2 * l + 1) / (4 * std::numbers::pi));  // |Y_lm| ≤ this (addition theorem)
      const int x0 = (m + L) * (tw + pad) + pad / 2, y0 = l * (th + pad) + pad / 2;
      for (int y = 0; y < th; ++y)
        for (int x = 0; x < tw; ++x) {
          const double v =
              eval_sh_slow(l, m, latlong_to_direction((x + 0.5) / tw, (y + 0.5) / th)) / peak;
          const glm::ivec3 c = diverging(v);
          unsigned char* p = &img.rgb[(static_cast<size_t>(y0 + y) * W + x0 + x) * 3];
          p[0] = static_cast<unsigned char>(c.x), p[1] = static_cast<unsigned char>(c.y),
          p[2] = static_cast<unsigned char>(c.z);
        }
    }
  write_png8(out + "/sh_basis.png", img);
  return {"sh-basis",
          "Real SH Y_lm, rows l = 0..4, columns m = -l..l, as lat-long maps (+Y up, SH pole +Z); "
          "blue negative, red positive, scaled by sqrt((2l+1)/4pi).",
          {"sh_basis.png"}};
}

/// The pair envmap-orders shows: a sharp map (a hard sun) and a soft one (broad light), the real
/// HDRs city.exr and courtyard.exr when assets/envmaps/ has them (`make envmaps`), else the
/// procedural sky with its sun and the same sky without it. Resampled to the demo size.
std::vector<std::pair<std::string, EnvMap>> sharp_and_soft_envmaps(const std::string& root) {
  const std::string dir = root + "/assets/envmaps/";
  std::error_code ec;
  std::vector<std::pair<std::string, EnvMap>> maps;
  if (fs::is_regular_file(dir + "city.exr", ec) && fs::is_regular_file(dir + "courtyard.exr", ec)) {
    for (const char* n : {"city", "courtyard"})
      maps.emplace_back(std::string(n) + ".exr",
                        resample_to_latlong(load_envmap(dir + n + ".exr"), kMapW, kMapH, 4));
    return maps;
  }
  maps.emplace_back("procedural sky with a sun",
                    resample_to_latlong(make_procedural_envmap("sky", 64, {{"sun_intensity", 300}},
                                                               EnvLayout::Cubemap),
                                        kMapW, kMapH, 2));
  maps.emplace_back("the same sky without its sun",
                    resample_to_latlong(make_procedural_envmap("sky", 64, {{"sun_intensity", 0}},
                                                               EnvLayout::Cubemap),
                                        kMapW, kMapH, 2));
  return maps;
}

DemoResult demo_envmap_orders(const std::string& out, const std::string& root,
                              const Lesson& lesson) {
  DemoResult r{"envmap-orders", "", {}};
  const char* kind[] = {"sharp", "soft"};
  const char* prefix[] = {"envmap_", "envmap_soft_"};  // the sharp map keeps the old file names
  std::string cap;
  const auto maps = sharp_and_soft_envmaps(root);
  for (size_t m = 0; m < maps.size(); ++m) {
    const EnvMap& env = maps[m].second;
    const auto L = compute_light(lesson, env, 8);
    Image orig = latlong_image([&](const glm::dvec3& d) { return env.lookup(d); });
    const double ex = auto_exposure(orig);
    const std::string of = std::string(prefix[m]) + "original.png";
    write_png(out + "/" + of, orig, ex);
    r.images.push_back(of);
    std::string errs;
    for (int N : {0, 1, 2, 4, 8}) {
      Image img = latlong_image([&](const glm::dvec3& d) { return sh_rgb(L, N, d); });
      for (float& v : img.rgb) v = std::max(v, 0.0f);  // negative lobes shown as black
      const std::string f = std::string(prefix[m]) + "order" + std::to_string(N) + ".png";
      write_png(out + "/" + f, img, ex);
      r.images.push_back(f);
      std::vector<double> a, b;
      for (int i = 0; i < kMapW * kMapH; ++i) {
        a.push_back(luminance(glm::dvec3(img.at(i % kMapW, i / kMapW))));
        b.push_back(luminance(glm::dvec3(orig.at(i % kMapW, i / kMapW))));
      }
      errs += fmt(" %g:%.0f%%", N, 100 * relative_rms_error(a, b));
    }
    cap += std::string(m ? "; " : "") + kind[m] + ": " + maps[m].first +
           " (relative RMS radiance error per order" + errs + ")";
  }
  r.caption =
      "Each map beside its SH reconstruction at orders 0, 1, 2, 4, 8 (same exposure per map, "
      "negative "
      "lobes black) - " +
      cap +
      ": the soft map's error falls with every band, the sun's stays near 100% (it only rings "
      "and smears), which is what the hybrid's shadow-mapped lights are for (docs/hybrid.md).";
  return r;
}

DemoResult demo_irradiance(const std::string& out, const std::string& root, const Lesson& lesson) {
  std::string name;
  const EnvMap env = demo_envmap(root, &name);
  constexpr int W = 128, H = 64;
  const auto dirs = latlong_dirs(W, H);
  const EnvMap small = resample_to_latlong(env, 128, 64, 2);
  const auto exact = exact_irradiance(small, dirs);
  const auto L = compute_light(lesson, small, 2);
  DemoResult r{"irradiance", "", {"irradiance_exact.png"}};
  const Image ex_img = from_values(exact, W, H);
  const double ex = auto_exposure(ex_img);
  write_png(out + "/irradiance_exact.png", ex_img, ex);
  const auto errs = irradiance_errors(L, 2, exact, dirs, 2);
  std::string cap =
      "Irradiance of " + name + ": exact (every texel) and SH order 0/1/2 (relative RMS error";
  for (int N = 0; N <= 2; ++N) {
    auto E = sh_irradiance(L, 2, N, dirs);
    for (auto& e : E) e = glm::max(e, glm::dvec3(0.0));
    const std::string f = "irradiance_order" + std::to_string(N) + ".png";
    write_png(out + "/" + f, from_values(E, W, H), ex);
    r.images.push_back(f);
    cap += fmt(" %g: %.1f%%", N, 100 * errs[static_cast<size_t>(N)].rel_rms);
  }
  r.caption = cap + "): 9 numbers describe diffuse lighting.";
  return r;
}

DemoResult demo_filtering(const std::string& out, const std::string& root, const Lesson& lesson) {
  std::string name;
  const EnvMap env = demo_envmap(root, &name);
  const auto L = compute_light(lesson, env, 8);
  Image orig = latlong_image([&](const glm::dvec3& d) { return env.lookup(d); });
  const double ex = auto_exposure(orig);
  write_png(out + "/filter_envmap.png", orig, ex);
  // The kernel: max(0, n·ω) for n = +Y, and its A_l (printed in the caption).
  Image kern = latlong_image([](const glm::dvec3& d) { return glm::dvec3(std::max(0.0, d.y)); });
  write_png(out + "/filter_kernel.png", kern, 0.0);
  // Result: E_lm = A_l L_lm, shown as radiance E/π of a white diffuse surface.
  std::vector<double> E(L.size());
  irradiance_coeffs(L.data(), 8, E.data(), 3);
  Image res = latlong_image([&](const glm::dvec3& d) {
    return glm::max(sh_rgb(E, 8, d) / std::numbers::pi, glm::dvec3(0.0));
  });
  write_png(out + "/filter_result.png", res, auto_exposure(res));
  return {"filtering",
          "The product integral is a low-pass filter: " + name +
              " (left) convolved with the clamped cosine "
              "(middle, n = +Y) gives the irradiance (right, order 8); A_l = " +
              fmt("%.3f, %.3f, %.3f", clamped_cosine_factor(0), clamped_cosine_factor(1),
                  clamped_cosine_factor(2)) +
              fmt(", 0, %.4f ... falls as l^-5/2.", clamped_cosine_factor(4)),
          {"filter_envmap.png", "filter_kernel.png", "filter_result.png"}};
}

/// Who draws a demo's scene images: `prtlab render`'s headless Vulkan frames (vulkan_frame.h)
/// when this build has the renderer and a device opens, else the CPU rasteriser of the same
/// per-vertex dot products (pixel_reference.h). One per demo; drawn_by() goes in the caption.
class ScenePainter {
 public:
  /// sky: the envmap behind the scene (compose's background, the renderer's sky pass).
  ScenePainter(const SceneView& v, const EnvMap& sky, const Lesson& lesson)
      : v_(v), lesson_(lesson), gpu_(v.in.mesh, sky, lesson) {}

  /// The CPU image: T (V × 9, order 2) shaded with the light turned by R (the lesson's rotation
  /// of the 9×3 coefficients, transfer/light_rotation.h), the background looked up along R⁻¹·ray.
  Image cpu(const std::vector<double>& T, const std::vector<double>& light,
            const glm::dmat3& R = glm::dmat3(1.0)) const {
    std::vector<double> L = light;
    if (R != glm::dmat3(1.0)) rotate_light_rgb(lesson_, R, 2, light.data(), L.data());
    return compose(v_, prt_pixels(v_.px, v_.in.mesh, T, 9, L, 2), R);
  }

  /// The Vulkan frame of the same data (the renderer turns light and sky by R, as
  /// `prtlab render --light-rotation`), else cpu(); records which one drew it.
  Image draw(const std::vector<double>& T, const std::vector<double>& light,
             const glm::dmat3& R = glm::dmat3(1.0)) {
    gpu_.set_prt(T, 9, light);
    if (auto img = gpu_.render(v_.cam, v_.W, v_.H, 2, R)) {
      ++by_gpu_;
      return *img;
    }
    ++by_cpu_;
    return cpu(T, light, R);
  }

  /// "drawn by: Vulkan (device)", "drawn by: CPU rasteriser (reason)", or both with counts if
  /// the device failed part-way.
  std::string drawn_by() const {
    const std::string g = "Vulkan (" + gpu_.device_name() + ")",
                      c = "CPU rasteriser (" + gpu_.reason() + ")";
    if (by_cpu_ == 0) return "drawn by: " + g;
    if (by_gpu_ == 0) return "drawn by: " + c;
    return "drawn by: " + g + " for the first " + std::to_string(by_gpu_) + " images, then " + c;
  }
  VulkanPrtView& gpu() { return gpu_; }

 private:
  const SceneView& v_;
  const Lesson& lesson_;
  VulkanPrtView gpu_;
  int by_gpu_ = 0, by_cpu_ = 0;
};

DemoResult demo_shadowing(const std::string& out, const std::string& root, const Lesson& lesson) {
  SceneView v = load_view(root, 240, lesson);
  const auto light = compute_light(lesson, v.in.env, 2);
  const SampleSet set = make_sample_set(2, 256, 1);
  TransferSolver solver(v.in.mesh, v.in.albedo, set, v.vis.get());
  const auto U = solver.unshadowed(lesson);
  const auto S = solver.shadowed(lesson, true);
  auto I = S;
  auto prev = S;
  for (int b = 1; b <= 2; ++b) {
    prev = solver.bounce(lesson, prev, "bounce_" + std::to_string(b));
    for (size_t i = 0; i < I.size(); ++i) I[i] += prev[i];
  }
  DemoResult r{"shadowing", "", {}};
  ScenePainter painter(v, v.in.env, lesson);
  // Exposure from the CPU image in either path, so Vulkan and CPU figures are comparable.
  const double ex = auto_exposure(painter.cpu(U, light));
  const char* names[] = {"unshadowed", "shadowed", "interreflected"};
  const std::vector<double>* Ts[] = {&U, &S, &I};
  for (int m = 0; m < 3; ++m) {
    const std::string f = std::string("render_") + names[m] + ".png";
    write_png(out + "/" + f, painter.draw(*Ts[m], light), ex);
    r.images.push_back(f);
  }
  r.caption =
      "Default scene, order 2, 256 samples: unshadowed, shadowed (contact shadow under the ball), "
      "interreflected (2 bounces: the floor lights the ball's underside); " +
      painter.drawn_by() + ".";
  return r;
}

DemoResult demo_brute_vs_prt(const std::string& out, const std::string& root,
                             const Lesson& lesson) {
  SceneView v = load_view(root, 160, lesson);
  Stopwatch sb;
  const auto ref = brute_force_pixels(v.px, v.env, *v.vis);
  const double tb = sb.seconds();
  const auto light = compute_light(lesson, v.env, 2);
  const SampleSet set = make_sample_set(2, 1024, 1);
  TransferSolver solver(v.in.mesh, v.in.albedo, set, v.vis.get());
  Stopwatch spc;
  const auto S = solver.shadowed(lesson, false);
  const double tpre = spc.seconds();
  Stopwatch sp;
  const auto prt = prt_pixels(v.px, v.in.mesh, S, 9, light, 2);
  const double tp = sp.seconds();
  const Image a = compose(v, ref), b = compose(v, prt);
  const double ex = auto_exposure(a);
  write_png(out + "/brute_force.png", a, ex);
  write_png(out + "/prt.png", b, ex);
  std::vector<glm::dvec3> diff(ref.size());
  for (size_t i = 0; i < ref.size(); ++i) diff[i] = glm::abs(prt[i] - ref[i]) * 4.0;
  write_png(out + "/difference_x4.png", from_values(diff, v.W, v.H), ex);
  DemoResult r{"brute-vs-prt", "", {"brute_force.png", "prt.png", "difference_x4.png"}};
  r.caption =
      fmt("Per-pixel brute force over all %g texels with shadow rays (1st, %.2f s) vs order-2 PRT "
          "(2nd, CPU rasteriser: the brute force's pixels, so the difference is PRT's error alone; "
          "%.4f s per frame",
          double(v.env.texel_count()), tb, tp) +
      fmt(" after %.2f s precompute): %.0fx faster; |difference| x4 (3rd), relative RMS error %.3f",
          tpre, tb / std::max(tp, 1e-9), image_error(v.px, prt, ref));
  ScenePainter painter(v, v.in.env, lesson);
  const Image g = painter.draw(S, light);  // uploads S: frame_ms times the same frame
  const auto ms = painter.gpu().frame_ms(v.cam, v.W, v.H, 2, 5);
  if (ms) {  // failures are sticky: a frame time means the image above is Vulkan's too
    write_png(out + "/prt_vulkan.png", g, ex);
    r.images.push_back("prt_vulkan.png");
    r.caption +=
        fmt("; the same PRT frame from the Vulkan renderer (4th, %.3f ms per frame, median of 5: "
            "%.0fx faster than brute force), ",
            *ms, tb / std::max(*ms * 1e-3, 1e-9)) +
        painter.drawn_by() + ".";
  } else {
    r.caption += "; drawn by: CPU rasteriser only (" + painter.gpu().reason() + ").";
  }
  return r;
}

DemoResult demo_light_rotation(const std::string& out, const std::string& root,
                               const Lesson& lesson) {
  SceneView v = load_view(root, 200, lesson);
  const auto light = compute_light(lesson, v.in.env, 2);
  const SampleSet set = make_sample_set(2, 256, 1);
  TransferSolver solver(v.in.mesh, v.in.albedo, set, v.vis.get());
  const auto S = solver.shadowed(lesson, false);
  DemoResult r{"light-rotation", "", {}};
  ScenePainter painter(v, v.in.env, lesson);
  const double ex =
      auto_exposure(painter.cpu(S, light));  // frame 0 on the CPU: the same in either path
  for (int f = 0; f < 8; ++f) {
    const glm::dmat3 R = rotation_from_euler_xyz_deg({0, 45.0 * f, 0});
    char name[64];
    std::snprintf(name, sizeof name, "rotation_%02d.png", f);
    write_png(out + "/" + name, painter.draw(S, light, R), ex);
    r.images.push_back(name);
  }
  r.caption =
      "The environment turned about +Y in steps of 45 degrees: only the 9x3 light coefficients are "
      "rotated (SH rotation: bands 1-2 by the lesson's Part 6, transfer/light_rotation.h), the "
      "transfer stays; shadows follow the sun; " +
      painter.drawn_by() + ".";
  return r;
}

}  // namespace

const std::vector<DemoInfo>& lecture_demos() {
  static const std::vector<DemoInfo> d = {
      {"sh-basis", "SH basis lobes, l <= 4"},
      {"envmap-orders", "an envmap reconstructed at orders 0..8 beside the original"},
      {"irradiance", "irradiance maps of order 0/1/2 vs exact, with RMS error"},
      {"filtering", "envmap, cosine kernel, result: the product integral as a low-pass filter"},
      {"shadowing", "unshadowed vs shadowed vs interreflected"},
      {"brute-vs-prt", "per-pixel brute force vs PRT: time and error"},
      {"light-rotation", "light rotation: 8 frames (+ GIF)"},
      {"hybrid-shadow", "one shadow from the brightest light: PRT / hybrid / truth"},
      {"shadow-map-cost", "shadow maps cost linearly in #lights: frame time and error vs k"},
  };
  return d;
}

std::string demo_envmap_file(const std::string& envmap_dir) {
  std::error_code ec;
  std::vector<std::string> files;
  for (const auto& e : fs::directory_iterator(envmap_dir, ec))
    if (e.path().extension() == ".exr") files.push_back(e.path().string());
  std::sort(files.begin(), files.end());
  // Not an insert at the front while walking `files`: that reallocates under the loop (it was
  // undefined behaviour once `make envmaps` supplied courtyard.exr; lecture_demos_test).
  const auto courtyard = std::find_if(files.begin(), files.end(), [](const std::string& f) {
    return fs::path(f).filename().string().find("courtyard") != std::string::npos;
  });
  if (courtyard != files.end()) return *courtyard;
  return files.empty() ? std::string() : files.front();
}

DemoResult run_lecture_demo(const std::string& name, const std::string& out, const Lesson& lesson,
                            const std::string& root) {
  make_directories(out);
  if (name == "sh-basis") return demo_sh_basis(out);
  if (name == "envmap-orders") return demo_envmap_orders(out, root, lesson);
  if (name == "irradiance") return demo_irradiance(out, root, lesson);
  if (name == "filtering") return demo_filtering(out, root, lesson);
  if (name == "shadowing") return demo_shadowing(out, root, lesson);
  if (name == "brute-vs-prt") return demo_brute_vs_prt(out, root, lesson);
  if (name == "light-rotation") return demo_light_rotation(out, root, lesson);
  if (name == "hybrid-shadow") return demo_hybrid_shadow(out, root, lesson);
  if (name == "shadow-map-cost") return demo_shadow_map_cost(out, root, lesson);
  std::string names;
  for (const auto& d : lecture_demos()) names += std::string(names.empty() ? "" : ", ") + d.name;
  throw InputError("", "demo", "unknown demo \"" + name + "\" (" + names + ", all)");
}

void write_demo_gallery(const std::string& out, const std::vector<DemoResult>& results) {
  auto esc = [](const std::string& s) {
    std::string o;
    for (char c : s)
      o += c == '<' ? "&lt;" : c == '>' ? "&gt;" : c == '&' ? "&amp;" : std::string(1, c);
    return o;
  };
  std::string h =
      "<!doctype html><html><head><meta charset='utf-8'><title>prtlab lecture demos</title><style>"
      "body{font-family:sans-serif;max-width:1200px;margin:auto}img{margin:2px;max-width:32%}"
      "</style></head><body><h1>prtlab lecture demos</h1>\n";
  for (const auto& r : results) {
    h += "<h2 id='" + r.name + "'>" + esc(r.name) + "</h2><p>" + esc(r.caption) + "</p>\n<div>";
    for (const auto& f : r.images)
      h += "<a href='" + f + "'><img src='" + f + "' alt='" + f + "'></a>";
    if (fs::exists(out + "/" + r.name + ".gif"))
      h += "<img src='" + r.name + ".gif' alt='animation'>";
    h += "</div>\n";
  }
  write_file_atomic(out + "/index.html",
                    h + "<p>docs/lecture-demos.md explains each figure.</p></body></html>\n");
}

}  // namespace prt
