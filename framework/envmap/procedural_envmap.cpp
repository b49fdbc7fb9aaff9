#include "envmap/procedural_envmap.h"

#include <array>
#include <cmath>
#include <numbers>
#include <utility>

#include <glm/geometric.hpp>

#include "core/error.h"
#include "core/limits.h"
#include "envmap/cube_faces.h"
#include "envmap/envmap_convert.h"

namespace prt {

namespace {
constexpr double kDeg = std::numbers::pi / 180.0;
constexpr int kSupersample = 4;  // 4×4 sub-samples per texel (header)

constexpr double kMaxParam = 1e14;

// Parameters with defaults; unknown names and bad values are InputErrors.
class Params {
 public:
  Params(const std::string& map, const std::map<std::string, double>& given,
         const std::string& file, std::vector<std::pair<std::string, double>> defaults)
      : map_(map), file_(file), values_(defaults.begin(), defaults.end()) {
    for (const auto& [name, value] : given) {
      auto it = values_.find(name);
      if (it == values_.end()) {
        std::string expected;
        for (const auto& d : defaults) expected += (expected.empty() ? "" : ", ") + d.first;
        throw InputError(
            file_, "/envmap/params/" + name,
            "unknown parameter for procedural \"" + map_ + "\" (expected: " + expected + ")");
      }
      // Texels are sums of a few parameters: ±1e14 keeps them within kMaxTexelMagnitude.
      if (!std::isfinite(value) || std::fabs(value) > kMaxParam)
        throw InputError(file_, "/envmap/params/" + name,
                         "must be finite and within ±1e14 (texels stay within " +
                             format_limit(kMaxTexelMagnitude) + ", core/limits.h), got " +
                             format_limit(value));
      it->second = value;
    }
  }
  double get(const std::string& name) const { return values_.at(name); }
  double nonneg(const std::string& name) const {
    const double v = get(name);
    if (v < 0)
      throw InputError(file_, "/envmap/params/" + name, "must be >= 0, got " + std::to_string(v));
    return v;
  }
  glm::dvec3 rgb(const std::string& prefix) const {
    return {nonneg(prefix + "_r"), nonneg(prefix + "_g"), nonneg(prefix + "_b")};
  }
  double in_range(const std::string& name, double lo, double hi) const {
    const double v = get(name);
    if (!(v >= lo && v <= hi))
      throw InputError(file_, "/envmap/params/" + name,
                       "must be in [" + std::to_string(lo) + ", " + std::to_string(hi) + "], got " +
                           std::to_string(v));
    return v;
  }

