// prtlab sh-eval: the SH basis at given directions, so that tests and the grader can check
// sh/sh.h against independent closed forms (numpy, scipy) without linking C++.
#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "cli/command.h"
#include "core/error.h"
#include "core/file_io.h"
#include "core/limits.h"
#include "core/npy.h"
#include "core/parallel.h"
#include "sh/sh.h"

namespace prt::cli {
namespace {

constexpr long kMaxLmax = 200;  // eval_sh is accurate to ≤3e-13 in double up to l = 200

/// v / |v| for any finite nonzero v, false for zero. The length is taken after scaling by the
/// largest |component| (a power of two, so the scaling is exact): x² + y² + z² of
/// (1e200, 1e200, 1e200) overflows to Inf and of (1e-200, 0, 0) underflows to 0, either way
/// losing the direction; scaled, every component is in [0.5, 1] or smaller and the sum of
/// squares is in [0.25, 3].
bool normalize_direction(const glm::dvec3& v, glm::dvec3* unit) {
  const double m = std::max({std::fabs(v.x), std::fabs(v.y), std::fabs(v.z)});
  if (!(m > 0.0)) return false;
  int e = 0;
  std::frexp(m, &e);  // m = f · 2^e, f in [0.5, 1)
  const glm::dvec3 s(std::ldexp(v.x, -e), std::ldexp(v.y, -e), std::ldexp(v.z, -e));
  *unit = s / std::sqrt(s.x * s.x + s.y * s.y + s.z * s.z);
  return true;
}

std::string format_row(double x, double y, double z) {
  char buf[128];
  std::snprintf(buf, sizeof buf, "(%.9g, %.9g, %.9g)", x, y, z);
  return buf;
}

int run_sh_eval(const Context& ctx, const std::vector<std::string>& argv) {
  Args args(argv, {"--lmax", "--dirs", "--out"}, {});
  args.expect_positional(0, "no positional arguments");
  for (const char* opt : {"--lmax", "--dirs", "--out"})
    if (!args.has(opt)) throw UsageError{std::string("missing ") + opt};
  const int lmax = static_cast<int>(args.get_int("--lmax", 0, 0, kMaxLmax));
  const std::string dirs_path = args.get("--dirs"), out_path = args.get("--out");

  check_output_path(out_path);  // before the work: --out onto a device or a directory
  NpyArray dirs = read_npy_checked(dirs_path, {-1, 3});
  if (dirs.type != NpyType::F32 && dirs.type != NpyType::F64)
    throw InputError(dirs_path, "descr", "expected float32 or float64 directions");
  const size_t n = dirs.shape[0];
  // The output's size before allocating it: N × (L+1)² doubles (20,000 rows at L = 200 would
  // be 6.5 GB). read_npy already bounded N by the file's bytes, so the product cannot wrap.
  const size_t coeffs = static_cast<size_t>(sh_count(lmax));
  check_array_bytes(n, coeffs, sizeof(double), dirs_path, "shape",
                    "the output Y [N, (L+1)^2] for " + std::to_string(n) +
                        " directions at --lmax " + std::to_string(lmax));
  const std::vector<double> d = dirs.to_f64();

  // Normalise and check every row first, so that a bad row fails before any work is done.
  std::vector<glm::dvec3> unit(n);
  for (size_t i = 0; i < n; ++i) {
    const glm::dvec3 v(d[3 * i], d[3 * i + 1], d[3 * i + 2]);
    const std::string row = "row " + std::to_string(i);
    if (!std::isfinite(v.x) || !std::isfinite(v.y) || !std::isfinite(v.z))
      throw InputError(dirs_path, row, "direction " + format_row(v.x, v.y, v.z) + " is not finite");
    if (!normalize_direction(v, &unit[i]))
      throw InputError(
          dirs_path, row,
          "direction " + format_row(v.x, v.y, v.z) + " has zero length and cannot be normalised");
  }

  std::vector<double> y(n * coeffs);
  parallel_for(n, 256, [&](size_t begin, size_t end, int) {
    for (size_t i = begin; i < end; ++i) eval_sh(lmax, unit[i], y.data() + i * coeffs);
  });
  for (size_t i = 0; i < y.size(); ++i)
    if (!std::isfinite(y[i]))
      throw NumericError("sh-eval", "row " + std::to_string(i / coeffs) + ", coefficient " +
                                        std::to_string(i % coeffs) + " is not finite");
  write_npy(out_path, y.data(), {n, coeffs});
  return 0;
}

}  // namespace

Command command_sh_eval() {
  return {"sh-eval", "evaluate the real SH basis at directions",
          "prtlab sh-eval --lmax L --dirs DIRS.npy --out Y.npy",
          "  --lmax L        maximum degree, 0..200\n"
          "  --dirs DIRS.npy directions [N,3], float32 or float64, any N >= 0; each row is\n"
          "                  normalised, at any finite magnitude (a zero-length or non-finite\n"
          "                  row is an error); N*(L+1)^2*8 bytes at most PRTLAB_MAX_ARRAY_BYTES\n"
          "                  (default 1 GiB)\n"
          "  --out Y.npy     written: Y [N,(L+1)^2] float64, Y[i, l(l+1)+m] = Y_l^m(dir_i)\n"
          "Real orthonormal SH with the Condon-Shortley phase, polar axis +Z\n"
          "(docs/conventions.md; framework/sh/sh.h).",
          run_sh_eval};
}

}  // namespace prt::cli
