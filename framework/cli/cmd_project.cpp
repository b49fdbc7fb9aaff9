// prtlab project: an environment map → its SH light coefficients (Part 1 on its own).
//
// ENVMAP is an .exr (lat-long or a cube cross) or a scene .json (its "envmap"). The projection
// is the lesson's project_light (transfer/light.h checks the result for NaN/Inf); the output is
// LIGHT [(N+1)², 3] float64, rows k = l(l+1)+m, columns R, G, B.
#include <chrono>
#include <cstdio>
#include <string>
#include <vector>

#include "cli/command.h"
#include "cli/envmap_arg.h"
#include "core/npy.h"
#include "transfer/lesson_table.h"
#include "transfer/light.h"

namespace prt::cli {
namespace {

int run_project(const Context& ctx, const std::vector<std::string>& argv) {
  Args args(argv, {"--order", "--out", "--layout"}, {"--clamp-invalid"});
  args.expect_positional(1, "one ENVMAP (.exr or scene .json)");
  if (!args.has("--order")) throw UsageError{"missing --order"};
  if (!args.has("--out")) throw UsageError{"missing --out"};
  const int order = static_cast<int>(args.get_int("--order", 2, 0, 30));
  const std::string path = args.positional()[0], out = args.get("--out");
  const EnvMap env = load_envmap_argument(path, args);
  const auto t0 = std::chrono::steady_clock::now();
  const std::vector<double> light = compute_light(ctx.lesson, env, order);
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const size_t coeffs = light.size() / 3;
  write_npy(out, light.data(), {coeffs, 3});
  std::fprintf(stderr,
               "prtlab project: %s, order %d (%zu coefficients), %zu texels, %.3f s -> %s\n",
               ctx.lesson.name.c_str(), order, coeffs, env.texel_count(), s, out.c_str());
  return 0;
}

}  // namespace

Command command_project() {
  return {"project", "project an environment map onto SH (Part 1)",
          "prtlab project ENVMAP --order N --out LIGHT.npy [--layout latlong|cubemap-cross] "
          "[--clamp-invalid]",
          "ENVMAP        an .exr (lat-long, or a cube cross with --layout cubemap-cross or a 4:3\n"
          "              aspect), or a scene .json whose envmap is used\n"
          "--order N     max SH degree, 0..30: (N+1)^2 coefficients\n"
          "--out FILE    LIGHT [(N+1)^2, 3] float64: rows k = l(l+1)+m, columns R, G, B\n"
          "--layout L    how the .exr is laid out (default: by aspect ratio)\n"
          "--clamp-invalid  replace NaN/Inf/negative texels by 0 with a warning",
          run_project};
}

}  // namespace prt::cli
