// prtlab/apps/report/report_sweeps.cpp — section (a) of the report: SH + envmaps only.
#include "apps/report/report_sweeps.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <numbers>
#include <stdexcept>

#include <glm/geometric.hpp>

#include "analysis/analytic_envmap.h"
#include "analysis/error_metrics.h"
#include "analysis/irradiance_compare.h"
#include "analysis/ringing.h"
#include "analysis/sh_projection.h"
#include "envmap/envmap_convert.h"
#include "envmap/exr_io.h"
#include "sh/sh.h"
#include "sh/sh_window.h"
#include "transfer/light.h"

namespace prt {
namespace {

using nlohmann::json;

/// Channel 0 of an interleaved-RGB coefficient array.
std::vector<double> channel0(const std::vector<double>& rgb) {
  std::vector<double> c(rgb.size() / 3);
  for (size_t k = 0; k < c.size(); ++k) c[k] = rgb[k * 3];
  return c;
}

json fit_json(const std::vector<double>& x, const std::vector<double>& y) {
  const PowerLawFit f = fit_power_law(x, y);
  return {{"slope", f.slope}, {"intercept", f.intercept}};
}

const char* layout_name(EnvLayout l) { return l == EnvLayout::Cubemap ? "cubemap" : "latlong"; }

}  // namespace

json sweep_quadrature(const Lesson& lesson, const SweepOptions& opt) {
  constexpr int kOrder = 4;  // bands 0..4: band-limited light is exact there, vMF is not
  const std::vector<int> res = opt.quick ? std::vector<int>{4, 8, 16, 32, 64}
                                         : std::vector<int>{4, 8, 16, 32, 64, 128, 256, 512};
  json out = {{"order", kOrder},
              {"metric", "relative RMS of the (order+1)^2 coefficients vs closed form"},
              {"series", json::array()}};
  const BandLimitedLight bl;
  const VmfLight vmf;
  struct Light {
    const char* name;
    RadianceFn fn;
    std::vector<double> exact;
  };
  const Light lights[] = {{"band-limited", bl.radiance(), bl.coeffs(kOrder)},
                          {"vmf", vmf.radiance(), vmf.coeffs(kOrder)}};
  for (const Light& L : lights)
    for (EnvLayout layout : {EnvLayout::Cubemap, EnvLayout::LatLong}) {
      json s = {{"light", L.name}, {"layout", layout_name(layout)}, {"points", json::array()}};
      std::vector<double> xs, ys;
      for (int r : res) {
        const EnvMap env = sample_envmap_at_centres(L.fn, layout, r, L.name);
        Stopwatch sw;
        const auto c = channel0(compute_light(lesson, env, kOrder));
        const double t = sw.seconds();
        const double err = relative_rms_error(c, L.exact);
        s["points"].push_back(
            {{"res", r}, {"texels", env.texel_count()}, {"error", err}, {"seconds", t}});
        xs.push_back(r), ys.push_back(err);
      }
      s["fit_vs_res"] = fit_json(xs, ys);
      out["series"].push_back(s);
    }
  return out;
}

json sweep_monte_carlo(const SweepOptions& opt) {
  constexpr int kOrder = 4;
  const int seeds = opt.quick ? 4 : 16;
  std::vector<size_t> ns;
  for (size_t n = 16; n <= (opt.quick ? 4096u : 65536u); n *= 4) ns.push_back(n);
  const VmfLight vmf;
  const RadianceFn fn = vmf.radiance();
  const std::vector<double> exact = vmf.coeffs(kOrder);
  json out = {{"order", kOrder},
              {"seeds", seeds},
              {"metric", "relative RMS of the coefficients vs closed form, RMS over seeds"},
              {"series", json::array()}};
  for (MonteCarloKind kind : {MonteCarloKind::Plain, MonteCarloKind::Stratified}) {
    json s = {{"kind", kind == MonteCarloKind::Plain ? "plain" : "stratified"},
              {"points", json::array()}};
    std::vector<double> xs, ys;
    for (size_t n : ns) {
      double sq = 0;
      Stopwatch sw;
      for (int seed = 1; seed <= seeds; ++seed) {
        const double e =
            relative_rms_error(channel0(project_function_mc(fn, kOrder, n, seed, kind)), exact);
        sq += e * e;
      }
      const double t = sw.seconds() / seeds;
      const double err = std::sqrt(sq / seeds);
      s["points"].push_back({{"samples", n}, {"error", err}, {"seconds", t}});
      xs.push_back(static_cast<double>(n)), ys.push_back(err);
    }
    s["fit_vs_samples"] = fit_json(xs, ys);
    out["series"].push_back(s);
  }
  return out;
}

json sweep_irradiance(const Lesson& lesson, const std::vector<NamedEnvMap>& maps,
                      const SweepOptions& opt) {
  constexpr int kMaxOrder = 4;
  const auto normals = fibonacci_sphere(opt.quick ? 128 : 400);
  json out = {{"normals", normals.size()},
              {"metric", "relative RMS of luminance irradiance over the normals vs brute force"},
              {"maps", json::array()}};
  for (const NamedEnvMap& m : maps) {
    Stopwatch sw;
    const auto exact = exact_irradiance(m.map, normals);
    const double t_exact = sw.seconds();
    Stopwatch sw2;
    const auto light = compute_light(lesson, m.map, kMaxOrder);
    const double t_proj = sw2.seconds();
    const auto errs = irradiance_errors(light, kMaxOrder, exact, normals, kMaxOrder);
    json j = {{"name", m.name},
              {"kind", m.kind},
              {"texels", m.map.texel_count()},
              {"width", m.map.width()},
              {"height", m.map.height()},
              {"layout", layout_name(m.map.layout())},
              {"seconds_exact", t_exact},
              {"seconds_projection", t_proj},
              {"orders", json::array()}};
    for (const auto& e : errs)
      j["orders"].push_back({{"order", e.order},
                             {"rel_rms", e.rel_rms},
                             {"max_rel", e.max_rel},
                             {"min_irradiance", e.min_irradiance}});
    // Order-2 ringing on this map: luminance coefficients, min over a dense set, deringed.
    std::vector<double> lum(9);
    for (size_t k = 0; k < 9; ++k)
      lum[k] = luminance({light[k * 3], light[k * 3 + 1], light[k * 3 + 2]});
    const auto dirs = fibonacci_sphere(2000);
    const auto E2 = to_irradiance(lum, 2);
    const double h = dering_hann_width(E2, 2, dirs);
    j["order2_min_irradiance"] = min_over_directions(E2, 2, dirs);
    j["order2_mean_irradiance"] = E2[0] * std::sqrt(1.0 / (4.0 * std::numbers::pi));
    j["dering_hann_width"] = h;
    out["maps"].push_back(j);
  }
  return out;
}

json sweep_ringing(const SweepOptions& opt) {
  constexpr int kOrder = 2;
  const glm::dvec3 sun = glm::normalize(glm::dvec3(0.3, 0.9, 0.2));
  auto dirs = fibonacci_sphere(opt.quick ? 1000 : 4000);
  dirs.push_back(-sun);
  // Exact irradiance of the sky + sun for the error cost.
  const std::vector<double> ratios =
      opt.quick ? std::vector<double>{1, 10, 25, 100, 1e4, 1e6}
                : std::vector<double>{1, 3, 10, 20, 25, 30, 100, 1e3, 1e4, 1e5, 1e6};
  struct Win {
    const char* name;
    ShWindow kind;
    double param;  ///< < 0: Sloan's deringing (width found per light)
  };
  const Win wins[] = {
      {"none", ShWindow::None, 0},
      {"hann", ShWindow::Hann, default_sh_window_param(ShWindow::Hann, kOrder)},
      {"lanczos", ShWindow::Lanczos, default_sh_window_param(ShWindow::Lanczos, kOrder)},
      {"pbrt", ShWindow::Regularized, default_sh_window_param(ShWindow::Regularized, kOrder)},
      {"sloan-dering", ShWindow::Hann, -1}};
  json out = {{"order", kOrder},
              {"sun_dir", {sun.x, sun.y, sun.z}},
              {"sky", 1.0},
              {"metric",
               "min values relative to the exact peak irradiance pi*s + P; error = relative RMS "
               "irradiance vs exact over the directions"},
              {"points", json::array()}};
  for (double r : ratios) {
    const double P = r * std::numbers::pi;  // sun irradiance at normal incidence, sky radiance 1
    const auto L = sun_sky_coeffs(kOrder, 1.0, P, sun);
    const auto E = to_irradiance(L, kOrder);
    std::vector<double> exact(dirs.size());
    for (size_t i = 0; i < dirs.size(); ++i)
      exact[i] = std::numbers::pi + P * std::max(0.0, glm::dot(dirs[i], sun));
    const double peak = std::numbers::pi + P;
    json p = {{"ratio", r}, {"windows", json::array()}};
    for (const Win& w : wins) {
      Stopwatch sw;
      const double hw_irr = w.param < 0 ? dering_hann_width(E, kOrder, dirs) : w.param;
      const double hw_rad = w.param < 0 ? dering_hann_width(L, kOrder, dirs) : w.param;
      const auto Ew = windowed(E, kOrder, w.kind, hw_irr);
      const auto Lw = windowed(L, kOrder, w.kind, hw_rad);
      std::vector<double> approx(dirs.size());
      for (size_t i = 0; i < dirs.size(); ++i) approx[i] = eval_sh_sum(kOrder, Ew.data(), dirs[i]);
      p["windows"].push_back({{"window", w.name},
                              {"param_irradiance", hw_irr},
                              {"param_radiance", hw_rad},
                              {"min_radiance_rel", min_over_directions(Lw, kOrder, dirs) / peak},
                              {"min_irradiance_rel", min_over_directions(Ew, kOrder, dirs) / peak},
                              {"irradiance_error", relative_rms_error(approx, exact)},
                              {"seconds", sw.seconds()}});
    }
    out["points"].push_back(p);
  }
  return out;
}

json sweep_precision(const Lesson& lesson, const SweepOptions& opt) {
  constexpr int kOrder = 2;
  if (!lesson.project_light_float32 || !lesson.project_light_exact)
    throw std::runtime_error(
        "the accumulation study needs the reference's instructor-only Part 1 "
        "variants (run prtlab-ref report in the instructor repository)");
  auto project = [](const auto& fn, const EnvMap& env, int order) {
    std::vector<double> out(static_cast<size_t>(sh_count(order)) * 3, 0.0);
    fn(env, order, out.data());
    return out;
  };
  const int res = opt.quick ? 128 : 512;
  json out = {{"order", kOrder},
              {"res", res},
              {"metric", "relative RMS of the coefficients vs a Kahan long-double sum"},
              {"points", json::array()}};
  for (double range : {1e3, 1e4, 1e5, 1e6}) {
    // Sky of radiance 1 everywhere, plus a 4×4-texel sun of radiance `range` on face +Y.
    std::array<std::vector<float>, 6> faces;
    for (auto& f : faces) f.assign(static_cast<size_t>(res) * res * 3, 1.0f);
    for (int y = res / 3; y < res / 3 + 4; ++y)
      for (int x = res / 2; x < res / 2 + 4; ++x)
        for (int c = 0; c < 3; ++c)
          faces[2][(static_cast<size_t>(y) * res + x) * 3 + c] = static_cast<float>(range);
    const EnvMap env = EnvMap::cubemap(res, faces, "analytic:sky+sun");
    const auto ref = project(lesson.project_light_exact, env, kOrder);
    Stopwatch swf;
    const auto f = project(lesson.project_light_float32, env, kOrder);
    const double tf = swf.seconds();
    Stopwatch swd;
    const auto d = compute_light(lesson, env, kOrder);
    const double td = swd.seconds();
    out["points"].push_back(
        {{"dynamic_range", range},
         {"texels", env.texel_count()},
         {"float_error", relative_rms_error(f, ref)},
         {"double_error", relative_rms_error(d, ref)},
         {"float_max_rel_L00",
          max_abs_difference(f.data(), ref.data(), f.size()) / std::abs(ref[0])},
         {"seconds_float", tf},
         {"seconds_double", td}});
  }
  return out;
}

std::vector<NamedEnvMap> report_envmaps(const std::string& repo_root, const SweepOptions& opt,
                                        std::string* note) {
  std::vector<NamedEnvMap> maps;
  const int res = opt.quick ? 32 : 64;
  maps.push_back(
      {"sky (procedural)", "procedural",
       make_procedural_envmap("sky", res, {{"sun_intensity", 300}, {"sun_radius_deg", 4}})});
  maps.push_back({"studio (procedural)", "procedural", make_procedural_envmap("studio", res, {})});
  const VmfLight vmf;
  maps.push_back({"vmf lobe (analytic)", "procedural",
                  sample_envmap_at_centres(vmf.radiance(), EnvLayout::Cubemap, res, "vmf")});
  namespace fs = std::filesystem;
  std::vector<std::string> files;
  const fs::path dir = fs::path(repo_root) / "assets" / "envmaps";
  std::error_code ec;
  if (fs::is_directory(dir, ec))
    for (const auto& e : fs::directory_iterator(dir, ec))
      if (e.path().extension() == ".exr") files.push_back(e.path().string());
  std::sort(files.begin(), files.end());
  if (opt.quick && files.size() > 2) files.resize(2);
  if (files.empty()) {
    *note =
        "no real HDR envmap found under assets/envmaps/ (run `make envmaps`); procedural maps only";
  } else {
    *note = std::to_string(files.size()) + " real HDR envmap(s) from assets/envmaps/";
  }
  for (const auto& f : files) {
    EnvMap m = load_envmap(f);
    if (opt.quick) m = resample_to_latlong(m, 256, 128, 4);
    maps.push_back({fs::path(f).stem().string() + " (EXR)", "exr", std::move(m)});
  }
  return maps;
}

}  // namespace prt
