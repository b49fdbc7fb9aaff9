#include "envmap/envmap_convert.h"

#include <array>
#include <cmath>
#include <numbers>
#include <utility>
#include <vector>

#include "core/error.h"
#include "core/parallel.h"
#include "envmap/cube_faces.h"

namespace prt {

namespace {

constexpr size_t kRowsPerTask = 4;

void store(std::vector<float>& out, size_t texel, const glm::dvec3& v) {
  out[3 * texel] = static_cast<float>(v.x);
  out[3 * texel + 1] = static_cast<float>(v.y);
  out[3 * texel + 2] = static_cast<float>(v.z);
}
}  // namespace

EnvMap bake_latlong(int width, int height, int ss, const RadianceFn& fn, std::string source) {
  PRT_ASSERT(width > 0 && height > 0 && ss >= 1, "bake_latlong: bad size or supersample");
  std::vector<float> out(static_cast<size_t>(width) * height * 3);
  // Rows in parallel: each texel is its own sum, so the bits do not depend on the threads.
  parallel_for(static_cast<size_t>(height), kRowsPerTask, [&](size_t y0, size_t y1, int) {
    for (int y = static_cast<int>(y0); y < static_cast<int>(y1); ++y)
      for (int x = 0; x < width; ++x) {
        glm::dvec3 sum(0.0);
        double wsum = 0;
        for (int j = 0; j < ss; ++j)
          for (int i = 0; i < ss; ++i) {
            const double u = (x + (i + 0.5) / ss) / width, v = (y + (j + 0.5) / ss) / height;
            const double w = std::sin(std::numbers::pi * v);  // dΩ = sin θ dθ dφ
            sum += w * fn(latlong_to_direction(u, v));
            wsum += w;
          }
        store(out, static_cast<size_t>(y) * width + x, sum / wsum);
      }
  });
  return EnvMap::latlong(width, height, std::move(out), std::move(source));
}

EnvMap bake_cubemap(int res, int ss, const RadianceFn& fn, std::string source) {
  PRT_ASSERT(res > 0 && ss >= 1, "bake_cubemap: bad size or supersample");
  std::array<std::vector<float>, 6> faces;
  for (auto& face : faces) face.resize(static_cast<size_t>(res) * res * 3);
  // The 6 · res rows in parallel, as bake_latlong.
  parallel_for(6 * static_cast<size_t>(res), kRowsPerTask, [&](size_t b, size_t e, int) {
    for (size_t row = b; row < e; ++row) {
      const int f = static_cast<int>(row / res), r = static_cast<int>(row % res);
      for (int c = 0; c < res; ++c) {
        glm::dvec3 sum(0.0);
        double wsum = 0;
        for (int j = 0; j < ss; ++j)
          for (int i = 0; i < ss; ++i) {
            const double s = (c + (i + 0.5) / ss) / res, t = (r + (j + 0.5) / ss) / res;
            const double x = 2 * s - 1, y = 2 * t - 1, q = 1 + x * x + y * y;
            const double w = 1.0 / (q * std::sqrt(q));  // dΩ on the face plane
            sum += w * fn(face_to_direction(f, s, t));
            wsum += w;
          }
        store(faces[f], static_cast<size_t>(r) * res + c, sum / wsum);
      }
    }
  });
  return EnvMap::cubemap(res, std::move(faces), std::move(source));
}

EnvMap resample_to_latlong(const EnvMap& src, int width, int height, int ss) {
  PRT_ASSERT(width > 0 && height > 0 && ss >= 1, "resample_to_latlong: bad size or supersample");
  return bake_latlong(
      width, height, ss, [&src](const glm::dvec3& d) { return src.lookup_bilinear(d); },
      src.source());
}

EnvMap resample_to_cubemap(const EnvMap& src, int res, int ss) {
  PRT_ASSERT(res > 0 && ss >= 1, "resample_to_cubemap: bad size or supersample");
  return bake_cubemap(
      res, ss, [&src](const glm::dvec3& d) { return src.lookup_bilinear(d); }, src.source());
}

}  // namespace prt
