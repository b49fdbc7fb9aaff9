// prtlab/apps/demos/hybrid_demos.cpp — the two hybrid figures (hybrid_demos.h).
#include "apps/demos/hybrid_demos.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <numbers>

#include <glm/geometric.hpp>
#include <nlohmann/json.hpp>

#include "analysis/error_metrics.h"
#include "analysis/hybrid_reference.h"
#include "analysis/pixel_reference.h"
#include "apps/common/hybrid_truth.h"
#include "apps/common/vulkan_frame.h"
#include "core/error.h"
#include "core/file_io.h"
#include "image/png_io.h"
#include "lights/light_extraction.h"
#include "precompute/precompute.h"
#include "sampling/sample_set.h"
#include "scene/scene.h"
#include "transfer/light.h"
#include "transfer/transfer_solver.h"
#include "visibility/visibility.h"

namespace prt {
namespace {

constexpr int kOrder = 2, kCoeffs = 9;

/// The demos' scene: its camera view, shadowed transfer at order 2, light and truth.
struct HybridScene {
  std::string label;
  PrecomputeInputs in;
  Camera cam;
  std::unique_ptr<Visibility> vis;
  std::vector<PixelSurface> px;
  int W = 0, H = 0;
  std::vector<double> T, full;
  std::vector<glm::dvec3> truth;
};

HybridScene load_hybrid_scene(const std::string& root, const Lesson& lesson, int W) {
  HybridScene s;
  Scene scene;
  try {  // the real scene, if `make models` and `make envmaps` supplied its files
    scene = load_scene(root + "/assignments/scenes/bunny_city.json");
    s.in = load_precompute_inputs(scene, lesson);
    s.label = "real scene bunny_city (the scanned bunny under city.exr's sun)";
  } catch (const InputError& e) {
    scene = load_scene(root + "/assignments/scenes/default.json");
    s.in = load_precompute_inputs(scene, lesson);
    s.label =
        "synthetic sun scene: the default scene's ball on a floor under the procedural "
        "sky's 4-degree sun (bunny_city needs make models envmaps)";
  }
  s.cam = scene.camera;
  s.W = W;
  s.H = W * scene.camera.height / scene.camera.width;
  s.vis = std::make_unique<Visibility>(s.in.mesh);
  s.px = trace_camera(s.in.mesh, s.in.albedo, *s.vis, s.cam, s.W, s.H);
  const SampleSet set = make_sample_set(kOrder, 256, 1);
  s.T = TransferSolver(s.in.mesh, s.in.albedo, set, s.vis.get()).shadowed(lesson, false);
  s.full = compute_light(lesson, s.in.env, kOrder);
  s.truth = hybrid_truth_pixels(lesson, s.px, s.in.env, *s.vis);
  return s;
}

/// k lights: those of the scene's automatic extraction (extract_lights' default: the lights
/// holding ≥ 5% of the energy, brightest first) if it finds at most k, padded with zero-power
/// 0.5° suns up to k (they cost a shadow map like any light and add nothing); if it finds more,
/// extract_lights(count = k). And the residual's SH. (Not count = k throughout: on the default
/// sky, count = 1 takes the first compact peak, a 0.0033 sr core of the sun holding 8% of the
/// power the automatic extraction's 0.016 sr light holds.)
struct KLights {
  std::vector<ExtractedLight> lights;
  std::vector<double> residual;
  int found = 0;
};
KLights lights_for(const HybridScene& s, const Lesson& lesson, int k) {
  LightExtraction x = extract_lights(lesson, s.in.env);
  if (static_cast<int>(x.lights.size()) > k) {
    LightExtractionOptions o;
    o.count = k;
    x = extract_lights(lesson, s.in.env, o);
  }
  KLights r{x.lights, compute_light(lesson, x.residual, kOrder), static_cast<int>(x.lights.size())};
  const glm::dvec3 dirs[4] = {
      {0.4, 0.8, 0.4}, {-0.6, 0.6, 0.3}, {0.2, 0.8, -0.6}, {-0.3, 0.5, -0.7}};
  for (int j = r.found; j < k; ++j) {
    ExtractedLight l;
    l.direction = glm::normalize(dirs[j]);
    l.angular_radius = 0.5 * std::numbers::pi / 180;
    l.solid_angle = 2 * std::numbers::pi * (1 - std::cos(l.angular_radius));
    r.lights.push_back(l);  // power 0
  }
  return r;
}

/// Hit pixels away from the silhouette (all 8 neighbours hit too): where a rasterised frame and
/// the ray-cast truth see the same surface, so a GPU image's error is the shading's alone.
std::vector<PixelSurface> interior(const HybridScene& s) {
  std::vector<PixelSurface> p = s.px;
  for (int y = 0; y < s.H; ++y)
    for (int x = 0; x < s.W; ++x) {
      bool all = true;
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          const int xx = std::clamp(x + dx, 0, s.W - 1), yy = std::clamp(y + dy, 0, s.H - 1);
          all = all && s.px[static_cast<size_t>(yy) * s.W + xx].hit;
        }
      p[static_cast<size_t>(y) * s.W + x].hit = all;
    }
  return p;
}

std::vector<glm::dvec3> pixels_of(const Image& img) {
  std::vector<glm::dvec3> v(img.pixel_count());
  for (size_t i = 0; i < v.size(); ++i)
    v[i] = {img.rgb[3 * i], img.rgb[3 * i + 1], img.rgb[3 * i + 2]};
  return v;
}

/// A CPU image: shaded hit pixels over the envmap along the view ray.
Image cpu_image(const HybridScene& s, const std::vector<glm::dvec3>& shaded) {
  return view_image(s.px, shaded, s.in.env, s.cam, s.W, s.H);
}

/// Exposure (stops) mapping the truth's 99th-percentile luminance to 0.8.
double exposure_of(const std::vector<glm::dvec3>& v) {
  std::vector<double> lum;
  for (const auto& c : v) lum.push_back(0.2126 * c.r + 0.7152 * c.g + 0.0722 * c.b);
  if (lum.empty()) return 0;
  std::nth_element(lum.begin(), lum.begin() + lum.size() * 99 / 100, lum.end());
  const double p = lum[lum.size() * 99 / 100];
  return p > 0 ? std::log2(0.8 / p) : 0.0;
}

std::string num(const char* f, double a) {
  char b[64];
  std::snprintf(b, sizeof b, f, a);
  return b;
}

/// The cost plot: frame time (left axis, blue) and error (right axis, red) against k, with PRT
/// alone dashed. ms may be empty (no renderer): the error alone.
std::string cost_svg(const std::vector<double>& ms, double prt_ms, const std::vector<double>& err,
                     double prt_err) {
  const double X0 = 70, X1 = 570, Y0 = 40, Y1 = 300;
  const int n = static_cast<int>(err.size());
  const double tmax =
      ms.empty() ? 1 : 1.1 * std::max(*std::max_element(ms.begin(), ms.end()), prt_ms);
  const double emax = 1.1 * std::max(*std::max_element(err.begin(), err.end()), prt_err);
  auto xk = [&](int k) { return X0 + (X1 - X0) * k / std::max(n - 1, 1); };
  auto yt = [&](double t) { return Y1 - (Y1 - Y0) * t / tmax; };
  auto ye = [&](double e) { return Y1 - (Y1 - Y0) * e / emax; };
  std::string s =
      "<svg xmlns='http://www.w3.org/2000/svg' width='640' height='360' font-family='sans-serif' "
      "font-size='12'><rect width='640' height='360' fill='white'/>"
      "<text x='320' y='22' text-anchor='middle' font-size='14'>shadow maps cost linearly in "
      "#lights</text>";
  s += "<line x1='70' y1='300' x2='570' y2='300' stroke='black'/>"
       "<line x1='70' y1='40' x2='70' y2='300' stroke='black'/>"
       "<line x1='570' y1='40' x2='570' y2='300' stroke='black'/>";
  for (int k = 0; k < n; ++k)
    s += "<text x='" + num("%.0f", xk(k)) + "' y='318' text-anchor='middle'>" + std::to_string(k) +
         "</text>";
  s += "<text x='320' y='340' text-anchor='middle'>lights k (shadow-mapped)</text>";
  auto polyline = [&](const std::vector<double>& v, auto y, const char* colour) {
    std::string p = "<polyline fill='none' stroke='" + std::string(colour) + "' points='";
    for (int k = 0; k < static_cast<int>(v.size()); ++k)
      p += num("%.1f", xk(k)) + "," + num("%.1f", y(v[k])) + " ";
    p += "'/>";
    for (int k = 0; k < static_cast<int>(v.size()); ++k)
      p += "<circle cx='" + num("%.1f", xk(k)) + "' cy='" + num("%.1f", y(v[k])) +
           "' r='3' fill='" + colour + "'/>";
    return p;
  };
  auto hline = [&](double yv, const char* colour) {
    return "<line x1='70' x2='570' y1='" + num("%.1f", yv) + "' y2='" + num("%.1f", yv) +
           "' stroke='" + colour + "' stroke-dasharray='5,4'/>";
  };
  if (!ms.empty()) {
    s += polyline(ms, yt, "#2166ac") + hline(yt(prt_ms), "#2166ac");
    for (int i = 0; i <= 4; ++i)
      s += "<text x='64' y='" + num("%.1f", yt(tmax * i / 4) + 4) +
           "' text-anchor='end' fill='#2166ac'>" + num("%.0f", tmax * i / 4) + "</text>";
    s += "<text x='20' y='170' fill='#2166ac' transform='rotate(-90 20 170)' "
         "text-anchor='middle'>frame ms, 1280x720 (dashed: PRT alone)</text>";
  }
  s += polyline(err, ye, "#b2182b") + hline(ye(prt_err), "#b2182b");
  for (int i = 0; i <= 4; ++i)
    s += "<text x='576' y='" + num("%.1f", ye(emax * i / 4) + 4) + "' fill='#b2182b'>" +
         num("%.3f", emax * i / 4) + "</text>";
  s += "<text x='626' y='170' fill='#b2182b' transform='rotate(90 626 170)' "
       "text-anchor='middle'>relative RMS vs truth (dashed: PRT alone)</text></svg>\n";
  return s;
}

}  // namespace

