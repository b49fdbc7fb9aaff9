#include "envmap/envmap.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>

#include <glm/geometric.hpp>

#include "core/error.h"
#include "envmap/cube_faces.h"
#include "envmap/texel_weights.h"

namespace prt {

namespace {

glm::dvec3 rgb_at(const std::vector<float>& v, size_t texel) {
  return {v[3 * texel], v[3 * texel + 1], v[3 * texel + 2]};
}
}  // namespace

void direction_to_latlong(const glm::dvec3& d, double* u, double* v) {
  double phi = std::atan2(d.x, -d.z) + std::numbers::pi;  // (0, 2π]
  if (phi >= 2.0 * std::numbers::pi) phi -= 2.0 * std::numbers::pi;
  *u = phi / (2.0 * std::numbers::pi);
  *v = std::acos(std::clamp(d.y, -1.0, 1.0)) / std::numbers::pi;
}

glm::dvec3 latlong_to_direction(double u, double v) {
  const double theta = std::numbers::pi * v, phi = 2.0 * std::numbers::pi * u;
  const double st = std::sin(theta);
  return {-st * std::sin(phi), std::cos(theta), st * std::cos(phi)};
}

EnvMap EnvMap::cubemap(int face_res, std::array<std::vector<float>, 6> faces, std::string source) {
  PRT_ASSERT(face_res > 0, "EnvMap::cubemap: face_res must be positive");
  for (const auto& f : faces)
    PRT_ASSERT(f.size() == static_cast<size_t>(face_res) * face_res * 3,
               "EnvMap::cubemap: a face does not hold face_res*face_res*3 floats");
  EnvMap m;
  m.layout_ = EnvLayout::Cubemap;
  m.face_res_ = m.width_ = m.height_ = face_res;
  m.faces_ = std::move(faces);
  m.weights_ = cube_face_weights(face_res);
  m.source_ = std::move(source);
  return m;
}

EnvMap EnvMap::latlong(int width, int height, std::vector<float> rgb, std::string source) {
  PRT_ASSERT(width > 0 && height > 0, "EnvMap::latlong: empty map");
  PRT_ASSERT(rgb.size() == static_cast<size_t>(width) * height * 3,
             "EnvMap::latlong: rgb does not hold width*height*3 floats");
  EnvMap m;
  m.layout_ = EnvLayout::LatLong;
  m.width_ = width;
  m.height_ = height;
  m.faces_[0] = std::move(rgb);
  m.weights_ = latlong_row_weights(width, height);
  m.source_ = std::move(source);
  return m;
}

size_t EnvMap::texel_count() const {
  return layout_ == EnvLayout::Cubemap ? 6 * static_cast<size_t>(face_res_) * face_res_
                                       : static_cast<size_t>(width_) * height_;
}

EnvTexel EnvMap::texel(size_t i) const {
  PRT_ASSERT(i < texel_count(), "EnvMap::texel: index out of range");
  if (layout_ == EnvLayout::Cubemap) {
    const size_t per_face = static_cast<size_t>(face_res_) * face_res_;
    const int f = static_cast<int>(i / per_face);
    const size_t k = i % per_face;
    const int row = static_cast<int>(k / face_res_), col = static_cast<int>(k % face_res_);
    return {texel_center_direction(f, row, col, face_res_), weights_[k], rgb_at(faces_[f], k)};
  }
  const int row = static_cast<int>(i / width_), col = static_cast<int>(i % width_);
  return {latlong_to_direction((col + 0.5) / width_, (row + 0.5) / height_), weights_[row],
          rgb_at(faces_[0], i)};
}

glm::dvec3 EnvMap::lookup(const glm::dvec3& dir) const {
  if (layout_ == EnvLayout::Cubemap) {
    const CubeCoord c = direction_to_face(dir);
    int row, col;
    face_texel(c.s, c.t, face_res_, &row, &col);
    return rgb_at(faces_[c.face], static_cast<size_t>(row) * face_res_ + col);
  }
  double u, v;
  direction_to_latlong(glm::normalize(dir), &u, &v);
  const int col = std::clamp(static_cast<int>(std::floor(u * width_)), 0, width_ - 1);
  const int row = std::clamp(static_cast<int>(std::floor(v * height_)), 0, height_ - 1);
  return rgb_at(faces_[0], static_cast<size_t>(row) * width_ + col);
}

glm::dvec3 EnvMap::lookup_bilinear(const glm::dvec3& dir) const {
  // Texel centres sit at (k + 0.5)/res: the four around p = coord·res − 0.5.
  double u, v;
  int w, h;
  const std::vector<float>* img;
  bool wrap_x;
  if (layout_ == EnvLayout::Cubemap) {
    const CubeCoord c = direction_to_face(dir);
    u = c.s, v = c.t, w = h = face_res_, img = &faces_[c.face], wrap_x = false;
  } else {
    direction_to_latlong(glm::normalize(dir), &u, &v);
    w = width_, h = height_, img = &faces_[0], wrap_x = true;  // φ wraps, θ clamps at the poles
  }
  const double px = u * w - 0.5, py = v * h - 0.5;
  const double fx0 = std::floor(px), fy0 = std::floor(py);
  const double ax = px - fx0, ay = py - fy0;
  auto col_index = [&](int x) { return wrap_x ? ((x % w) + w) % w : std::clamp(x, 0, w - 1); };
  const int x0 = col_index(static_cast<int>(fx0)), x1 = col_index(static_cast<int>(fx0) + 1);
  const int y0 = std::clamp(static_cast<int>(fy0), 0, h - 1);
  const int y1 = std::clamp(static_cast<int>(fy0) + 1, 0, h - 1);
  auto at = [&](int x, int y) { return rgb_at(*img, static_cast<size_t>(y) * w + x); };
  return (1 - ay) * ((1 - ax) * at(x0, y0) + ax * at(x1, y0)) +
         ay * ((1 - ax) * at(x0, y1) + ax * at(x1, y1));
}

EnvMapStats envmap_stats(const EnvMap& map) {
  EnvMapStats s;
  s.layout = map.layout();
  s.width = map.width();
  s.height = map.height();
  s.texels = map.texel_count();
  s.min = glm::dvec3(INFINITY);
  s.max = glm::dvec3(-INFINITY);
  double total_sa = 0.0;
  for (size_t i = 0; i < s.texels; ++i) {
    const EnvTexel t = map.texel(i);
    s.min = glm::min(s.min, t.radiance);
    s.max = glm::max(s.max, t.radiance);
    s.power += t.radiance * t.solid_angle;
    total_sa += t.solid_angle;
  }
  s.mean = s.power / total_sa;
  s.cleanup = map.cleanup();
  return s;
}

std::string format_envmap_stats(const EnvMapStats& s, const std::string& source) {
  char buf[1024];
  const bool cube = s.layout == EnvLayout::Cubemap;
  std::string out;
  std::snprintf(buf, sizeof buf, "envmap: %s\n  layout: %s, %d x %d%s (%zu texels)\n",
                source.c_str(), cube ? "cubemap" : "lat-long", s.width, s.height,
                cube ? " per face" : "", s.texels);
  out += buf;
  auto row = [&](const char* name, const glm::dvec3& v) {
    std::snprintf(buf, sizeof buf, "  %-22s R %.6g  G %.6g  B %.6g\n", name, v.x, v.y, v.z);
    out += buf;
  };
  row("min radiance:", s.min);
  row("max radiance:", s.max);
  row("mean radiance:", s.mean);
  row("power (radiance*sr):", s.power);
  if (s.cleanup.noise_clamped > 0) {
    std::snprintf(buf, sizeof buf,
                  "  compression noise: %zu slightly negative texels set to 0 (min %.3g)\n",
                  s.cleanup.noise_clamped, s.cleanup.noise_min);
    out += buf;
  }
  if (s.cleanup.invalid_clamped > 0) {
    std::snprintf(buf, sizeof buf, "  clamp_invalid: %zu invalid texels set to 0\n",
                  s.cleanup.invalid_clamped);
    out += buf;
  }
  return out;
}

}  // namespace prt
