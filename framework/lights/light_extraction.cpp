// prtlab/lights/light_extraction.cpp — the method of light_extraction.h.
#include "lights/light_extraction.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <numeric>

#include <glm/geometric.hpp>

#include "core/error.h"

namespace prt {
namespace {

constexpr double kGrowth = 1.25;    // cone radius step
constexpr double kRingOuter = 1.5;  // the fill ring is (θ, 1.5θ]
constexpr double kPlateau =
    0.02;  // widening by kGrowth changes the excess by < 2%: the light ended

/// Angle between unit vectors, stable at 0 (acos loses half the digits there).
double angle_between(const glm::dvec3& a, const glm::dvec3& b) {
  return std::atan2(glm::length(glm::cross(a, b)), glm::dot(a, b));
}

std::string percent(double f) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3g%%", 100 * f);
  return buf;
}

/// Every texel's direction and solid angle, and the radiance as one flat float array in texel
/// order (envmap.h: a cubemap's faces one after the other), which the residual is built from.
struct TexelTable {
  std::vector<glm::dvec3> dir;
  std::vector<double> w;
  std::vector<float> rgb;
};

TexelTable texel_table(const EnvMap& env) {
  TexelTable t;
  const size_t n = env.texel_count();
  t.dir.resize(n);
  t.w.resize(n);
  for (size_t i = 0; i < n; ++i) {
    const EnvTexel x = env.texel(i);
    t.dir[i] = x.dir;
    t.w[i] = x.solid_angle;
  }
  if (env.layout() == EnvLayout::LatLong) {
    t.rgb = env.pixels();
  } else {
    for (int f = 0; f < 6; ++f) t.rgb.insert(t.rgb.end(), env.face(f).begin(), env.face(f).end());
  }
  PRT_ASSERT(t.rgb.size() == 3 * n, "texel storage matches texel_count");
  return t;
}

EnvMap residual_map(const EnvMap& env, const std::vector<float>& rgb) {
  const std::string source = env.source() + " (lights extracted)";
  EnvMap m;
  if (env.layout() == EnvLayout::LatLong) {
    m = EnvMap::latlong(env.width(), env.height(), rgb, source);
  } else {
    const size_t per = static_cast<size_t>(env.face_res()) * env.face_res() * 3;
    std::array<std::vector<float>, 6> faces;
    for (size_t f = 0; f < 6; ++f)
      faces[f].assign(rgb.begin() + f * per, rgb.begin() + (f + 1) * per);
    m = EnvMap::cubemap(env.face_res(), std::move(faces), source);
  }
  m.set_cleanup(env.cleanup());
  return m;
}

glm::dvec3 rgb_at(const std::vector<float>& rgb, size_t i) {
  return {rgb[3 * i], rgb[3 * i + 1], rgb[3 * i + 2]};
}

/// The texels near a peak sorted by angle, with prefix sums: cone and ring sums in O(log n).
class ConeSums {
 public:
  ConeSums(const TexelTable& t, const std::vector<float>& rgb, const glm::dvec3& peak,
           double max_angle) {
    const double c = std::cos(max_angle);
    for (size_t i = 0; i < t.dir.size(); ++i)
      if (glm::dot(t.dir[i], peak) >= c) idx_.push_back(i);
    std::vector<double> ang(t.dir.size());
    for (size_t i : idx_) ang[i] = angle_between(t.dir[i], peak);
    std::sort(idx_.begin(), idx_.end(), [&](size_t a, size_t b) { return ang[a] < ang[b]; });
    angle_.resize(idx_.size());
    w_.assign(idx_.size() + 1, 0.0);
    y_.assign(idx_.size() + 1, 0.0);
    s_.assign(idx_.size() + 1, glm::dvec3(0.0));
    for (size_t k = 0; k < idx_.size(); ++k) {
      const size_t i = idx_[k];
      const glm::dvec3 L = rgb_at(rgb, i);
      angle_[k] = ang[i];
      w_[k + 1] = w_[k] + t.w[i];
      y_[k + 1] = y_[k] + t.w[i] * rgb_luminance(L);
      s_[k + 1] = s_[k] + t.w[i] * L;
    }
  }
  /// How many of the sorted texels lie within angle θ.
  size_t upto(double theta) const {
    return static_cast<size_t>(std::upper_bound(angle_.begin(), angle_.end(), theta) -
                               angle_.begin());
  }
  /// The ring (θ, 1.5θ]'s mean RGB; false if the ring holds no texel.
  bool ring_mean(double theta, glm::dvec3* fill) const {
    const size_t a = upto(theta), b = upto(kRingOuter * theta);
    if (w_[b] - w_[a] <= 0) return false;
    *fill = (s_[b] - s_[a]) / (w_[b] - w_[a]);
    return true;
  }
  /// X(θ) = Σ_{cone θ} (Y − Y_fill) ΔΩ with the fill of ring_mean(θ).
  bool excess(double theta, double* x) const {
    glm::dvec3 fill(0.0);
    if (!ring_mean(theta, &fill)) return false;
    const size_t a = upto(theta);
    *x = y_[a] - rgb_luminance(fill) * w_[a];
    return true;
  }
  const std::vector<size_t>& indices() const { return idx_; }

