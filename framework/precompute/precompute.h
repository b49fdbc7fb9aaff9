// prtlab/precompute/precompute.h — `prtlab precompute`: scene → light.npy, transfer_<mode>.npy,
// the glossy matrices and meta.json, as one generation of DIR (docs/cli.md is the contract).
//
// The driver is a plan and its execution:
//   plan_precompute(inputs, options) → Plan   (precompute/plan.h: which stages run, are cached,
//                                              read as input or skipped, and why — also what
//                                              `prtlab info` prints and meta.json records)
//   run_precompute(inputs, options)  → PrecomputeResult  (plans, then runs the plan)
//   write_precompute(dir, result)               (publishes DIR as one generation, prtdir/)
// Stages, in pipeline order:
//   light                  lesson.project_light on the envmap           → light.npy [C,3] f64
//   lights                 the hybrid (docs/hybrid.md): the brightest compact lights cut out of
//                          the envmap (lights/light_extraction.h)        → lights.npy [k,7] f64,
//                          and lesson.project_light on the residual map  → light_residual.npy
//                          [C,3] f64; "skipped: no lights extracted" (and no files) when k = 0
//   samples                make_sample_set(order, samples, seed)
//   visibility             the Embree BVH — only when a stage that runs shoots rays
//   transfer_unshadowed    lesson.transfer_unshadowed per vertex
//   transfer_shadowed      rays (+ hit records if interreflected runs), then
//                          lesson.transfer_shadowed per vertex
//   bounce_1 … bounce_B    lesson.transfer_bounce over the stored hits (no new rays)
//   transfer_interreflected  shadowed + Σ bounces                       → [V,C] f32 each
//   transfer_glossy_<mode> glossy matrices of the glossy vertices (glossy_stage.h), or one
//                          "transfer_glossy" stage skipped: no glossy materials
// "Leave out what a scene does not need": stages nothing needs are "skipped" with the reason; a
// result found in the cache is "cached" and its work is not done.
//
// The lesson is an input (PrecomputeInputs::lesson, transfer/lesson_table.h). --inputs-from
// REFDIR does not thread a flag through the stages: the driver runs a replay lesson
// (replay_lesson.h) that serves REFDIR's light and, for interreflected without shadowed, its
// bounce 0, in place of the parts that would compute them — so grading a transfer part never
// depends on the student's Part 1. The same replay serves a cached shadowed transfer as the
// bounce 0 of an interreflected run that must trace its rays again for the hit records.
//
// Cache (transfer/cache.h): the light is keyed by the envmap's texels + order + this
// executable; each transfer mode by geometry, per-vertex albedo, PRT settings + this
// executable. A result computed while a part was still a TODO is cached with that fact, and a
// later run served from the cache says so again (the stage's reason and the TODO warning).
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "envmap/envmap.h"
#include "lights/light_extraction.h"
#include "mesh/mesh.h"
#include "scene/scene.h"
#include "transfer/lesson_table.h"

