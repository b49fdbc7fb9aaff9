// The precompute driver (precompute/precompute.h): runs a plan's stages, writes meta.json.
// Long on purpose: run_plan runs every stage of plan.h in order against one cache and one
// record list, and meta() writes those records; the lights stage's array form sits here
// until something else reads it. (run_plan, ~200 lines, could become one function a stage.)
#include "precompute/precompute.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>
#include <numbers>

#include <glm/geometric.hpp>

#include "core/error.h"
#include "core/limits.h"
#include "core/npy.h"
#include "core/todo.h"
#include "glossy/glossy_precompute.h"
#include "precompute/glossy_stage.h"
#include "precompute/memory_plan.h"
#include "precompute/plan.h"
#include "precompute/replay_lesson.h"
#include "prtdir/prt_dir.h"
#include "sampling/sample_set.h"
#include "transfer/cache.h"
#include "transfer/light.h"
#include "transfer/transfer_solver.h"
#include "visibility/visibility.h"

namespace prt {
namespace {

using Clock = std::chrono::steady_clock;
double since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

std::vector<float> to_f32(const std::vector<double>& v) { return {v.begin(), v.end()}; }

bool contains(const std::vector<TransferMode>& m, TransferMode x) {
  return std::find(m.begin(), m.end(), x) != m.end();
}

std::string kind_of(TransferMode m) { return std::string("transfer_") + to_string(m); }

std::string join_lines(const std::vector<std::string>& lines) {
  std::string out;
  for (const auto& l : lines) out += l + "\n";
  return out;
}

/// Runs one stage's work and notes whether a part it called was still a TODO: the warnings it
/// printed (for the cache note) and a reason that says so (the stage table must not present a
/// stub's zeros as a result).
class TodoWatch {
 public:
  TodoWatch() : mark_(todo_mark()) {}
  std::vector<std::string> new_messages() const { return todo_messages_since(mark_); }
  void mark(StageRecord* r, const std::vector<std::string>& messages) const {
    if (messages.empty()) return;
    r->todo = true;
    const std::string what =
        "a part is still a TODO: its placeholder (zeros) stands in for the result";
    r->reason = r->reason.empty() ? what : r->reason + "; " + what;
  }