 private:
  std::vector<size_t> idx_;
  std::vector<double> angle_, w_, y_;
  std::vector<glm::dvec3> s_;
};

struct Examined {
  glm::dvec3 peak;
  double radius;
};

}  // namespace

double rgb_luminance(const glm::dvec3& c) { return 0.2126 * c.x + 0.7152 * c.y + 0.0722 * c.z; }

LightExtraction extract_lights(const EnvMap& env, const LightExtractionOptions& opt) {
  PRT_ASSERT(opt.count >= -1 && opt.count <= kMaxLights, "light count in [-1, kMaxLights]");
  PRT_ASSERT(opt.threshold > 0 && opt.threshold <= 1, "threshold in (0, 1]");
  PRT_ASSERT(opt.max_radius_deg > 0 && opt.max_radius_deg <= 45, "max_radius_deg in (0, 45]");
  const TexelTable t = texel_table(env);
  const size_t n = t.w.size();
  std::vector<float> rgb = t.rgb;  // the residual, edited in place
  LightExtraction out;
  for (size_t i = 0; i < n; ++i) out.map_energy += t.w[i] * rgb_luminance(rgb_at(rgb, i));
  const double mean = out.map_energy / (4 * std::numbers::pi);
  const bool automatic = opt.count < 0;
  const int want = automatic ? kMaxLights : opt.count;
  const double max_radius = opt.max_radius_deg * std::numbers::pi / 180;
  std::vector<Examined> examined;
  std::string why;
  if (want == 0) why = "0 lights asked for";
  if (!(out.map_energy > 0)) why = "the map holds no light";

  while (why.empty() && static_cast<int>(out.lights.size()) < want) {
    if (static_cast<int>(examined.size() + out.lights.size()) >= kMaxExamined) {
      why = "looked at " + std::to_string(kMaxExamined) + " peaks";
      break;
    }
    // 1. the brightest texel outside every examined cone
    size_t peak = n;
    double peak_y = -1;
    for (size_t i = 0; i < n; ++i) {
      const double y = rgb_luminance(rgb_at(rgb, i));
      if (y <= peak_y) continue;
      bool inside = false;
      for (const Examined& e : examined)
        inside = inside || angle_between(t.dir[i], e.peak) <= e.radius;
      if (!inside) peak = i, peak_y = y;
    }
    if (peak == n || peak_y < kPeakOverMean * mean) {
      why = "no texel left brighter than " + std::to_string(static_cast<int>(kPeakOverMean)) +
            "x the map's mean luminance";
      break;
    }
    const glm::dvec3 p = t.dir[peak];
    // 2. grow the cone until the excess stops changing
    const ConeSums sums(t, rgb, p, kRingOuter * max_radius * kGrowth);
    double theta = 2 * std::sqrt(t.w[peak]), found = 0;
    for (; theta <= max_radius; theta *= kGrowth) {
      double x0, x1;
      if (!sums.excess(theta, &x0) || !sums.excess(theta * kGrowth, &x1)) continue;
      if (x0 > 0 && std::abs(x1 - x0) <= kPlateau * x0) {
        found = theta;
        break;
      }
    }
    if (found == 0) {  // not compact: leave it to PRT, look elsewhere
      examined.push_back({p, max_radius});
      continue;
    }
    // 3. the light, measured against the float fill that the residual will hold
    glm::dvec3 fill(0.0);
    sums.ring_mean(found, &fill);
    const glm::vec3 fill_f(glm::max(fill, glm::dvec3(0.0)));
    const glm::dvec3 fd(fill_f);
    const size_t cone = sums.upto(found);
    ExtractedLight L;
    glm::dvec3 centroid(0.0);
    for (size_t k = 0; k < cone; ++k) {
      const size_t i = sums.indices()[k];
      const glm::dvec3 c = rgb_at(rgb, i);
      L.power += (c - fd) * t.w[i];
      L.cone_solid_angle += t.w[i];
      centroid += std::max(0.0, rgb_luminance(c - fd)) * t.w[i] * t.dir[i];
    }
    L.direction = glm::length(centroid) > 0 ? glm::normalize(centroid) : p;
    double m2 = 0, mw = 0;
    for (size_t k = 0; k < cone; ++k) {
      const size_t i = sums.indices()[k];
      const double e = std::max(0.0, rgb_luminance(rgb_at(rgb, i) - fd)) * t.w[i];
      const double a = angle_between(t.dir[i], L.direction);
      m2 += e * a * a;
      mw += e;
    }
    L.angular_radius = mw > 0 ? std::sqrt(2 * m2 / mw) : found;
    L.solid_angle = 2 * std::numbers::pi * (1 - std::cos(L.angular_radius));
    L.cone_radius = found;
    L.energy_fraction = rgb_luminance(L.power) / out.map_energy;
    // 4. accept, or remember and look at the next peak
    const bool ok = automatic ? L.energy_fraction >= opt.threshold : rgb_luminance(L.power) > 0;
    if (!ok) {
      if (automatic && why.empty())
        out.note = "next light candidate carries " + percent(L.energy_fraction) + " < threshold " +
                   percent(opt.threshold);
      examined.push_back({p, found});
      continue;
    }
    for (size_t k = 0; k < cone; ++k) {
      const size_t i = sums.indices()[k];
      rgb[3 * i] = fill_f.x, rgb[3 * i + 1] = fill_f.y, rgb[3 * i + 2] = fill_f.z;
    }
    out.lights.push_back(L);
  }
  std::stable_sort(out.lights.begin(), out.lights.end(),
                   [](const ExtractedLight& a, const ExtractedLight& b) {
                     return rgb_luminance(a.power) > rgb_luminance(b.power);
                   });
  std::string head =
      std::to_string(out.lights.size()) + " light(s) extracted (" +
      (automatic ? "auto, threshold " + percent(opt.threshold) + " of the map's energy"
                 : std::to_string(opt.count) + " asked for") +
      ")";
  if (!why.empty()) head += "; stopped: " + why;
  if (!out.note.empty()) head += "; " + out.note;
  out.note = head;
  out.residual = residual_map(env, rgb);
  return out;
}

glm::dvec3 shade_lights(const std::vector<ExtractedLight>& lights, const glm::dvec3& n,
                        double albedo, const std::vector<double>& visibility) {
  PRT_ASSERT(visibility.empty() || visibility.size() == lights.size(), "one visibility per light");
  glm::dvec3 b(0.0);
  for (size_t j = 0; j < lights.size(); ++j) {
    const double v = visibility.empty() ? 1.0 : visibility[j];
    b += (albedo / std::numbers::pi) * lights[j].power * v *
         std::max(0.0, glm::dot(n, lights[j].direction));
  }
  return b;
}

std::vector<ExtractedLight> rotate_lights(const std::vector<ExtractedLight>& lights,
                                          const glm::dmat3& R) {
  std::vector<ExtractedLight> out = lights;
  for (ExtractedLight& l : out) l.direction = glm::normalize(R * l.direction);
  return out;
}

}  // namespace prt