 private:
  std::string map_, file_;
  std::map<std::string, double> values_;
};

glm::dvec3 direction_el_az(double el_deg, double az_deg) {
  const double el = el_deg * kDeg, az = az_deg * kDeg;
  return {std::cos(el) * std::sin(az), std::sin(el), -std::cos(el) * std::cos(az)};
}

// A rectangle in the tangent plane of its centre direction (a planar area light seen from the
// origin), or a disc of angular radius.
struct AreaLight {
  glm::dvec3 centre, right, up;
  double tan_half_w, tan_half_h;  // rectangle; cos_radius unused
  double cos_radius;              // disc when > −2
  double radiance;
  bool contains(const glm::dvec3& w) const {
    const double c = glm::dot(w, centre);
    if (cos_radius > -2) return c >= cos_radius;
    if (c <= 0) return false;
    return std::abs(glm::dot(w, right)) <= tan_half_w * c &&
           std::abs(glm::dot(w, up)) <= tan_half_h * c;
  }
};

AreaLight rect_light(double el, double az, double w_deg, double h_deg, double radiance) {
  const double a = az * kDeg, e = el * kDeg;
  AreaLight l;
  l.centre = direction_el_az(el, az);
  l.right = {std::cos(a), 0.0, std::sin(a)};                                    // ∂ω/∂az
  l.up = {-std::sin(e) * std::sin(a), std::cos(e), std::sin(e) * std::cos(a)};  // ∂ω/∂el
  l.tan_half_w = std::tan(0.5 * w_deg * kDeg);
  l.tan_half_h = std::tan(0.5 * h_deg * kDeg);
  l.cos_radius = -3;
  l.radiance = radiance;
  return l;
}

AreaLight disc_light(double el, double az, double radius_deg, double radiance) {
  AreaLight l{};
  l.centre = direction_el_az(el, az);
  l.cos_radius = std::cos(radius_deg * kDeg);
  l.radiance = radiance;
  return l;
}

}  // namespace

std::vector<std::string> procedural_envmap_names() {
  return {"constant", "sky", "studio", "colored-faces"};
}

RadianceFn procedural_radiance(const std::string& name, const std::map<std::string, double>& given,
                               const std::string& file) {
  if (name == "constant") {
    const Params p(name, given, file, {{"r", 1}, {"g", 1}, {"b", 1}});
    const glm::dvec3 c{p.nonneg("r"), p.nonneg("g"), p.nonneg("b")};
    return [c](const glm::dvec3&) { return c; };
  }
  if (name == "sky") {
    const Params p(name, given, file,
                   {{"zenith_r", 0.3},
                    {"zenith_g", 0.5},
                    {"zenith_b", 1.0},
                    {"horizon_r", 0.9},
                    {"horizon_g", 0.95},
                    {"horizon_b", 1.0},
                    {"ground_r", 0.25},
                    {"ground_g", 0.22},
                    {"ground_b", 0.2},
                    {"sun_elevation_deg", 35},
                    {"sun_azimuth_deg", 30},
                    {"sun_radius_deg", 3},
                    {"sun_intensity", 100}});
    const glm::dvec3 zenith = p.rgb("zenith"), horizon = p.rgb("horizon"), ground = p.rgb("ground");
    const AreaLight sun =
        disc_light(p.in_range("sun_elevation_deg", -90, 90), p.get("sun_azimuth_deg"),
                   p.in_range("sun_radius_deg", 1e-3, 90), p.nonneg("sun_intensity"));
    return [=](const glm::dvec3& w) {
      glm::dvec3 L = w.y >= 0 ? horizon + (zenith - horizon) * w.y : ground;
      if (sun.contains(w)) L += glm::dvec3(sun.radiance);
      return L;
    };
  }
  if (name == "studio") {
    const Params p(name, given, file, {{"background", 0.03}, {"key", 10}, {"fill", 3}, {"rim", 6}});
    const double bg = p.nonneg("background");
    const std::array<AreaLight, 3> lights = {rect_light(30, 45, 24, 16, p.nonneg("key")),
                                             disc_light(10, -70, 15, p.nonneg("fill")),
                                             rect_light(45, 180, 40, 6, p.nonneg("rim"))};
    return [=](const glm::dvec3& w) {
      double L = bg;
      for (const auto& l : lights)
        if (l.contains(w)) L += l.radiance;
      return glm::dvec3(L);
    };
  }
  if (name == "colored-faces") {
    const Params p(name, given, file, {{"intensity", 1}});
    const double k = p.nonneg("intensity");
    return [k](const glm::dvec3& w) {
      static const glm::dvec3 colours[6] = {{1, 0, 0}, {0, 1, 1}, {0, 1, 0},
                                            {1, 0, 1}, {0, 0, 1}, {1, 1, 0}};
      return k * colours[direction_to_face(w).face];
    };
  }
  std::string names;
  for (const auto& n : procedural_envmap_names()) names += (names.empty() ? "" : ", ") + n;
  throw InputError(file, "/envmap/procedural",
                   "unknown procedural envmap \"" + name + "\" (expected " + names + ")");
}

EnvMap bake_envmap(const RadianceFn& fn, EnvLayout layout, int res, int ss, std::string source) {
  PRT_ASSERT(res > 0 && ss >= 1, "bake_envmap: bad resolution or supersample");
  if (layout == EnvLayout::Cubemap) return bake_cubemap(res, ss, fn, std::move(source));
  return bake_latlong(4 * res, 2 * res, ss, fn, std::move(source));
}

EnvMap make_procedural_envmap(const std::string& name, int res,
                              const std::map<std::string, double>& params, EnvLayout layout,
                              const std::string& file) {
  if (res < 1 || res > 4096)
    throw InputError(file, "/envmap/resolution",
                     "must be in [1, 4096], got " + std::to_string(res));
  return bake_envmap(procedural_radiance(name, params, file), layout, res, kSupersample,
                     "procedural:" + name);
}

}  // namespace prt
