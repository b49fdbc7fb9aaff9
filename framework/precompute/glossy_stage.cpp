// prtlab/precompute/glossy_stage.cpp — plan, run and write the glossy matrices of a scene.
#include "precompute/glossy_stage.h"

#include <algorithm>
#include <chrono>
#include <memory>

#include "core/content_hash.h"
#include "core/error.h"
#include "core/file_io.h"
#include "core/npy.h"
#include "glossy/glossy_memory.h"
#include "glossy/glossy_precompute.h"
#include "sampling/sample_set.h"
#include "sh/sh.h"
#include "transfer/cache.h"
#include "visibility/visibility.h"

namespace prt {

GlossyPlan plan_glossy(std::vector<uint32_t> vertices, const PrtSettings& prt,
                       const std::string& scene_path, const std::string& order_field) {
  GlossyPlan plan;
  plan.vertices = std::move(vertices);
  if (plan.vertices.empty()) return plan;
  plan.order = prt.order;
  plan.precision = prt.glossy_precision;
  const auto has = [&](TransferMode m) {
    return std::find(prt.modes.begin(), prt.modes.end(), m) != prt.modes.end();
  };
  if (has(TransferMode::Unshadowed)) plan.modes.push_back(TransferMode::Unshadowed);
  if (has(TransferMode::Shadowed) || has(TransferMode::Interreflected))
    plan.modes.push_back(TransferMode::Shadowed);
  // Each mode's matrices are bound alone, so one mode's array is what must fit.
  plan.memory_line = format_glossy_memory(plan.vertices.size(), plan.order, plan.precision);
  check_glossy_memory(plan.vertices.size(), plan.order, plan.precision, scene_path, order_field);
  return plan;
}

GlossyPlan plan_glossy(const Scene& scene, const Mesh& mesh, const PrecomputeOptions& opt) {
  PrtSettings prt = scene.prt;
  if (opt.order) prt.order = *opt.order;
  if (opt.modes) prt.modes = *opt.modes;
  std::vector<uint32_t> vertices = glossy_vertices(mesh, glossy_material_mask(scene));
  if (!vertices.empty()) scene_lobes(scene, prt.order);  // validates every glossy material now
  return plan_glossy(std::move(vertices), prt, scene.path, opt.order ? "--order" : "/prt/order");
}

std::string glossy_cache_key(TransferMode mode, const Mesh& mesh,
                             const std::vector<uint32_t>& vertices, const PrtSettings& prt) {
  ContentHash h;
  h.add(std::string("transfer_glossy/v1")).add(std::string(to_string(mode))).add(executable_hash());
  h.add_vector(mesh.positions).add_vector(mesh.normals).add_vector(mesh.indices);
  h.add_vector(vertices);
  h.add(static_cast<int64_t>(prt.order)).add(static_cast<int64_t>(prt.samples));
  h.add(static_cast<int64_t>(prt.seed));
  return h.hex();
}

GlossyStageResult run_glossy_stage(const Mesh& mesh, const GlossyPlan& plan, const PrtSettings& prt,
                                   const PrecomputeOptions* opt, const SampleSet* shared_samples,
                                   const Visibility* shared_vis) {
  using Clock = std::chrono::steady_clock;
  GlossyStageResult r;
  r.vertices = plan.vertices;
  r.coeffs = sh_count(plan.order);
  r.precision = plan.precision;
  if (plan.empty()) return r;
  PRT_ASSERT(plan.order == prt.order, "glossy plan and diffuse pass at the same order");
  const ArrayCache cache(opt && !opt->cache_dir.empty() ? opt->cache_dir : default_cache_dir(),
                         opt != nullptr && opt->use_cache);
  const bool read_cache = cache.enabled() && !opt->force;
  const size_t vg = plan.vertices.size(), k = static_cast<size_t>(r.coeffs);
  const std::string detail = std::to_string(vg) + " glossy vertices, " +
                             (plan.precision == GlossyPrecision::F16 ? "float16" : "float32");
  std::unique_ptr<SampleSet> own_samples;  // built on the first miss only, unless shared
  std::unique_ptr<Visibility> own_vis;
  const SampleSet* samples = shared_samples;
  const Visibility* vis = shared_vis;
  for (TransferMode m : plan.modes) {
    const auto t0 = Clock::now();
    const std::string kind = std::string("transfer_glossy_") + to_string(m);
    const std::string key = glossy_cache_key(m, mesh, plan.vertices, prt);
    r.keys[kind] = key;
    NpyArray hit;
    if (read_cache && cache.load(kind, key, {vg, k, k}, &hit) && hit.type == NpyType::F32) {
      r.matrices.emplace_back(m, hit.to_f32());
      r.stages.push_back({kind, StageStatus::Cached, detail,
                          std::chrono::duration<double>(Clock::now() - t0).count()});
      continue;
    }
    if (!samples) {
      own_samples = std::make_unique<SampleSet>(
          make_sample_set(prt.order, static_cast<size_t>(prt.samples), prt.seed));
      samples = own_samples.get();
    }
    const bool shadowed = m == TransferMode::Shadowed;
    if (shadowed && !vis) {
      own_vis = std::make_unique<Visibility>(mesh);
      vis = own_vis.get();
    }
    ProgressOptions progress;  // set by name: a braced list of the first member warns
    progress.enabled = opt != nullptr && opt->progress;
    GlossyMatrices g =
        compute_glossy_matrices(mesh, plan.vertices, *samples, vis, shadowed, progress);
    cache.store(kind, key, g.data.data(), {vg, k, k});
    r.matrices.emplace_back(m, std::move(g.data));
    r.stages.push_back({kind, StageStatus::Computed, detail,
                        std::chrono::duration<double>(Clock::now() - t0).count()});
  }
  return r;
}

std::vector<GenerationFile> glossy_files(const GlossyStageResult& r) {
  std::vector<GenerationFile> files;
  if (r.vertices.empty()) return files;
  const size_t vg = r.vertices.size(), k = static_cast<size_t>(r.coeffs);
  files.push_back({"glossy_vertices.npy", [&r, vg](const std::string& path) {
                     write_npy(path, r.vertices.data(), {vg});
                   }});
  for (const auto& [mode, m] : r.matrices) {
    const std::vector<float>* data = &m;
    files.push_back({"transfer_glossy_" + std::string(to_string(mode)) + ".npy",
                     [&r, data, vg, k](const std::string& path) {
                       // float16 cannot overflow here: |M_jk| ≤ 1 by Cauchy–Schwarz
                       // (∫ |Y_j Y_k| cos ≤ 1), and the Monte Carlo estimate ≤ 4π max|Y|² ≪
                       // 65504; write_npy_f16 would say so if it did.
                       if (r.precision == GlossyPrecision::F16)
                         write_npy_f16(path, data->data(), {vg, k, k});
                       else
                         write_npy(path, data->data(), {vg, k, k});
                     }});
  }
  return files;
}

}  // namespace prt
