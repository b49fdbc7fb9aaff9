// prtlab/precompute/glossy_stage.h — the glossy part of `prtlab precompute`, planned and run by
// the driver (precompute.h, plan.h) with the diffuse stages, only for scenes with glossy materials.
//
//   plan_glossy       which vertices are glossy, at which order and modes; prints the memory
//                     estimate and checks it against the 128 MiB storage-buffer range
//                     (glossy_memory.h) — before any transfer is computed
//   run_glossy_stage  the matrices (glossy_precompute.h) for each glossy mode
//   glossy_files      DIR/transfer_glossy_<mode>.npy [Vg, K, K] float32 (<f4), or float16
//                     (<f2) with "prt": {"glossy_precision": "float16"} — the .npy dtype is
//                     the record readers go by, and meta.json's stage detail says it too —
//                     and DIR/glossy_vertices.npy [Vg] uint32 (row g ↔ scene-mesh vertex)
//
// Modes: the diffuse modes map to glossy ones as unshadowed → unshadowed, shadowed and
// interreflected → shadowed (glossy interreflection is not computed: a glossy vertex rendered
// in interreflected mode shows its shadowed matrix; other surfaces see it as diffuse with
// albedo ρ_s in their bounces). Uses the same (order, samples, seed) as the diffuse pass, so
// the same sample directions and the same BVH (the driver shares both).
// Cached like the diffuse arrays (transfer/cache.h): an entry "transfer_glossy_<mode>-<key>"
// holds the float32 matrices; the key (glossy_cache_key) covers what M depends on — the mesh
// (positions, normals, indices: the shadow rays see all of it), the glossy vertex list, order,
// samples, seed, mode and the executable. Not the lobes or albedos: M_jk = ∫ V max(0, n·ω)
// Y_j Y_k dω (glossy_transfer.h) has no lobe in it — the lobe's band factors are applied at
// render time — so editing a glossy material's exponent or ρ_s reuses the matrices. Not the
// precision: float16 is rounded at write time from the cached float32.
// A scene without glossy materials: plan_glossy returns an empty plan, nothing runs, nothing
// is written (the driver records one "transfer_glossy" stage, skipped, with the reason).
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "glossy/glossy_materials.h"
#include "glossy/phong_lobe.h"
#include "precompute/precompute.h"
#include "prtdir/prt_dir.h"
#include "sampling/sample_set.h"
#include "scene/scene.h"
#include "visibility/visibility.h"

namespace prt {

struct GlossyPlan {
  std::vector<uint32_t> vertices;   ///< glossy scene-mesh vertices, ascending; empty: no glossy
  std::vector<TransferMode> modes;  ///< Unshadowed and/or Shadowed
  int order = 2;
  GlossyPrecision precision = GlossyPrecision::F32;  ///< scene.prt.glossy_precision
  std::string memory_line;  ///< format_glossy_memory(...) (printed by the caller)
  bool empty() const { return vertices.empty(); }
};

/// The plan for these glossy vertices under the resolved settings (order, modes, precision).
/// order_field names what set the order in errors ("--order" or "/prt/order"). Throws
/// InputError(scene_path, order_field, …) when the matrices would not fit at the precision
/// (the float16 byte count with "glossy_precision": "float16").
GlossyPlan plan_glossy(std::vector<uint32_t> vertices, const PrtSettings& prt,
                       const std::string& scene_path, const std::string& order_field);

/// The same for a scene and the command-line overrides (opt.order / opt.modes win over
/// scene.prt); validates every glossy material's lobe first.
GlossyPlan plan_glossy(const Scene& scene, const Mesh& mesh, const PrecomputeOptions& opt);

struct GlossyStageResult {
  int coeffs = 0;
  GlossyPrecision precision = GlossyPrecision::F32;  ///< how write_glossy_stage stores them
  std::vector<uint32_t> vertices;
  /// Vg × K × K each, as computed (float32; write_glossy_stage rounds them for F16)
  std::vector<std::pair<TransferMode, std::vector<float>>> matrices;
  std::vector<StageRecord> stages;  ///< "transfer_glossy_<mode>": "computed" or "cached", timings
  nlohmann::json keys = nlohmann::json::object();  ///< cache key per stage (for meta.json)
};

/// The cache key of one glossy mode's matrices (see the file comment for what it covers).
std::string glossy_cache_key(TransferMode mode, const Mesh& mesh,
                             const std::vector<uint32_t>& vertices, const PrtSettings& prt);

/// prt: the settings the diffuse pass used (PrecomputeResult::prt). opt: the cache settings
/// of the diffuse pass (cache_dir, use_cache, force); nullptr = no cache (tests). samples, vis:
/// the driver's (shared with the diffuse stages); null → built here on the first miss.
GlossyStageResult run_glossy_stage(const Mesh& mesh, const GlossyPlan& plan, const PrtSettings& prt,
                                   const PrecomputeOptions* opt = nullptr,
                                   const SampleSet* samples = nullptr,
                                   const Visibility* vis = nullptr);

/// The files of a generation (prtdir/prt_dir.h) for these matrices: glossy_vertices.npy and
/// transfer_glossy_<mode>.npy (float16 when r.precision says so); none for an empty result.
std::vector<GenerationFile> glossy_files(const GlossyStageResult& r);

}  // namespace prt
