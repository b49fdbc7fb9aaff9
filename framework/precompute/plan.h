// prtlab/precompute/plan.h — the one planner of `prtlab precompute`.
//
// plan_precompute decides, before any work, what every stage of precompute.h will do and why:
// the settings after the command-line overrides, which transfer modes are served by the cache
// (an entry of the right shape exists — checked from its header, not read), which must be
// computed, what --inputs-from supplies, whether rays are traced at all, and the glossy stages
// with their memory check. run_precompute executes a Plan; `prtlab info SCENE` prints one;
// meta.json records the statuses the run ended with (the same unless a cache entry turned out
// unreadable, which is then computed and says so).
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "precompute/glossy_stage.h"
#include "precompute/memory_plan.h"
#include "precompute/precompute.h"

namespace prt {

struct Plan {
  PrtSettings prt;  ///< resolved: the scene's settings with the options applied, modes canonical
  int coeffs = 0;
  size_t vertices = 0;
  std::vector<StageRecord> stages;                 ///< every stage in pipeline order (seconds = 0)
  nlohmann::json keys = nlohmann::json::object();  ///< the cache key of each cached stage

  // The decisions, as the run reads them.
  bool light_input = false;  ///< light from --inputs-from
  bool light_cached = false;
  std::vector<TransferMode> cached;   ///< requested modes served by the cache
  std::vector<TransferMode> compute;  ///< requested modes to compute (canonical order)
  bool bounce0_input = false;         ///< interreflected's bounce 0 from --inputs-from
  bool bounce0_cached = false;        ///< ... from the cached shadowed transfer
  bool trace = false;  ///< shadowed rays are traced (shadowed or interreflected computed)
  GlossyPlan glossy;   ///< empty without glossy materials
  MemoryPlan memory;   ///< the estimate and the hit-record chunks (memory_plan.h)
  std::vector<TransferMode> glossy_cached, glossy_compute;
  bool need_samples() const { return !compute.empty() || !glossy_compute.empty(); }
  bool need_visibility() const;  ///< trace, or a shadowed glossy mode to compute

  StageRecord* stage(const std::string& name);
  const StageRecord* stage(const std::string& name) const;
};

/// Throws InputError for settings, glossy memory or a memory budget that cannot work (naming
/// the scene field or the option), before anything is computed.
Plan plan_precompute(const PrecomputeInputs& in, const PrecomputeOptions& options);

/// Executes a plan made by plan_precompute(in, options) (run_precompute = plan, then this).
PrecomputeResult run_plan(const PrecomputeInputs& in, const PrecomputeOptions& options, Plan plan);

}  // namespace prt
