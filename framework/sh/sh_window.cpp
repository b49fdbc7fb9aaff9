// prtlab/sh/sh_window.cpp — the per-band ringing windows.
#include "sh/sh_window.h"

#include <cmath>
#include <numbers>

#include "core/error.h"
#include "sh/sh.h"

namespace prt {
namespace {

void check_param(ShWindow kind, double param) {
  const bool ok =
      kind == ShWindow::None || (kind == ShWindow::Regularized ? std::isfinite(param) && param >= 0
                                                               : std::isfinite(param) && param > 0);
  if (!ok) {
    throw InputError("", "sh_window",
                     std::string(sh_window_name(kind)) +
                         (kind == ShWindow::Regularized ? ": lambda must be finite and >= 0"
                                                        : ": width must be finite and > 0") +
                         ", got " + std::to_string(param));
  }
}

}  // namespace

double default_sh_window_param(ShWindow kind, int order) {
  switch (kind) {
    case ShWindow::Hann:
    case ShWindow::Lanczos:
      return order + 1.0;
    case ShWindow::Regularized:
      return 0.005;
    case ShWindow::None:
      break;
  }
  return 0.0;
}

double sh_window_weight(ShWindow kind, int l, double param) {
  check_param(kind, param);
  if (l == 0) return 1.0;
  switch (kind) {
    case ShWindow::None:
      return 1.0;
    case ShWindow::Hann:
      return l < param ? 0.5 * (1.0 + std::cos(std::numbers::pi * l / param)) : 0.0;
    case ShWindow::Lanczos: {
      if (l >= param) return 0.0;
      const double x = std::numbers::pi * l / param;
      return std::sin(x) / x;
    }
    case ShWindow::Regularized:
      return 1.0 / (1.0 + param * double(l) * l * (l + 1.0) * (l + 1.0));
  }
  return 1.0;
}

void apply_sh_window(double* coeffs, int order, ShWindow kind, double param, int channels) {
  check_param(kind, param);
  for (int l = 0; l <= order; ++l) {
    const double w = sh_window_weight(kind, l, param);
    for (int k = sh_index(l, -l); k <= sh_index(l, l); ++k)
      for (int c = 0; c < channels; ++c) coeffs[k * channels + c] *= w;
  }
}

ShWindow sh_window_from_name(const std::string& name) {
  for (ShWindow k : {ShWindow::None, ShWindow::Hann, ShWindow::Lanczos, ShWindow::Regularized})
    if (name == sh_window_name(k)) return k;
  throw InputError("", "sh_window",
                   "unknown window \"" + name + "\" (none, hann, lanczos, regularized)");
}

const char* sh_window_name(ShWindow kind) {
  switch (kind) {
    case ShWindow::None:
      return "none";
    case ShWindow::Hann:
      return "hann";
    case ShWindow::Lanczos:
      return "lanczos";
    case ShWindow::Regularized:
      return "regularized";
  }
  return "none";
}

}  // namespace prt