DemoResult demo_hybrid_shadow(const std::string& out, const std::string& root,
                              const Lesson& lesson) {
  const HybridScene s = load_hybrid_scene(root, lesson, 192);
  const KLights k1 = lights_for(s, lesson, 1);
  const auto prt = prt_pixels(s.px, s.in.mesh, s.T, kCoeffs, s.full, kOrder);
  const auto hyb = hybrid_pixels(s.px, s.in.mesh, s.in.albedo, s.T, kCoeffs, k1.residual, kOrder,
                                 k1.lights, s.vis.get(), 16);
  const double e_prt = image_error(s.px, prt, s.truth), e_hyb = image_error(s.px, hyb, s.truth);
  const double ex = exposure_of(s.truth);
  Image img_prt = cpu_image(s, prt), img_hyb = cpu_image(s, hyb);
  std::string drawn = "CPU (shadow rays)";
  nlohmann::json j = {{"scene", s.label},   {"real_scene", s.label.rfind("real", 0) == 0},
                      {"order", kOrder},    {"lights", k1.found},
                      {"error_prt", e_prt}, {"error_hybrid", e_hyb}};
  VulkanPrtView view(s.in.mesh, s.in.env, lesson);
  view.set_prt(s.T, kCoeffs, s.full);
  const auto g_prt = view.render(s.cam, s.W, s.H, kOrder);
  view.set_lights(k1.lights, k1.residual, s.in.albedo);
  const auto g_hyb = view.render(s.cam, s.W, s.H, kOrder, glm::dmat3(1.0), HybridMode::Hybrid, 1);
  std::string gpu_note;
  if (g_prt && g_hyb) {
    img_prt = *g_prt;
    img_hyb = *g_hyb;
    drawn = "Vulkan (" + view.device_name() + ", shadow map)";
    const auto in = interior(s);
    const double gp = image_error(in, pixels_of(*g_prt), s.truth),
                 gh = image_error(in, pixels_of(*g_hyb), s.truth);
    j["error_prt_gpu_interior"] = gp;
    j["error_hybrid_gpu_interior"] = gh;
    gpu_note = "; the frames shown, away from the silhouette: PRT " + num("%.4f", gp) +
               ", hybrid " + num("%.4f", gh);
  } else {
    gpu_note = "; no Vulkan frame (" + view.reason() + ")";
  }
  write_png(out + "/hybrid_prt.png", img_prt, ex);
  write_png(out + "/hybrid_hybrid.png", img_hyb, ex);
  write_png(out + "/hybrid_truth.png", cpu_image(s, s.truth), ex);
  write_file_atomic(out + "/hybrid-shadow.json", j.dump(1));
  DemoResult r{"hybrid-shadow", "", {"hybrid_prt.png", "hybrid_hybrid.png", "hybrid_truth.png"}};
  r.caption = "One shadow from the brightest light, " + s.label +
              ", order 2: PRT alone (1st: the sun's shadow a soft blob), the hybrid = PRT of the "
              "residual + the sun as a shadow-mapped light (2nd), the truth (3rd: per-pixel brute "
              "force with visibility). Relative RMS against the truth: PRT " +
              num("%.4f", e_prt) + ", hybrid " + num("%.4f", e_hyb) + " (" +
              num("%.1f", e_prt / std::max(e_hyb, 1e-12)) + "x closer; CPU, 16 shadow rays)" +
              gpu_note + "; images drawn by: " + drawn + ".";
  return r;
}

