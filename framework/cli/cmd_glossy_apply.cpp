// prtlab glossy-apply: the glossy bonus's matrix-vector product on arrays from disk, so that the
// grader can check a student's glossy_apply on its own, with reference matrices and light
// (docs/glossy.md#student-bonus). Always the lesson's product: the framework has none of its own
// (an option to compute it would hand a student the answer).
//
//   MATRICES.npy  [Vg, K, K] float32, float16 (widened exactly: every half is a float;
//                 docs/glossy.md#float16) or float64 (rounded to float32 as the lesson takes
//                 it): e.g. DIR/transfer_glossy_<mode>.npy from `prtlab precompute`
//   LIGHT.npy     [K', 3] float64 with K' ≥ (N+1)² (DIR/light.npy)
//   --out OUT.npy [Vg, (N+1)², 3] float64: L'_{g,j,c} = Σ_k M_g[j][k] L[k][c]
//   --order N     use the leading (N+1)² block (default: all of K)
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>
#include <vector>

#include "cli/command.h"
#include "core/error.h"
#include "core/limits.h"
#include "core/npy.h"
#include "glossy/glossy_transfer.h"
#include "sh/sh.h"
#include "transfer/lesson_table.h"
#include "transfer/out_guard.h"

namespace prt::cli {
namespace {

int run_glossy_apply(const Context& ctx, const std::vector<std::string>& argv) {
  Args args(argv, {"--out", "--order"}, {});
  args.expect_positional(2, "MATRICES.npy and LIGHT.npy");
  if (!args.has("--out")) throw UsageError{"missing --out"};
  const std::string mpath = args.positional()[0], lpath = args.positional()[1];
  const NpyArray ma = read_npy_checked(mpath, {-1, -1, -1});
  check_npy_magnitude(ma, mpath, kMaxArrayMagnitude);  // finite in, finite out (core/limits.h)
  const size_t vg = ma.shape[0], K = ma.shape[1];
  const int data_order = sh_order_of(K);
  if (ma.shape[2] != K || data_order < 0)
    throw InputError(mpath, "shape", "expected [Vg, K, K] with K = (N+1)^2 (1, 4, 9, 16, ...)");
  const int order = static_cast<int>(args.get_int("--order", data_order, 0, data_order));
  const size_t kc = static_cast<size_t>(sh_count(order));
  const std::vector<float> M = ma.to_f32();  // <f2, <f4, <f8 alike (core/npy.h)
  const NpyArray la = read_npy_checked(lpath, {-1, 3});
  check_npy_magnitude(la, lpath, kMaxArrayMagnitude);
  if (la.shape[0] < kc)
    throw InputError(lpath, "shape",
                     std::to_string(la.shape[0]) + " coefficients, order " + std::to_string(order) +
                         " needs " + std::to_string(kc));
  const std::vector<double> light = la.to_f64();
  for (size_t i = 0; i < M.size(); ++i)
    if (!std::isfinite(M[i]))
      throw InputError(mpath, "entry " + std::to_string(i), "is not finite");
  for (size_t i = 0; i < kc * 3; ++i)
    if (!std::isfinite(light[i]))
      throw InputError(lpath, "row " + std::to_string(i / 3), "is not finite");

  const Lesson& les = ctx.lesson;
  require_part(les, les.glossy_apply, "glossy_apply");
  std::vector<double> out(vg * kc * 3, 0.0);
  GuardedOut row(kc * 3);  // a write past out[coeffs*3 - 1] is named (transfer/out_guard.h)
  for (size_t g = 0; g < vg; ++g) {
    double* o = &out[g * kc * 3];
    // The lesson takes a dense [coeffs, coeffs] matrix: the leading block at this order.
    les.glossy_apply(leading_block(&M[g * K * K], static_cast<int>(K), static_cast<int>(kc)).data(),
                     static_cast<int>(kc), light.data(), row.reset());
    row.check("glossy_apply", les.name, " at vertex " + std::to_string(g),
              "out[j*3 + c] with j < coeffs = " + std::to_string(kc) + ", c < 3");
    std::copy(row.cdata(), row.cdata() + kc * 3, o);
    for (size_t i = 0; i < kc * 3; ++i)
      if (!std::isfinite(o[i]))
        throw NumericError("glossy_apply", "vertex " + std::to_string(g) + ", coefficient " +
                                               std::to_string(i / 3) + " is not finite");
  }
  write_npy(args.get("--out"), out.data(), {vg, kc, 3});
  std::printf("glossy-apply: %zu matrices, order %d, by the %s lesson -> %s\n", vg, order,
              les.name.c_str(), args.get("--out").c_str());
  return 0;
}

}  // namespace

Command command_glossy_apply() {
  return {
      "glossy-apply", "glossy bonus: transferred radiance M*L of glossy transfer matrices",
      "prtlab glossy-apply MATRICES.npy LIGHT.npy --out OUT.npy [--order N]",
      "  MATRICES.npy   [Vg,K,K] glossy transfer matrices (DIR/transfer_glossy_<mode>.npy),\n"
      "                 float32 or float16\n"
      "  LIGHT.npy      [K',3] SH light, K' >= (N+1)^2 (DIR/light.npy)\n"
      "  --out OUT.npy  written: [Vg,(N+1)^2,3] float64, out[g][j][c] = sum_k M[g][j][k] L[k][c]\n"
      "                 by the lesson's glossy_apply (assignments/prt/glossy_transfer.cpp)\n"
      "  --order N      the leading (N+1)^2 coefficients only (default: all)",
      run_glossy_apply};
}

}  // namespace prt::cli
