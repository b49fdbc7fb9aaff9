// prtlab precompute: scene → DIR/light.npy, DIR/transfer_<mode>.npy, DIR/meta.json.
// The driver is precompute/precompute.h; this file only turns options into PrecomputeOptions
// and prints the stage table.
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

#include "cli/command.h"
#include "precompute/memory_plan.h"
#include "precompute/plan.h"
#include "precompute/precompute.h"
#include "prtdir/prt_dir.h"
#include "scene/scene.h"

namespace prt::cli {
namespace {

std::vector<TransferMode> parse_modes(const std::string& s) {
  std::vector<TransferMode> modes;
  std::stringstream in(s);
  std::string name;
  while (std::getline(in, name, ',')) {
    TransferMode m;
    if (!parse_transfer_mode(name, &m))
      throw UsageError{"--modes: unknown transfer mode '" + name +
                       "' (expected unshadowed, shadowed, interreflected)"};
    if (std::find(modes.begin(), modes.end(), m) != modes.end())  // as the scene's prt.modes
      throw UsageError{"--modes: '" + name + "' given twice"};
    modes.push_back(m);
  }
  if (modes.empty()) throw UsageError{"--modes needs at least one mode"};
  return modes;
}

int run_precompute(const Context& ctx, const std::vector<std::string>& argv) {
  Args args(argv,
            {"--out", "--modes", "--order", "--samples", "--bounces", "--seed", "--inputs-from",
             "--lights", "--memory-budget"},
            {"--force", "--no-cache"});
  args.expect_positional(1, "one SCENE (.json)");
  if (!args.has("--out")) throw UsageError{"missing --out"};
  PrecomputeOptions opt;
  if (args.has("--modes")) opt.modes = parse_modes(args.get("--modes"));
  if (args.has("--order")) opt.order = static_cast<int>(args.get_int("--order", 2, 0, 30));
  if (args.has("--samples"))
    opt.samples = static_cast<int>(args.get_int("--samples", 1024, 1, 1000000));
  if (args.has("--bounces")) opt.bounces = static_cast<int>(args.get_int("--bounces", 1, 0, 64));
  if (args.has("--seed"))
    opt.seed = static_cast<uint64_t>(args.get_int("--seed", 1, 0, 0x7fffffffffffffffL));
  if (args.has("--lights")) {
    const std::string v = args.get("--lights");
    opt.lights = v == "auto" ? -1 : static_cast<int>(args.get_int("--lights", -1, 0, 4));
  }
  opt.inputs_from = args.get("--inputs-from");
  opt.force = args.has("--force");
  opt.use_cache = !args.has("--no-cache");
  opt.progress = true;  // a bar on a terminal, plain lines in a log (core/progress.h)
  if (args.has("--memory-budget")) {
    uint64_t bytes = 0;
    if (!parse_memory_size(args.get("--memory-budget"), &bytes))
      throw UsageError{"--memory-budget: '" + args.get("--memory-budget") +
                       "' is not a size (expected e.g. 4G, 512M, 1.5GiB or a number of bytes)"};
    opt.memory_budget = bytes;
  }
  // DIR checked before any work (the root, a file, the working directory: prtdir/prt_dir.h).
  // Spilled hit records (precompute/memory_plan.h) go beside DIR, in a file with no name.
  opt.scratch_dir =
      std::filesystem::path(check_generation_dir(args.get("--out"))).parent_path().string();

  const Scene scene = load_scene(args.positional()[0]);
  const PrecomputeInputs in = load_precompute_inputs(scene, ctx.lesson);
  // Glossy materials (docs/glossy.md): planned and memory-checked before any work.
  Plan plan = plan_precompute(in, opt);
  if (!plan.compute.empty())
    std::fprintf(stderr, "prtlab precompute: %s\n", plan.memory.line.c_str());
  if (!plan.glossy.empty())
    std::fprintf(stderr, "prtlab precompute: %s\n", plan.glossy.memory_line.c_str());
  const PrecomputeResult res = run_plan(in, opt, std::move(plan));
  const std::string dir = args.get("--out");
  write_precompute(dir, res, scene.path);

  std::printf("prtlab precompute: %zu vertices, order %d, %d samples -> %s\n", res.vertices,
              res.prt.order, res.prt.samples, dir.c_str());
  for (const auto& s : res.stages)
    std::printf("  %-24s %-8s %8.3f s  %s\n", s.name.c_str(), to_string(s.status), s.seconds,
                s.reason.c_str());
  return 0;
}

}  // namespace

Command command_precompute() {
  return {
      "precompute", "precompute the SH light and per-vertex transfer of a scene",
      "prtlab precompute SCENE --out DIR [--force] [--modes a,b] [--order N] [--samples S] "
      "[--bounces B] [--seed S] [--lights auto|K] [--inputs-from REFDIR] [--no-cache] "
      "[--memory-budget SIZE]",
      "Writes DIR/light.npy [(N+1)^2,3] float64, DIR/transfer_<mode>.npy [V,(N+1)^2] float32\n"
      "per mode and DIR/meta.json (stages with computed|cached|skipped|input and timings).\n"
      "Scenes with glossy materials also get DIR/transfer_glossy_<mode>.npy [Vg,K,K] float32\n"
      "and DIR/glossy_vertices.npy [Vg] uint32 (docs/glossy.md).\n"
      "--modes a,b        override the scene's prt.modes (unshadowed, shadowed, interreflected)\n"
      "--order --samples --bounces --seed   override the scene's prt settings\n"
      "--lights auto|K    the hybrid's lights (docs/hybrid.md): cut K <= 4 compact lights out of\n"
      "                   the envmap (auto: those with >= prt.light_threshold of its energy) ->\n"
      "                   DIR/lights.npy [K,7] and DIR/light_residual.npy; 0: plain PRT\n"
      "--inputs-from DIR  read what the requested modes depend on but do not include from DIR:\n"
      "                   the light (DIR/light.npy) and, for interreflected without shadowed,\n"
      "                   its bounce 0 (DIR/transfer_shadowed.npy)\n"
      "--no-cache         neither read nor write the cache ($PRTLAB_CACHE, else .cache/prtlab)\n"
      "--force            recompute everything and overwrite the cache entries\n"
      "--memory-budget SIZE  memory the run may use (4G, 512M; default: half the available\n"
      "                   memory); interreflection's hit records are worked through in chunks\n"
      "                   that fit, spilled to an unnamed scratch file beside DIR past one",
      run_precompute};
}

}  // namespace prt::cli