namespace prt {

/// Command-line overrides and run options; unset optionals take the scene's "prt" values.
struct PrecomputeOptions {
  std::optional<std::vector<TransferMode>> modes;
  std::optional<int> order, samples, bounces;
  std::optional<int> lights;  ///< --lights: -1 auto, 0..4 (the scene's prt.lights otherwise)
  std::optional<uint64_t> seed;
  std::string inputs_from;  ///< REFDIR, or "" (compute everything)
  std::string cache_dir;    ///< "" → default_cache_dir() (cache.h)
  bool use_cache = true;    ///< --no-cache: neither read nor write the cache
  bool force = false;       ///< --force: recompute, then overwrite the cache entries
  bool progress = false;    ///< how far each long stage is, on stderr (core/progress.h)
  /// --memory-budget: bytes the run may use (nullopt: half the available memory). Decides the
  /// chunks of the interreflection hit records (memory_plan.h).
  std::optional<uint64_t> memory_budget;
  /// Where the hit records of a run with several chunks are spilled, in an unnamed file
  /// (hit_store.h); the CLI passes DIR's parent. "": the system temporary directory.
  std::string scratch_dir;
};

/// What a stage does (in a Plan) or did (in a result). Names as meta.json writes them.
enum class StageStatus { Computed, Cached, Input, Skipped };
const char* to_string(StageStatus s);  ///< "computed", "cached", "input", "skipped"

/// One stage, for meta.json, `prtlab info` and the stage table precompute prints.
struct StageRecord {
  std::string name;
  StageStatus status = StageStatus::Skipped;
  std::string reason;  ///< why skipped / where the input came from / what was done
  double seconds = 0;
  bool todo = false;  ///< a part it ran (now or when it was cached) was still a TODO
};

/// Everything the driver needs, already loaded (tests build these in code).
struct PrecomputeInputs {
  Lesson lesson;               ///< whose parts compute the stages (transfer/lesson_table.h)
  Mesh mesh;                   ///< world space, validated
  std::vector<double> albedo;  ///< ρ per vertex
  EnvMap env;
  PrtSettings prt;                        ///< the scene's settings (options override them)
  std::vector<uint32_t> glossy_vertices;  ///< scene-mesh vertices with a glossy material
  std::string scene_path;                 ///< for meta.json and messages ("" when built in code)
};

/// The scene's mesh, per-vertex albedo (from its materials), envmap and glossy vertices; the
/// glossy materials' lobes are validated here (bad exponent → InputError naming the material).
PrecomputeInputs load_precompute_inputs(const Scene& scene, Lesson lesson);

struct PrecomputeResult {
  PrtSettings prt;  ///< the settings used (after overrides; samples = the count actually used)
  int coeffs = 0;
  size_t vertices = 0;
  std::vector<double> light;  ///< coeffs × 3
  /// The hybrid's lights (empty: none extracted, nothing below is written) and the SH of the
  /// envmap without them (coeffs × 3): light = light_residual + the lights' projection.
  std::vector<ExtractedLight> lights;
  std::vector<double> light_residual;
  std::string lights_note;  ///< extract_lights' note
  std::vector<std::pair<TransferMode, std::vector<float>>>
      transfers;                          ///< requested modes, V × coeffs
  std::vector<uint32_t> glossy_vertices;  ///< Vg (empty: no glossy)
  std::vector<std::pair<TransferMode, std::vector<float>>> glossy;  ///< Vg × coeffs × coeffs
  std::vector<StageRecord> stages;                                  ///< pipeline order
  nlohmann::json keys = nlohmann::json::object();  ///< cache key per stage, and the executable
  nlohmann::json scene_keys = nlohmann::json::object();  ///< prtdir SceneKeys of the inputs
  std::string lesson;                                    ///< Lesson::name
  bool built_visibility = false;                         ///< an Embree scene was built in this run
  uint64_t rays_traced = 0;

  const StageRecord* stage(const std::string& name) const;   ///< nullptr if absent
  nlohmann::json meta(const std::string& scene_path) const;  ///< the meta.json document
};

PrecomputeResult run_precompute(const PrecomputeInputs& in, const PrecomputeOptions& options);

/// lights.npy's columns: direction x y z (unit, towards the light), solid angle (sr), power R G B
/// (∫ (L − fill) dω: the irradiance at normal incidence). One row per light, brightest first.
inline constexpr int kLightColumns = 7;
std::vector<double> lights_array(const std::vector<ExtractedLight>& lights);
/// The rows of a lights.npy back as lights (angular_radius from the solid angle; the cone and
/// energy fraction are not stored). InputError(path) if the shape is not [k, 7] with k ≤ 4.
std::vector<ExtractedLight> lights_from_array(const std::vector<double>& rows,
                                              const std::string& path);

/// Publishes DIR as one generation (prtdir/prt_dir.h): light.npy, transfer_<mode>.npy, the
/// glossy arrays (float16 when the settings say so) and meta.json listing them with their
/// SHA-256 and the scene keys. Files of an older generation that this one lacks are gone.
void write_precompute(const std::string& dir, const PrecomputeResult& result,
                      const std::string& scene_path);

}  // namespace prt
