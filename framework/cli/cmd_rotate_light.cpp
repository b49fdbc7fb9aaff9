// prtlab rotate-light: turn an environment's SH light by XYZ Euler angles.
//
// Bands 1 and 2 go through the lesson's rotate_sh_bands12 (Part 6 of the assignment), every
// other band through the framework's ShRotation (transfer/light_rotation.h), so that the grader
// can compare a student's bands 1–2 with the reference's on the same input. There is no option
// to rotate bands 1–2 by the framework: that would hand a student the answer to Part 6.
// Convention: the environment turns by R, L'(ω) = L(R⁻¹ω), with R = Rz·Ry·Rx as for the
// scene's "light_rotation_deg" (docs/conventions.md).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "cli/command.h"
#include "core/error.h"
#include "core/limits.h"
#include "core/npy.h"
#include "sh/sh.h"
#include "sh/sh_rotation.h"
#include "transfer/light_rotation.h"

namespace prt::cli {
namespace {

int run_rotate_light(const Context& ctx, const std::vector<std::string>& argv) {
  Args args(argv, {"--rotate-deg", "--out"}, {});
  args.expect_positional(1, "one LIGHT.npy");
  for (const char* opt : {"--rotate-deg", "--out"})
    if (!args.has(opt)) throw UsageError{std::string("missing ") + opt};
  const std::string in_path = args.positional()[0], out_path = args.get("--out");
  const glm::dvec3 deg =
      args.get_angles_deg("--rotate-deg", glm::dvec3(0.0));  // required: checked above

  NpyArray light = read_npy_checked(in_path, {-1, 3});
  check_npy_magnitude(light, in_path, kMaxArrayMagnitude);  // finite in, finite out (core/limits.h)
  if (light.type != NpyType::F64 && light.type != NpyType::F32)
    throw InputError(in_path, "descr", "expected float64 (or float32) SH coefficients");
  const size_t rows = light.shape[0];
  const int order = sh_order_of(rows);
  if (order < 0)
    throw InputError(
        in_path, "shape",
        std::to_string(rows) + " rows is not (N+1)^2 for any order N (1, 4, 9, 16, ...)");
  const std::vector<double> in = light.to_f64();
  for (size_t i = 0; i < in.size(); ++i)
    if (!std::isfinite(in[i]))
      throw InputError(in_path, "row " + std::to_string(i / 3),
                       "coefficient " + std::to_string(in[i]) + " is not finite");

  const glm::dmat3 R = rotation_from_euler_xyz_deg(deg);
  std::vector<double> out(in.size());
  const std::string bands12 = rotate_light_rgb(ctx.lesson, R, order, in.data(), out.data());
  write_npy(out_path, out.data(), {rows, 3});
  std::printf(
      "rotated order-%d light (%zu coefficients) by R = Rz(%g) Ry(%g) Rx(%g); bands 1-2: %s, "
      "other bands: framework -> %s\n",
      order, rows, deg.z, deg.y, deg.x, bands12.c_str(), out_path.c_str());
  return 0;
}

}  // namespace

Command command_rotate_light() {
  return {
      "rotate-light", "rotate an SH light by XYZ Euler angles",
      "prtlab rotate-light LIGHT.npy --rotate-deg X,Y,Z --out OUT.npy",
      "  LIGHT.npy            [(N+1)^2,3] float64 SH light (prtlab project)\n"
      "  --rotate-deg X,Y,Z   Euler angles in degrees: R = Rz(Z) Ry(Y) Rx(X), the environment\n"
      "                       turns by R: L'(w) = L(R^-1 w) (docs/conventions.md)\n"
      "  --out OUT.npy        written: the rotated light, [(N+1)^2,3] float64; bands 1-2 by the\n"
      "                       lesson's rotate_sh_bands12 (Part 6), the others by the framework",
      run_rotate_light};
}

}  // namespace prt::cli