 private:
  unsigned long long mark_;
};

/// A cached result computed through a TODO repeats its warnings and says so in its stage.
void replay_note(const ArrayCache& cache, const std::string& kind, const std::string& key,
                 StageRecord* r) {
  const std::string note = cache.load_note(kind, key);
  if (note.empty()) return;
  std::vector<std::string> lines;
  for (size_t b = 0, e; b < note.size(); b = e + 1) {
    e = note.find('\n', b);
    if (e == std::string::npos) e = note.size();
    if (e > b) lines.push_back(note.substr(b, e - b));
  }
  for (const auto& l : lines) todo_replay(l);
  TodoWatch().mark(r, lines);
}

}  // namespace

PrecomputeInputs load_precompute_inputs(const Scene& scene, Lesson lesson) {
  PrecomputeInputs in;
  in.lesson = std::move(lesson);
  in.mesh = build_scene_mesh(scene);
  in.albedo = vertex_albedo(scene, in.mesh);
  in.env = build_scene_envmap(scene);
  in.prt = scene.prt;
  in.glossy_vertices = glossy_vertices(in.mesh, glossy_material_mask(scene));
  if (!in.glossy_vertices.empty()) scene_lobes(scene, scene.prt.order);  // validates each lobe
  in.scene_path = scene.path;
  return in;
}

const StageRecord* PrecomputeResult::stage(const std::string& name) const {
  for (const auto& s : stages)
    if (s.name == name) return &s;
  return nullptr;
}

PrecomputeResult run_precompute(const PrecomputeInputs& in, const PrecomputeOptions& opt) {
  return run_plan(in, opt, plan_precompute(in, opt));
}

PrecomputeResult run_plan(const PrecomputeInputs& in, const PrecomputeOptions& opt, Plan plan) {
  PrecomputeResult res;
  PrtSettings prt = plan.prt;
  const size_t nv = plan.vertices, nc = static_cast<size_t>(plan.coeffs);
  res.coeffs = plan.coeffs;
  res.vertices = nv;
  res.lesson = in.lesson.name;
  res.keys = plan.keys;
  const ArrayCache cache(opt.cache_dir.empty() ? default_cache_dir() : opt.cache_dir,
                         opt.use_cache);
  auto key_of = [&](const std::string& kind) { return plan.keys[kind].get<std::string>(); };
  // Stores a computed result with the TODO warnings it was made through (none: no note).
  auto store_with_note = [&](const std::string& kind, const auto& data, std::vector<size_t> shape,
                             const std::vector<std::string>& todos) {
    cache.store(kind, key_of(kind), data.data(), shape);
    cache.store_note(kind, key_of(kind), join_lines(todos));
  };

  // ---- what --inputs-from supplies: served by a replay of the lesson ---------------
  ReplayData replay;
  replay.coeffs = plan.coeffs;
  // Inputs are checked like any array the renderer reads: finite, within kMaxArrayMagnitude.
  if (plan.light_input) {
    const std::string p = opt.inputs_from + "/light.npy";
    const NpyArray a = read_npy_checked(p, {static_cast<long>(nc), 3});
    check_npy_magnitude(a, p, kMaxArrayMagnitude);
    replay.light = std::make_shared<const std::vector<double>>(a.to_f64());
  }
  if (plan.bounce0_input) {
    const std::string p = opt.inputs_from + "/transfer_shadowed.npy";
    const NpyArray a = read_npy_checked(p, {static_cast<long>(nv), static_cast<long>(nc)});
    check_npy_magnitude(a, p, kMaxArrayMagnitude);
    replay.shadowed = std::make_shared<const std::vector<double>>(a.to_f64());
  }
  const Lesson lesson = replay_lesson(in.lesson, replay);

  // ---- light --------------------------------------------------------------------------------
  {
    StageRecord* r = plan.stage("light");
    const auto t0 = Clock::now();
    NpyArray a;
    if (plan.light_cached && cache.load("light", key_of("light"), {nc, 3}, &a)) {
      res.light = a.to_f64();
      replay_note(cache, "light", key_of("light"), r);
    } else {
      if (plan.light_cached)
        *r = {"light", StageStatus::Computed, "the cache entry was unreadable"};
      const TodoWatch watch;
      res.light = compute_light(lesson, in.env, prt.order);
      const auto todos = watch.new_messages();
      watch.mark(r, todos);
      if (!plan.light_input) store_with_note("light", res.light, {nc, 3}, todos);
    }
    r->seconds = since(t0);
  }

  // ---- lights: cut out of the envmap, the residual projected by the same lesson part ----------
  if (StageRecord* r = plan.stage("lights"); r && r->status == StageStatus::Computed) {
    const auto t0 = Clock::now();
    LightExtractionOptions lo;
    lo.count = prt.lights;
    lo.threshold = prt.light_threshold;
    const TodoWatch watch;  // Part 7 (extract_light) and Part 1 (the residual) are the lesson's
    LightExtraction x = extract_lights(lesson, in.env, lo);
    res.lights_note = x.note;
    if (x.lights.empty()) {
      *r = {"lights", StageStatus::Skipped, "no lights extracted: " + x.note, 0.0, false};
    } else {
      res.light_residual = compute_light(lesson, x.residual, prt.order);
      r->reason = x.note + "; residual projected by the lesson";
      res.lights = std::move(x.lights);
    }
    watch.mark(r, watch.new_messages());
    r->seconds = since(t0);
  }

  // ---- the cached transfer modes ----------------------------------------------------------------
  std::vector<TransferMode> compute = plan.compute;
  for (TransferMode m : plan.cached) {
    const auto t0 = Clock::now();
    NpyArray a;
    StageRecord* r = plan.stage(kind_of(m));
    if (cache.load(kind_of(m), key_of(kind_of(m)), {nv, nc}, &a)) {
      res.transfers.emplace_back(m, a.to_f32());
      replay_note(cache, kind_of(m), key_of(kind_of(m)), r);
      r->seconds = since(t0);
    } else {  // planned as cached, but the entry cannot be read: compute it after all
      compute.push_back(m);
      r->status = StageStatus::Computed;
      r->reason = "the cache entry was unreadable";
    }
  }
  std::sort(compute.begin(), compute.end());
  const bool do_un = contains(compute, TransferMode::Unshadowed);
  const bool do_ir = contains(compute, TransferMode::Interreflected);
  const bool trace = do_ir || contains(compute, TransferMode::Shadowed);

  // ---- samples, visibility ----------------------------------------------------------------
  std::unique_ptr<SampleSet> samples;
  if (!compute.empty() || !plan.glossy_compute.empty()) {
    const auto t0 = Clock::now();
    samples = std::make_unique<SampleSet>(make_sample_set(prt.order, prt.samples, prt.seed));
    StageRecord* r = plan.stage("samples");
    *r = {"samples", StageStatus::Computed, std::to_string(samples->count()) + " directions",
          since(t0)};
    prt.samples = static_cast<int>(samples->count());
  }
  std::unique_ptr<Visibility> vis;
  if (trace || contains(plan.glossy_compute, TransferMode::Shadowed)) {
    const auto t0 = Clock::now();
    vis = std::make_unique<Visibility>(in.mesh);
    res.built_visibility = true;
    StageRecord* r = plan.stage("visibility");
    r->status = StageStatus::Computed;
    r->seconds = since(t0);
  }

  // ---- transfer ---------------------------------------------------------------------------
  std::unique_ptr<TransferSolver> solver;
  if (samples) {
    ProgressOptions progress;  // set by name: a braced list of the first member warns
    progress.enabled = opt.progress;
    solver = std::make_unique<TransferSolver>(in.mesh, in.albedo, *samples, vis.get(), progress);
    solver->set_memory({plan.memory.chunk_vertices, opt.scratch_dir});
  }
  std::vector<std::pair<TransferMode, std::vector<float>>> computed;
  auto keep = [&](TransferMode m, const std::vector<double>& t,
                  const std::vector<std::string>& todos) {
    std::vector<float> f = to_f32(t);
    store_with_note(kind_of(m), f, {nv, nc}, todos);
    computed.emplace_back(m, std::move(f));
  };
  if (do_un) {
    const auto t0 = Clock::now();
    const TodoWatch watch;
    const std::vector<double> t = solver->unshadowed(lesson);
    StageRecord* r = plan.stage("transfer_unshadowed");
    watch.mark(r, watch.new_messages());
    keep(TransferMode::Unshadowed, t, watch.new_messages());
    r->seconds = since(t0);
  }
  std::vector<double> shadowed;
  std::vector<std::string> shadowed_todos;
  if (trace) {
    const auto t0 = Clock::now();
    // Bounce 0 of an interreflected run whose shadowed transfer is cached: the cached array,
    // served by a replay while the rays are traced again for their hit records.
    Lesson bounce0 = lesson;
    if (plan.bounce0_cached) {
      const auto cached =
          std::find_if(res.transfers.begin(), res.transfers.end(),
                       [](const auto& t) { return t.first == TransferMode::Shadowed; });
      PRT_ASSERT(cached != res.transfers.end(), "a cached shadowed transfer");
      ReplayData d;
      d.coeffs = plan.coeffs;
      d.shadowed =
          std::make_shared<const std::vector<double>>(cached->second.begin(), cached->second.end());
      bounce0 = replay_lesson(lesson, d);
    }
    const TodoWatch watch;
    shadowed = solver->shadowed(bounce0, /*keep_hits=*/do_ir);
    shadowed_todos = watch.new_messages();
    res.rays_traced = solver->rays_traced();
    std::string rays = std::to_string(solver->rays_traced()) + " rays, " +
                       std::to_string(solver->rays_occluded()) + " occluded";
    if (do_ir) {
      const HitStore& h = solver->hits();
      rays += "; hit records " + format_bytes(h.bytes()) + " in " +
              std::to_string(h.chunk_count()) +
              (h.chunk_count() == 1
                   ? " chunk, in memory"
                   : " chunks, spilled (largest " + format_bytes(h.max_chunk_bytes()) + ")");
    }
    StageRecord* r = plan.stage("transfer_shadowed");
    r->reason = r->reason.empty() ? rays : r->reason + "; " + rays;
    watch.mark(r, shadowed_todos);
    if (contains(compute, TransferMode::Shadowed))
      keep(TransferMode::Shadowed, shadowed, shadowed_todos);
    r->seconds = since(t0);
  }
  if (do_ir) {
    const auto t_all = Clock::now();
    std::vector<double> total = shadowed, prev = std::move(shadowed);  // 3 arrays, not 4
    std::vector<std::string> todos = shadowed_todos;
    for (int b = 1; b <= prt.bounces; ++b) {
      const auto t0 = Clock::now();
      const std::string name = "bounce_" + std::to_string(b);
      const TodoWatch watch;
      prev = solver->bounce(lesson, prev, name);
      for (size_t i = 0; i < total.size(); ++i) total[i] += prev[i];
      StageRecord* r = plan.stage(name);
      const auto msgs = watch.new_messages();
      watch.mark(r, msgs);
      todos.insert(todos.end(), msgs.begin(), msgs.end());
      r->seconds = since(t0);
    }
    check_finite("transfer_interreflected", total.data(), total.size(), plan.coeffs);
    StageRecord* r = plan.stage("transfer_interreflected");
    TodoWatch().mark(r, todos);
    keep(TransferMode::Interreflected, total, todos);
    r->seconds = since(t_all);
  }
  for (auto& c : computed) res.transfers.push_back(std::move(c));
  std::sort(res.transfers.begin(), res.transfers.end(),
            [](const auto& a, const auto& b) { return a.first < b.first; });

  // ---- glossy ----------------------------------------------------------------------------------
  if (!plan.glossy.empty()) {
    GlossyStageResult g =
        run_glossy_stage(in.mesh, plan.glossy, prt, &opt, samples.get(), vis.get());
    for (const StageRecord& s : g.stages)
      if (StageRecord* r = plan.stage(s.name)) *r = s;
    res.glossy_vertices = std::move(g.vertices);
    res.glossy = std::move(g.matrices);
  }
  res.stages = std::move(plan.stages);
  res.prt = prt;
  SceneKeys keys = scene_keys(in.mesh, in.albedo, in.env);
  if (!res.glossy_vertices.empty()) keys.glossy_vertices = glossy_vertices_key(res.glossy_vertices);
  res.scene_keys = keys.to_json();
  return res;
}

nlohmann::json PrecomputeResult::meta(const std::string& scene_path) const {
  nlohmann::json j;
  j["scene"] = scene_path;
  j["order"] = prt.order;
  j["coeffs"] = coeffs;
  j["modes"] = nlohmann::json::array();
  for (TransferMode m : prt.modes) j["modes"].push_back(to_string(m));
  j["samples"] = prt.samples;
  j["bounces"] = prt.bounces;
  j["seed"] = prt.seed;
  j["vertices"] = vertices;
  j["lesson"] = lesson;
  j["conventions"] = {
      {"sh", "real orthonormal SH, Condon-Shortley phase, polar axis +Z, index k = l(l+1)+m"},
      {"world", "right-handed, +Y up; directions point from the surface towards the light"},
      {"light", "light.npy[k][c] = sum over texels of L_c(w) Y_k(w) dOmega; linear RGB, float64"},
      {"transfer",
       "transfer_<mode>.npy[v][k], float32: outgoing radiance B_c(v) = sum_k T[v][k] L[k][c]; "
       "albedo and 1/pi are inside T"},
      {"vertices", "the scene mesh: objects in file order, each object's vertices in its order"},
      {"ray_offset",
       "origin = p + d*n + d*t, d = 128 * 2^-23 * scene diagonal, t: into the vertex fan "
       "(visibility.h)"}};
  if (!lights.empty()) {
    j["conventions"]["lights"] =
        "lights.npy[j] = direction x, y, z (unit, towards the light), solid angle (sr), power R, "
        "G, B "
        "(integral of L - fill over the light's cone: irradiance at normal incidence), brightest "
        "first; "
        "light_residual.npy: light.npy's projection of the envmap without them; hybrid B_c(v) = "
        "sum_k T[v][k] R[k][c] + sum_j (albedo/pi) E_j,c V_j max(0, n.w_j) (docs/hybrid.md)";
    nlohmann::json ls = nlohmann::json::array();
    for (const auto& l : lights)
      ls.push_back({{"direction", {l.direction.x, l.direction.y, l.direction.z}},
                    {"power", {l.power.x, l.power.y, l.power.z}},
                    {"solid_angle", l.solid_angle},
                    {"angular_radius_deg", l.angular_radius * 180 / std::numbers::pi},
                    {"energy_fraction", l.energy_fraction}});
    j["lights"] = {
        {"count", lights.size()},
        {"note", lights_note},
        {"lights", ls},
        {"setting", prt.lights < 0 ? nlohmann::json("auto") : nlohmann::json(prt.lights)},
        {"threshold", prt.light_threshold}};
  }
  j["rays"] = rays_traced;
  j["stages"] = nlohmann::json::array();
  for (const auto& s : stages) {
    nlohmann::json st = {{"name", s.name},
                         {"status", to_string(s.status)},
                         {"reason", s.reason},
                         {"seconds", s.seconds}};
    if (s.todo) st["todo"] = true;
    j["stages"].push_back(st);
  }
  j["keys"] = keys;
  j["scene_keys"] = scene_keys;
  return j;
}

std::vector<double> lights_array(const std::vector<ExtractedLight>& lights) {
  std::vector<double> a;
  for (const auto& l : lights)
    a.insert(a.end(), {l.direction.x, l.direction.y, l.direction.z, l.solid_angle, l.power.x,
                       l.power.y, l.power.z});
  return a;
}

std::vector<ExtractedLight> lights_from_array(const std::vector<double>& rows,
                                              const std::string& path) {
  if (rows.size() % kLightColumns != 0 || rows.size() / kLightColumns > size_t(kMaxLights))
    throw InputError(path, "",
                     "expected a [k, 7] array with k <= 4 (direction, solid angle, power)");
  std::vector<ExtractedLight> out;
  for (size_t i = 0; i < rows.size(); i += kLightColumns) {
    ExtractedLight l;
    l.direction = glm::dvec3(rows[i], rows[i + 1], rows[i + 2]);
    const double len = glm::length(l.direction);
    if (!(std::abs(len - 1) < 1e-6))
      throw InputError(path, "row " + std::to_string(i / kLightColumns),
                       "direction is not unit length");
    l.direction /= len;
    l.solid_angle = rows[i + 3];
    if (!(l.solid_angle >= 0 && l.solid_angle < 2 * std::numbers::pi))
      throw InputError(path, "row " + std::to_string(i / kLightColumns),
                       "solid angle out of [0, 2pi)");
    l.angular_radius = std::acos(1 - l.solid_angle / (2 * std::numbers::pi));
    l.power = glm::dvec3(rows[i + 4], rows[i + 5], rows[i + 6]);
    if (!std::isfinite(l.power.x + l.power.y + l.power.z))
      throw InputError(path, "row " + std::to_string(i / kLightColumns), "power is not finite");
    out.push_back(l);
  }
  return out;
}

void write_precompute(const std::string& dir, const PrecomputeResult& r,
                      const std::string& scene_path) {
  const size_t nc = static_cast<size_t>(r.coeffs);
  std::vector<GenerationFile> files;
  files.push_back({"light.npy", [&](const std::string& p) {
                     write_npy(p, r.light.data(), {nc, 3});
                   }});
  std::vector<double> lights = lights_array(r.lights);
  if (!r.lights.empty()) {
    files.push_back({"lights.npy", [&](const std::string& p) {
                       write_npy(p, lights.data(), {r.lights.size(), size_t(kLightColumns)});
                     }});
    files.push_back({"light_residual.npy", [&](const std::string& p) {
                       write_npy(p, r.light_residual.data(), {nc, 3});
                     }});
  }
  for (const auto& [mode, t] : r.transfers) {
    const std::vector<float>* data = &t;
    files.push_back(
        {"transfer_" + std::string(to_string(mode)) + ".npy", [&r, data, nc](const std::string& p) {
           write_npy(p, data->data(), {r.vertices, nc});
         }});
  }
  GlossyStageResult g;
  g.coeffs = r.coeffs;
  g.precision = r.prt.glossy_precision;
  g.vertices = r.glossy_vertices;
  g.matrices = r.glossy;
  for (GenerationFile& f : glossy_files(g)) files.push_back(std::move(f));
  publish_generation(dir, files, r.meta(scene_path));
}

}  // namespace prt
