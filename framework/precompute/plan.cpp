#include "precompute/plan.h"

#include <algorithm>
#include <memory>

#include "core/content_hash.h"
#include "core/error.h"
#include "core/limits.h"
#include "core/npy.h"
#include "core/parallel.h"
#include "glossy/glossy_memory.h"
#include "lights/light_extraction.h"
#include "sh/sh.h"
#include "transfer/cache.h"

namespace prt {
namespace {

/// The canonical order (unshadowed, shadowed, interreflected), no duplicates.
std::vector<TransferMode> canonical(std::vector<TransferMode> modes) {
  std::sort(modes.begin(), modes.end());
  modes.erase(std::unique(modes.begin(), modes.end()), modes.end());
  return modes;
}

bool contains(const std::vector<TransferMode>& m, TransferMode x) {
  return std::find(m.begin(), m.end(), x) != m.end();
}

std::string kind_of(TransferMode m) { return std::string("transfer_") + to_string(m); }

}  // namespace

const char* to_string(StageStatus s) {
  switch (s) {
    case StageStatus::Computed:
      return "computed";
    case StageStatus::Cached:
      return "cached";
    case StageStatus::Input:
      return "input";
    case StageStatus::Skipped:
      return "skipped";
  }
  return "?";
}

bool Plan::need_visibility() const {
  if (trace) return true;
  return std::find(glossy_compute.begin(), glossy_compute.end(), TransferMode::Shadowed) !=
         glossy_compute.end();
}

StageRecord* Plan::stage(const std::string& name) {
  for (auto& s : stages)
    if (s.name == name) return &s;
  return nullptr;
}

const StageRecord* Plan::stage(const std::string& name) const {
  return const_cast<Plan*>(this)->stage(name);
}

Plan plan_precompute(const PrecomputeInputs& in, const PrecomputeOptions& opt) {
  Plan p;
  PrtSettings prt = in.prt;
  if (opt.modes) prt.modes = *opt.modes;
  if (opt.order) prt.order = *opt.order;
  if (opt.samples) prt.samples = *opt.samples;
  if (opt.bounces) prt.bounces = *opt.bounces;
  if (opt.seed) prt.seed = *opt.seed;
  prt.modes = canonical(prt.modes);
  PRT_ASSERT(!prt.modes.empty(), "at least one mode");
  PRT_ASSERT(prt.order >= 0 && prt.samples >= 1 && prt.bounces >= 0, "validated settings");
  p.coeffs = sh_count(prt.order);
  p.vertices = in.mesh.vertex_count();
  const size_t nv = p.vertices, nc = static_cast<size_t>(p.coeffs);
  // Sizes the settings decide, before anything of that size is allocated (core/limits.h).
  check_array_bytes(uint64_t(prt.samples), nc, sizeof(double), in.scene_path, "/prt/samples",
                    "the sample set's SH table (samples x coefficients)");
  check_array_bytes(nv, nc, sizeof(double), in.scene_path, "/prt/order",
                    "one mode's transfer (vertices x coefficients)");
  if (contains(prt.modes, TransferMode::Interreflected))
    check_array_bytes(nv, uint64_t(prt.samples) / 2 + 1, 16, in.scene_path, "/prt/samples",
                      "interreflection hit records (vertices x samples above the horizon)");
  const ArrayCache cache(opt.cache_dir.empty() ? default_cache_dir() : opt.cache_dir,
                         opt.use_cache);
  const bool read_cache = opt.use_cache && !opt.force;
  const std::string& ref = opt.inputs_from;
  const std::string lesson_extra = "lesson=" + in.lesson.name + ";" + in.lesson.identity;
  p.keys["executable"] = executable_hash();
  auto add = [&](std::string name, StageStatus status, std::string reason) {
    p.stages.push_back({std::move(name), status, std::move(reason), 0.0, false});
  };

  // ---- light --------------------------------------------------------------------------------
  const std::string light_key = light_cache_key(in.env, prt.order, lesson_extra);
  p.keys["light"] = light_key;
  if (!ref.empty()) {
    p.light_input = true;
    add("light", StageStatus::Input, "read from " + ref + "/light.npy (--inputs-from)");
  } else if (read_cache && cache.has("light", light_key, {nc, 3})) {
    p.light_cached = true;
    add("light", StageStatus::Cached, "");
  } else {
    add("light", StageStatus::Computed, "");
  }

  // ---- lights (the hybrid, docs/hybrid.md): extracted on every run, not cached (0.3-0.7 s on a
  // 1024x512 map); the residual goes through the same lesson part as the light ----------------
  if (opt.lights) prt.lights = *opt.lights;
  PRT_ASSERT(prt.lights >= -1 && prt.lights <= kMaxLights, "validated light count");
  if (prt.lights == 0)
    add("lights", StageStatus::Skipped, "no lights asked for (prt.lights = 0): plain PRT");
  else if (!ref.empty())
    add("lights", StageStatus::Skipped, "--inputs-from: the transfer is graded on the full light");
  else if (prt.lights > 0)
    add("lights", StageStatus::Computed, std::to_string(prt.lights) + " asked for");
  else
    add("lights", StageStatus::Computed,
        "auto: lights with at least " +
            std::to_string(static_cast<int>(prt.light_threshold * 100 + 0.5)) +
            "% of the map's energy");

  // ---- which transfer modes are served by the cache, which are computed ----------------------
  const bool want_ir = contains(prt.modes, TransferMode::Interreflected);
  const bool want_sh = contains(prt.modes, TransferMode::Shadowed);
  p.bounce0_input = want_ir && !ref.empty() && !want_sh;
  std::string bounce0_hash;  // the content of an --inputs-from bounce-0 file keys interreflected
  if (p.bounce0_input) {
    const std::string path = ref + "/transfer_shadowed.npy";
    const NpyArray a = read_npy_checked(path, {static_cast<long>(nv), static_cast<long>(nc)});
    bounce0_hash = ContentHash().add_bytes(a.bytes.data(), a.bytes.size()).hex();
  }
  for (TransferMode m : prt.modes) {
    std::string extra = lesson_extra;
    if (m == TransferMode::Interreflected)
      extra += ";bounces=" + std::to_string(prt.bounces) + ";bounce0=" + bounce0_hash;
    const std::string key = transfer_cache_key(m, in.mesh, in.albedo, prt, extra);
    p.keys[kind_of(m)] = key;
    (read_cache && cache.has(kind_of(m), key, {nv, nc}) ? p.cached : p.compute).push_back(m);
  }
  const bool ir = contains(p.compute, TransferMode::Interreflected);
  p.bounce0_cached = ir && !p.bounce0_input && contains(p.cached, TransferMode::Shadowed);
  p.trace = ir || contains(p.compute, TransferMode::Shadowed);

  // ---- glossy (planned here, so that its memory check comes before any work) -----------------
  p.glossy =
      plan_glossy(in.glossy_vertices, prt, in.scene_path, opt.order ? "--order" : "/prt/order");
  const std::string glossy_detail =
      std::to_string(p.glossy.vertices.size()) + " glossy vertices, " +
      (p.glossy.precision == GlossyPrecision::F16 ? "float16" : "float32");
  for (TransferMode m : p.glossy.modes) {
    const std::string kind = "transfer_glossy_" + std::string(to_string(m));
    const std::string key = glossy_cache_key(m, in.mesh, p.glossy.vertices, prt);
    p.keys[kind] = key;
    const size_t vg = p.glossy.vertices.size();
    (read_cache && cache.has(kind, key, {vg, nc, nc}) ? p.glossy_cached : p.glossy_compute)
        .push_back(m);
  }

  // ---- the stages, in pipeline order ----------------------------------------------------------
  if (p.need_samples())
    add("samples", StageStatus::Computed, "");
  else
    add("samples", StageStatus::Skipped, "every requested mode was cached");
  if (p.need_visibility()) {
    add("visibility", StageStatus::Computed,
        "Embree BVH over " + std::to_string(in.mesh.triangle_count()) + " triangles");
  } else {
    bool any_vis = !p.glossy.modes.empty() && contains(p.glossy.modes, TransferMode::Shadowed);
    for (TransferMode m : prt.modes) any_vis = any_vis || mode_needs_visibility(m);
    add("visibility", StageStatus::Skipped,
        any_vis ? "the modes that shoot rays were cached" : "no requested mode shoots rays");
  }
  auto mode_stage = [&](TransferMode m, const std::string& computed_reason) {
    if (!contains(prt.modes, m)) return add(kind_of(m), StageStatus::Skipped, "not requested");
    if (contains(p.cached, m)) return add(kind_of(m), StageStatus::Cached, "");
    add(kind_of(m), StageStatus::Computed, computed_reason);
  };
  mode_stage(TransferMode::Unshadowed, "");
  if (want_sh) {
    mode_stage(TransferMode::Shadowed, "");
    if (p.bounce0_cached)
      p.stage("transfer_shadowed")->reason =
          "its rays traced again for the hit records of interreflected";
  } else if (p.bounce0_input) {
    add("transfer_shadowed", StageStatus::Input,
        "bounce 0 read from " + ref + "/transfer_shadowed.npy (--inputs-from)");
  } else if (ir) {
    add("transfer_shadowed", StageStatus::Computed, "bounce 0 of interreflected");
  } else {
    add("transfer_shadowed", StageStatus::Skipped, "not requested");
  }
  if (ir)
    for (int b = 1; b <= prt.bounces; ++b)
      add("bounce_" + std::to_string(b), StageStatus::Computed, "");
  mode_stage(TransferMode::Interreflected,
             "shadowed + " + std::to_string(prt.bounces) + " bounce(s)");
  if (p.glossy.empty()) {
    add("transfer_glossy", StageStatus::Skipped, "no glossy materials in the scene");
  } else {
    for (TransferMode m : p.glossy.modes)
      add("transfer_glossy_" + std::string(to_string(m)),
          contains(p.glossy_cached, m) ? StageStatus::Cached : StageStatus::Computed,
          glossy_detail);
  }
  // ---- memory (memory_plan.h): printed before any work, like the glossy check ----------------
  MemoryInputs mem;
  mem.vertices = nv;
  mem.triangles = in.mesh.triangle_count();
  mem.coeffs = p.coeffs;
  mem.samples = p.need_samples() ? static_cast<size_t>(prt.samples) : 0;
  mem.threads = num_threads();
  mem.trace = p.need_visibility();
  mem.hits = ir;
  mem.double_arrays = ir ? 3 : (p.compute.empty() ? 0 : 1);
  mem.float_arrays = static_cast<int>(p.compute.size() + p.cached.size());
  for (size_t i = 0; i < p.glossy_compute.size() + p.glossy_cached.size(); ++i)
    mem.glossy_bytes +=
        glossy_matrix_bytes(p.glossy.vertices.size(), prt.order, GlossyPrecision::F32);
  p.memory = plan_memory(mem, opt.memory_budget, opt.scratch_dir, in.scene_path);
  p.prt = prt;
  return p;
}

}  // namespace prt
