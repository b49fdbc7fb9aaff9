// sh_basis_envmap (declared in procedural_envmap.h), in its own file so that only code which
// uses it links sh/sh.cpp.
#include <array>
#include <string>
#include <vector>

#include "core/error.h"
#include "envmap/cube_faces.h"
#include "envmap/procedural_envmap.h"
#include "sh/sh.h"

namespace prt {

EnvMap sh_basis_envmap(int res, int l, int m) {
  PRT_ASSERT(res > 0 && l >= 0 && m >= -l && m <= l, "sh_basis_envmap: need res > 0, |m| <= l");
  std::vector<double> y(static_cast<size_t>(sh_count(l)));
  std::array<std::vector<float>, 6> faces;
  for (int f = 0; f < 6; ++f) {
    faces[f].resize(static_cast<size_t>(res) * res * 3);
    for (int r = 0; r < res; ++r)
      for (int c = 0; c < res; ++c) {
        eval_sh(l, texel_center_direction(f, r, c, res), y.data());
        const float v = static_cast<float>(y[static_cast<size_t>(sh_index(l, m))]);
        for (int k = 0; k < 3; ++k) faces[f][3 * (static_cast<size_t>(r) * res + c) + k] = v;
      }
  }
  return EnvMap::cubemap(
      res, std::move(faces),
      "procedural:sh_basis(" + std::to_string(l) + "," + std::to_string(m) + ")");
}

}  // namespace prt