DemoResult demo_shadow_map_cost(const std::string& out, const std::string& root,
                                const Lesson& lesson) {
  const HybridScene s = load_hybrid_scene(root, lesson, 160);
  const KLights all = lights_for(s, lesson, kMaxLights);
  std::vector<double> err;
  const double e_prt =
      image_error(s.px, prt_pixels(s.px, s.in.mesh, s.T, kCoeffs, s.full, kOrder), s.truth);
  for (int k = 0; k <= kMaxLights; ++k) {
    const KLights l = lights_for(s, lesson, k);
    err.push_back(image_error(s.px,
                              hybrid_pixels(s.px, s.in.mesh, s.in.albedo, s.T, kCoeffs, l.residual,
                                            kOrder, l.lights, s.vis.get(), 16),
                              s.truth));
  }
  // Frame times: the renderer's, every variant once a round in a rotated order (a loaded machine
  // slows them alike), medians of 3 rounds.
  VulkanPrtView view(s.in.mesh, s.in.env, lesson);
  view.set_prt(s.T, kCoeffs, s.full);
  view.set_lights(all.lights, all.residual, s.in.albedo);
  std::vector<std::vector<double>> t(kMaxLights + 2);
  for (int round = 0; round < 3 && view.available(); ++round)
    for (int i = 0; i < kMaxLights + 2; ++i) {
      const int v = (i + round) % (kMaxLights + 2);  // 0: PRT alone, 1 + k: hybrid k
      const auto f = v == 0 ? view.frame_ms(s.cam, 1280, 720, kOrder, 1)
                            : view.frame_ms(s.cam, 1280, 720, kOrder, 1, HybridMode::Hybrid, v - 1);
      if (f) t[v].push_back(*f);
    }
  auto median = [](std::vector<double> v) {
    std::sort(v.begin(), v.end());
    return v.empty() ? 0.0 : v[v.size() / 2];
  };
  std::vector<double> ms;
  const bool timed = view.available();
  double prt_ms = 0;
  if (timed) {
    prt_ms = median(t[0]);
    for (int k = 0; k <= kMaxLights; ++k) ms.push_back(median(t[k + 1]));
  }
  nlohmann::json j = {{"scene", s.label},
                      {"real_scene", s.label.rfind("real", 0) == 0},
                      {"order", kOrder},
                      {"lights_found", all.found},
                      {"error_prt", e_prt},
                      {"error_hybrid", err},
                      {"frame_ms_prt", timed ? nlohmann::json(prt_ms) : nlohmann::json(nullptr)},
                      {"frame_ms_hybrid", timed ? nlohmann::json(ms) : nlohmann::json(nullptr)},
                      {"device", timed ? view.device_name() : view.reason()},
                      {"width", 1280},
                      {"height", 720}};
  write_file_atomic(out + "/shadow-map-cost.json", j.dump(1));
  write_file_atomic(out + "/cost_vs_lights.svg", cost_svg(ms, prt_ms, err, e_prt));
  DemoResult r{"shadow-map-cost", "", {"cost_vs_lights.svg"}};
  std::string times = "no frame times (" + view.reason() + ")";
  if (timed) {
    times = "frame time at 1280x720 on " + view.device_name() + ": PRT alone " +
            num("%.0f ms", prt_ms) + ", hybrid k = 0..4:";
    for (double m : ms) times += num(" %.0f", m);
    times += num(" ms (+%.0f ms a light, the maps drawn once: nothing moves)",
                 (ms.back() - ms.front()) / kMaxLights);
  }
  std::string errs =
      "relative RMS against the truth: PRT alone " + num("%.4f", e_prt) + ", hybrid k = 0..4:";
  for (double e : err) errs += num(" %.4f", e);
  r.caption = "Shadow maps cost linearly in the number of lights, " + s.label +
              ", order 2: " + times + "; " + errs +
              " (CPU, 16 shadow rays per light). The automatic extraction finds " +
              std::to_string(all.found) +
              " light(s) worth a shadow (5% of the energy); beyond them zero-power suns, which "
              "cost a map and add nothing: only the brightest light is worth its shadow.";
  return r;
}

}  // namespace prt
