// prtlab/apps/report/glossy_sweep.cpp — the report's glossy section (glossy_sweep.h).
#include "apps/report/glossy_sweep.h"

#include <algorithm>
#include <cstdint>
#include <functional>
#include <vector>

#include <glm/geometric.hpp>

#include "analysis/error_metrics.h"
#include "analysis/sh_projection.h"
#include "envmap/procedural_envmap.h"
#include "glossy/glossy_memory.h"
#include "glossy/glossy_transfer.h"
#include "glossy/phong_lobe.h"
#include "sampling/sample_set.h"
#include "sh/sh.h"
#include "transfer/light.h"

namespace prt {
namespace {

using nlohmann::json;

constexpr int kMinOrder = 2, kMaxOrder = 8;
constexpr double kAlbedo = 0.6;        // scenes/glossy.json's glossy material
const glm::dvec3 kEye(0.0, 0.8, 4.5);  // glossy.json's camera, sphere at the origin
constexpr uint64_t kSeed = 1;

// Normals of the sphere vertices (p = n on the unit sphere): the Fibonacci points that face the
// eye (n·ω_o > 0.3, away from grazing), so R sweeps the studio's lights and its dark walls.
std::vector<glm::dvec3> sphere_normals() {
  std::vector<glm::dvec3> out;
  for (const glm::dvec3& n : fibonacci_sphere(40))
    if (glm::dot(n, glm::normalize(kEye - n)) > 0.3) out.push_back(n);
  return out;
}

// |got − ref| / |scale| on RGB. scale is the TRUE radiance at the vertex for both metrics: the
// order-N integrand can ring to ≈ 0 at a vertex, and dividing by it would blow up.
double rel_rgb(const glm::dvec3& got, const glm::dvec3& ref, const glm::dvec3& scale) {
  const double d = glm::length(scale);
  return glm::length(got - ref) / (d > 0 ? d : 1.0);
}

// L_N(ω) = Σ_{k < K} L_k Y_k(ω): the order-N light as a radiance function.
RadianceFn truncated_light(const std::vector<double>& light, int order) {
  return [light, order](const glm::dvec3& w) {
    std::vector<double> y(static_cast<size_t>(sh_count(order)));
    eval_sh(order, w, y.data());
    glm::dvec3 r(0.0);
    for (size_t k = 0; k < y.size(); ++k)
      r += y[k] * glm::dvec3(light[3 * k], light[3 * k + 1], light[3 * k + 2]);
    return r;
  };
}

// The machine is shared: the least of `batches` batches of `reps` calls, per call (the
// smallest time is the one least disturbed by other processes).
double min_seconds_per_call(const std::function<void()>& fn, int batches, int reps) {
  double best = 1e30;
  for (int b = 0; b < batches; ++b) {
    Stopwatch sw;
    for (int r = 0; r < reps; ++r) fn();
    best = std::min(best, sw.seconds() / reps);
  }
  return best;
}

json memory_table() {
  json rows = json::array();
  for (int order = 1; order <= kMaxOrder; ++order) {
    const uint64_t f32 = glossy_matrix_bytes(1, order, GlossyPrecision::F32);
    const uint64_t f16 = glossy_matrix_bytes(1, order, GlossyPrecision::F16);
    rows.push_back({{"order", order},
                    {"coeffs", sh_count(order)},
                    {"bytes_per_vertex_f32", f32},
                    {"bytes_per_vertex_f16", f16},
                    {"max_vertices_f32", kLavapipeMaxStorageBufferRange / f32},
                    {"max_vertices_f16", kLavapipeMaxStorageBufferRange / f16}});
  }
  return {{"limit_bytes", kLavapipeMaxStorageBufferRange},
          {"limit_note", "lavapipe maxStorageBufferRange (all matrices are one storage buffer)"},
          {"rows", rows}};
}

}  // namespace

json sweep_glossy(const Lesson& lesson, const SweepOptions& opt) {
  const int res = opt.quick ? 16 : 32;
  const size_t samples = opt.quick ? 4096 : 65536;
  const std::vector<double> exponents =
      opt.quick ? std::vector<double>{12.0} : std::vector<double>{8.0, 12.0, 32.0, 128.0};
  const EnvMap env = make_procedural_envmap("studio", res, {});
  const std::vector<double> light = compute_light(lesson, env, kMaxOrder);  // [k*3 + c]
  const std::vector<glm::dvec3> normals = sphere_normals();

  // Per order: one M per vertex from that order's own sample set (the real precompute), timed.
  struct OrderData {
    std::vector<std::vector<float>> M;  // per vertex, K×K
    double precompute_s_per_vertex = 0;
    EnvMap light_n;  // L_N baked to the same texels
  };
  std::vector<OrderData> per_order;
  for (int order = kMinOrder; order <= kMaxOrder; ++order) {
    const int K = sh_count(order);
    const SampleSet ss = make_sample_set(order, samples, kSeed);
    OrderData od{{},
                 0.0,
                 bake_envmap(truncated_light(light, order), env.layout(), res, 1,
                             "report:studio-truncated")};
    std::vector<double> Md(static_cast<size_t>(K) * K);
    std::vector<double> seconds;
    for (const glm::dvec3& n : normals) {
      TransferVertex v;
      v.position = n;
      v.normal = n;
      Stopwatch sw;
      glossy_matrix_unshadowed(v, ss, Md.data());
      seconds.push_back(sw.seconds());
      od.M.emplace_back(Md.begin(), Md.end());
    }
    od.precompute_s_per_vertex = *std::min_element(seconds.begin(), seconds.end());
    per_order.push_back(std::move(od));
  }

  json points = json::array();
  for (const double s : exponents) {
    const auto true_lobe = [s](double t) { return eval_phong_lobe(kAlbedo, s, t); };
    std::vector<glm::dvec3> truth;
    for (const glm::dvec3& n : normals)
      truth.push_back(brute_force_glossy(env, true_lobe, n,
                                         reflect_view(n, glm::normalize(kEye - n)), nullptr, n));
    for (int order = kMinOrder; order <= kMaxOrder; ++order) {
      const OrderData& od = per_order[static_cast<size_t>(order - kMinOrder)];
      const GlossyLobe lobe = make_phong_lobe(kAlbedo, s, order);
      const auto lobe_n = [&lobe](double t) { return eval_lobe_truncated(lobe, t); };
      double tot_mean = 0, tot_max = 0, mc_mean = 0, mc_max = 0, apply_s = 0;
      for (size_t i = 0; i < normals.size(); ++i) {
        const glm::dvec3 n = normals[i], view = glm::normalize(kEye - n);
        glm::dvec3 b(0.0);
        apply_s += min_seconds_per_call(
            [&] {  // µs per call: 3 batches of 100
              b = glossy_radiance(lobe, lesson.glossy_apply, od.M[i].data(), sh_count(order), order,
                                  light.data(), n, view);
            },
            3, 100);
        const glm::dvec3 exact_n =
            brute_force_glossy(od.light_n, lobe_n, n, reflect_view(n, view), nullptr, n);
        const double et = rel_rgb(b, truth[i], truth[i]), em = rel_rgb(b, exact_n, truth[i]);
        tot_mean += et / double(normals.size());
        mc_mean += em / double(normals.size());
        tot_max = std::max(tot_max, et);
        mc_max = std::max(mc_max, em);
      }
      points.push_back({{"exponent", s},
                        {"order", order},
                        {"coeffs", sh_count(order)},
                        {"error_total_mean", tot_mean},
                        {"error_total_max", tot_max},
                        {"error_mc_mean", mc_mean},
                        {"error_mc_max", mc_max},
                        {"precompute_seconds_per_vertex", od.precompute_s_per_vertex},
                        {"apply_seconds_per_vertex", apply_s / double(normals.size())}});
    }
  }
  return {
      {"scene", "unit glossy sphere (convex, unshadowed) under glossy.json's studio map"},
      {"envmap", {{"name", "studio"}, {"layout", "cubemap"}, {"resolution", res}}},
      {"albedo", kAlbedo},
      {"samples", samples},
      {"vertices", normals.size()},
      {"threads", 1},
      {"timing", "least over the vertices (precompute) / over 3 batches of 100 calls (M·l + lobe)"},
      {"metric", "|B - B_ref| / |B_true| (RGB), mean and max over the vertices"},
      {"points", points},
      {"memory", memory_table()}};
}

}  // namespace prt
