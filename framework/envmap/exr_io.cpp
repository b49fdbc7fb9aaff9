#include "envmap/exr_io.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "core/error.h"
#include "core/limits.h"
#include "envmap/cube_faces.h"
#include "image/exr_image.h"
#include "image/image.h"

namespace prt {

namespace {

std::string format_g(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3g", v);
  return buf;
}

// Squares of a cross, in face units: (column, row) of face f, and whether it is rotated 180°.
struct CrossSlot {
  int col, row;
  bool rotated;
};
CrossSlot cross_slot(CrossLayout layout, int face) {
  // Faces +X, −X, +Y, −Y, +Z, −Z; the pictures in exr_io.h.
  static const CrossSlot horizontal[6] = {{2, 1, false}, {0, 1, false}, {1, 0, false},
                                          {1, 2, false}, {1, 1, false}, {3, 1, false}};
  static const CrossSlot vertical[6] = {{2, 1, false}, {0, 1, false}, {1, 0, false},
                                        {1, 2, false}, {1, 1, false}, {1, 3, true}};
  return layout == CrossLayout::Horizontal ? horizontal[face] : vertical[face];
}

// Cross pixel (x, y) holding texel (row, col) of face f.
void cross_pixel(CrossLayout layout, int face, int res, int row, int col, int* x, int* y) {
  const CrossSlot s = cross_slot(layout, face);
  if (s.rotated) {
    row = res - 1 - row;
    col = res - 1 - col;
  }
  *x = s.col * res + col;
  *y = s.row * res + row;
}

std::vector<float> extract_face(const Image& img, CrossLayout layout, int face, int res) {
  std::vector<float> out(static_cast<size_t>(res) * res * 3);
  for (int r = 0; r < res; ++r)
    for (int c = 0; c < res; ++c) {
      int x, y;
      cross_pixel(layout, face, res, r, c, &x, &y);
      const size_t src = 3 * (static_cast<size_t>(y) * img.width + x),
                   dst = 3 * (static_cast<size_t>(r) * res + c);
      std::copy_n(&img.rgb[src], 3, &out[dst]);
    }
  return out;
}

TexelCleanup merge(TexelCleanup a, const TexelCleanup& b) {
  a.noise_min = std::min(a.noise_min, b.noise_min);
  a.noise_clamped += b.noise_clamped;
  a.invalid_clamped += b.invalid_clamped;
  return a;
}

}  // namespace

TexelCleanup validate_radiance(const std::string& file, std::vector<float>& rgb,
                               const EnvLoadOptions& opts, bool allow_negative) {
  const size_t n = rgb.size() / 3;
  // Mean luminance over finite texels: the scale of the noise threshold (exr_io.h).
  double lum_sum = 0;
  size_t finite = 0;
  for (size_t i = 0; i < n; ++i) {
    const float r = rgb[3 * i], g = rgb[3 * i + 1], b = rgb[3 * i + 2];
    if (std::isfinite(r) && std::isfinite(g) && std::isfinite(b)) {
      lum_sum += 0.2126 * r + 0.7152 * g + 0.0722 * b;
      ++finite;
    }
  }
  const double mean_lum = finite ? lum_sum / static_cast<double>(finite) : 0.0;
  const double tau = 1e-2 * std::max(1.0, mean_lum);

  TexelCleanup cleanup;
  size_t nan = 0, inf = 0, huge = 0, neg = 0;
  bool any_positive = false;
  double neg_min = 0, huge_max = 0;
  std::vector<size_t> bad;
  for (size_t i = 0; i < n; ++i) {
    float* t = &rgb[3 * i];
    const bool is_nan = std::isnan(t[0]) || std::isnan(t[1]) || std::isnan(t[2]);
    const bool is_inf = !is_nan && (std::isinf(t[0]) || std::isinf(t[1]) || std::isinf(t[2]));
    if (is_nan || is_inf) {
      (is_nan ? nan : inf) += 1;
      bad.push_back(i);
      continue;
    }
    const double big = std::max({std::fabs(t[0]), std::fabs(t[1]), std::fabs(t[2])});
    if (big > kMaxTexelMagnitude) {  // finite, but the sums downstream would overflow float
      ++huge;
      huge_max = std::max(huge_max, big);
      bad.push_back(i);
      continue;
    }
    any_positive = any_positive || std::max({t[0], t[1], t[2]}) > 0;
    const float lo = std::min({t[0], t[1], t[2]});
    if (lo >= 0 || allow_negative) continue;
    if (lo < -tau) {
      ++neg;
      neg_min = std::min(neg_min, static_cast<double>(lo));
      bad.push_back(i);
    } else {
      ++cleanup.noise_clamped;
      cleanup.noise_min = std::min(cleanup.noise_min, static_cast<double>(lo));
      for (int c = 0; c < 3; ++c) t[c] = std::max(t[c], 0.0f);
    }
  }
  // Noise is a few texels of a positive map that came out slightly below 0. A map with no
  // positive texel at all whose negatives all fell within the threshold (τ has the floor 1e-2
  // when the mean is ≤ 1) is no radiance: taken for noise, every texel became 0 and the map
  // black, without a word (found by feeding the loader garbage).
  if (cleanup.noise_clamped > 0 && !any_positive)
    throw InputError(file, "pixels",
                     "no texel is positive and " + std::to_string(cleanup.noise_clamped) +
                         " are negative (min " + format_g(cleanup.noise_min) +
                         "): not radiance (signed data, or the wrong channels?)");
  if (bad.empty()) return cleanup;

  std::string what;
  auto add = [&](size_t count, const std::string& s) {
    if (count) what += (what.empty() ? "" : ", ") + std::to_string(count) + " " + s;
  };
  add(nan, "NaN");
  add(inf, "Inf");
  add(huge, "too large");
  add(neg, "negative");
  what += " texels";
  if (huge)
    what += " (largest |value| " + format_g(huge_max) + ", limit " +
            format_limit(kMaxTexelMagnitude) + ": core/limits.h)";
  if (neg) what += " (min " + format_g(neg_min) + ", noise threshold " + format_g(-tau) + ")";
  if (!opts.clamp_invalid)
    throw InputError(file, "pixels", what + "; set clamp_invalid to replace them by 0");
  for (size_t i : bad) std::fill_n(&rgb[3 * i], 3, 0.0f);
  cleanup.invalid_clamped = bad.size();
  std::fprintf(stderr, "prtlab: warning: %s: clamp_invalid: replaced %s by 0\n", file.c_str(),
               what.c_str());
  return cleanup;
}

EnvMap load_latlong_exr(const std::string& path, const EnvLoadOptions& opts) {
  Image img = read_exr(path);
  const TexelCleanup cleanup = validate_radiance(path, img.rgb, opts);
  EnvMap map = EnvMap::latlong(img.width, img.height, std::move(img.rgb), path);
  map.set_cleanup(cleanup);
  return map;
}

EnvMap load_cubemap_faces_exr(const std::vector<std::string>& paths, const EnvLoadOptions& opts) {
  if (paths.size() != 6)
    throw InputError(
        "", "faces",
        "expected 6 face files (+X, -X, +Y, -Y, +Z, -Z), got " + std::to_string(paths.size()));
  std::array<std::vector<float>, 6> faces;
  TexelCleanup cleanup;
  int res = 0;
  for (int f = 0; f < 6; ++f) {
    Image img = read_exr(paths[f]);
    if (img.width != img.height)
      throw InputError(paths[f], "dataWindow",
                       std::string("face ") + cube_face_name(f) + " must be square, got " +
                           std::to_string(img.width) + " x " + std::to_string(img.height));
    if (f == 0) res = img.width;
    if (img.width != res)
      throw InputError(paths[f], "dataWindow",
                       std::string("face ") + cube_face_name(f) + " is " +
                           std::to_string(img.width) + "², face +X is " + std::to_string(res) +
                           "²");
    cleanup = merge(cleanup, validate_radiance(paths[f], img.rgb, opts));
    faces[f] = std::move(img.rgb);
  }
  EnvMap map = EnvMap::cubemap(res, std::move(faces), paths[0]);
  map.set_cleanup(cleanup);
  return map;
}

namespace {

bool is_cross_aspect(int w, int h) {
  return (w % 4 == 0 && w / 4 * 3 == h) || (w % 3 == 0 && w / 3 * 4 == h);
}

EnvMap cubemap_from_cross(const std::string& path, const Image& img, const EnvLoadOptions& opts) {
  CrossLayout layout;
  int res;
  if (img.width % 4 == 0 && img.width / 4 * 3 == img.height) {
    layout = CrossLayout::Horizontal;
    res = img.width / 4;
  } else if (img.width % 3 == 0 && img.width / 3 * 4 == img.height) {
    layout = CrossLayout::Vertical;
    res = img.width / 3;
  } else {
    throw InputError(path, "dataWindow",
                     "a cubemap cross must be 4:3 (horizontal) or 3:4 (vertical), got " +
                         std::to_string(img.width) + " x " + std::to_string(img.height));
  }
  std::array<std::vector<float>, 6> faces;
  // Validate the six used squares together (one mean, one message for the file).
  std::vector<float> all;
  for (int f = 0; f < 6; ++f) {
    faces[f] = extract_face(img, layout, f, res);
    all.insert(all.end(), faces[f].begin(), faces[f].end());
  }
  const TexelCleanup cleanup = validate_radiance(path, all, opts);
  const size_t per_face = static_cast<size_t>(res) * res * 3;
  for (int f = 0; f < 6; ++f)
    std::copy_n(all.begin() + static_cast<std::ptrdiff_t>(f * per_face), per_face,
                faces[f].begin());
  EnvMap map = EnvMap::cubemap(res, std::move(faces), path);
  map.set_cleanup(cleanup);
  return map;
}

}  // namespace

EnvMap load_cubemap_cross_exr(const std::string& path, const EnvLoadOptions& opts) {
  return cubemap_from_cross(path, read_exr(path), opts);
}

EnvMap load_envmap(const std::string& path, const std::string& hint, const EnvLoadOptions& opts) {
  if (hint == "latlong") return load_latlong_exr(path, opts);
  if (hint == "cubemap-cross") return load_cubemap_cross_exr(path, opts);
  if (!hint.empty() && hint != "auto")
    throw InputError(path, "layout",
                     "unknown layout \"" + hint + "\" (expected latlong, cubemap-cross or auto)");
  Image img = read_exr(path);
  if (is_cross_aspect(img.width, img.height)) return cubemap_from_cross(path, img, opts);
  const TexelCleanup cleanup = validate_radiance(path, img.rgb, opts);
  EnvMap map = EnvMap::latlong(img.width, img.height, std::move(img.rgb), path);
  map.set_cleanup(cleanup);
  return map;
}

void write_latlong_exr(const std::string& path, const EnvMap& map) {
  PRT_ASSERT(map.layout() == EnvLayout::LatLong, "write_latlong_exr: not a lat-long map");
  Image img;
  img.width = map.width();
  img.height = map.height();
  img.rgb = map.pixels();
  write_exr(path, img);
}

void write_cubemap_faces_exr(const std::array<std::string, 6>& paths, const EnvMap& map) {
  PRT_ASSERT(map.layout() == EnvLayout::Cubemap, "write_cubemap_faces_exr: not a cubemap");
  for (int f = 0; f < 6; ++f) {
    Image img;
    img.width = img.height = map.face_res();
    img.rgb = map.face(f);
    write_exr(paths[f], img);
  }
}

void write_cubemap_cross_exr(const std::string& path, const EnvMap& map, CrossLayout layout) {
  PRT_ASSERT(map.layout() == EnvLayout::Cubemap, "write_cubemap_cross_exr: not a cubemap");
  const int res = map.face_res();
  Image img = layout == CrossLayout::Horizontal ? Image(4 * res, 3 * res) : Image(3 * res, 4 * res);
  for (int f = 0; f < 6; ++f)
    for (int r = 0; r < res; ++r)
      for (int c = 0; c < res; ++c) {
        int x, y;
        cross_pixel(layout, f, res, r, c, &x, &y);
        std::copy_n(&map.face(f)[3 * (static_cast<size_t>(r) * res + c)], 3,
                    &img.rgb[3 * (static_cast<size_t>(y) * img.width + x)]);
      }
  write_exr(path, img);
}

}  // namespace prt
