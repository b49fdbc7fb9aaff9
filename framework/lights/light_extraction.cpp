// prtlab/lights/light_extraction.cpp — the method of light_extraction.h: the lesson's Part 7 run
// once per light, its results checked, and the choice of which lights to keep.
#include "lights/light_extraction.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <numbers>

#include <glm/geometric.hpp>

#include "core/error.h"
#include "lights/cone_texels.h"

namespace prt {
namespace {

std::string percent(double f) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3g%%", 100 * f);
  return buf;
}

std::string vec_text(const glm::dvec3& v) {
  char buf[96];
  std::snprintf(buf, sizeof buf, "(%.9g, %.9g, %.9g)", v.x, v.y, v.z);
  return buf;
}

/// The radiance as one flat float array in texel order (envmap.h: a cubemap's faces one after
/// the other): what Part 7's residual is.
std::vector<float> texel_rgb(const EnvMap& env) {
  std::vector<float> rgb;
  if (env.layout() == EnvLayout::LatLong) {
    rgb = env.pixels();
  } else {
    for (int f = 0; f < 6; ++f) rgb.insert(rgb.end(), env.face(f).begin(), env.face(f).end());
  }
  PRT_ASSERT(rgb.size() == 3 * env.texel_count(), "texel storage matches texel_count");
  return rgb;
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

struct Examined {
  glm::dvec3 peak;
  double radius;
};

/// One call of the lesson's Part 7 on the map so far (rgb): what it found, checked, and in
/// *residual the map with it cut out. NumericError("lights", "extract_light: …") when the lesson
/// returned NaN/Inf, a peak outside the map, a cone past the cap or a direction not unit.
FoundLight run_part(const Lesson& lesson, const EnvMap& env, const std::vector<float>& rgb,
                    const std::vector<uint8_t>& skip, double max_radius,
                    std::vector<float>* residual) {
  const EnvMap so_far = residual_map(env, rgb);
  *residual = rgb;
  FoundLight f;
  lesson.extract_light(so_far, LightSearch{skip.data(), max_radius}, residual->data(), &f);
  if (f.peak == FoundLight::kNoTexel) return f;
  const std::string where = "extract_light: ";
  if (f.peak >= env.texel_count())
    throw NumericError("lights", where + "peak texel " + std::to_string(f.peak) +
                                     " is outside the map (" + std::to_string(env.texel_count()) +
                                     " texels)");
  if (!(f.cone_radius >= 0 && f.cone_radius <= max_radius * (1 + 1e-9)))
    throw NumericError("lights",
                       where + "cone radius " + std::to_string(f.cone_radius) +
                           " rad is outside [0, max_radius = " + std::to_string(max_radius) + "]");
  for (size_t i = 0; i < residual->size(); ++i)
    if (!std::isfinite((*residual)[i]))
      throw NumericError("lights", where + "residual texel " + std::to_string(i / 3) +
                                       ", channel " + std::to_string(i % 3) + " is NaN or Inf");
  if (f.cone_radius == 0) return f;  // not compact: power, direction and size are not read
  const bool finite = std::isfinite(f.power.x + f.power.y + f.power.z) &&
                      std::isfinite(f.direction.x + f.direction.y + f.direction.z) &&
                      std::isfinite(f.angular_radius);
  if (!finite)
    throw NumericError("lights", where + "a NaN or Inf in the light: power " + vec_text(f.power) +
                                     ", direction " + vec_text(f.direction) + ", angular radius " +
                                     std::to_string(f.angular_radius));
  if (std::abs(glm::length(f.direction) - 1) > 1e-6)
    throw NumericError("lights",
                       where + "direction " + vec_text(f.direction) + " is not unit length");
  if (!(f.angular_radius >= 0 && f.angular_radius < std::numbers::pi))
    throw NumericError("lights", where + "angular radius " + std::to_string(f.angular_radius) +
                                     " rad is outside [0, pi)");
  return f;
}

ExtractedLight complete(const EnvMap& env, const FoundLight& f, double map_energy) {
  ExtractedLight L;
  L.direction = glm::normalize(f.direction);
  L.power = f.power;
  L.angular_radius = f.angular_radius;
  L.solid_angle = 2 * std::numbers::pi * (1 - std::cos(f.angular_radius));
  L.cone_radius = f.cone_radius;
  L.peak_texel = f.peak;
  const glm::dvec3 axis = env.texel(f.peak).dir;
  for (size_t i = 0, n = env.texel_count(); i < n; ++i) {
    const EnvTexel t = env.texel(i);
    if (angle_between(t.dir, axis) <= f.cone_radius) L.cone_solid_angle += t.solid_angle;
  }
  L.energy_fraction = map_energy > 0 ? rgb_luminance(L.power) / map_energy : 0;
  return L;
}

}  // namespace

LightExtraction extract_lights(const Lesson& lesson, const EnvMap& env,
                               const LightExtractionOptions& opt) {
  require_part(lesson, lesson.extract_light, "extract_light");
  PRT_ASSERT(opt.count >= -1 && opt.count <= kMaxLights, "light count in [-1, kMaxLights]");
  PRT_ASSERT(opt.threshold > 0 && opt.threshold <= 1, "threshold in (0, 1]");
  PRT_ASSERT(opt.max_radius_deg > 0 && opt.max_radius_deg <= 45, "max_radius_deg in (0, 45]");
  const size_t n = env.texel_count();
  std::vector<glm::dvec3> dir(n);
  LightExtraction out;
  for (size_t i = 0; i < n; ++i) {
    const EnvTexel t = env.texel(i);
    dir[i] = t.dir;
    out.map_energy += t.solid_angle * rgb_luminance(t.radiance);
  }
  std::vector<float> rgb = texel_rgb(env), candidate;  // the map so far; a light cut out of it
  const double mean = out.map_energy / (4 * std::numbers::pi);
  const bool automatic = opt.count < 0;
  const int want = automatic ? kMaxLights : opt.count;
  const double max_radius = opt.max_radius_deg * std::numbers::pi / 180;
  std::vector<Examined> examined;
  std::vector<uint8_t> skip(n, 0);
  std::string why;
  if (want == 0) why = "0 lights asked for";
  if (!(out.map_energy > 0)) why = "the map holds no light";

  while (why.empty() && static_cast<int>(out.lights.size()) < want) {
    if (static_cast<int>(examined.size() + out.lights.size()) >= kMaxExamined) {
      why = "looked at " + std::to_string(kMaxExamined) + " peaks";
      break;
    }
    // 1-3. the lesson: the brightest texel outside every examined cone, its cone, the light
    const FoundLight f = run_part(lesson, env, rgb, skip, max_radius, &candidate);
    if (f.peak == FoundLight::kNoTexel) {
      why = "the lesson's extract_light found no peak (not implemented yet?)";
      break;
    }
    const glm::dvec3 p = dir[f.peak];
    if (rgb_luminance(rgb_at(rgb, f.peak)) < kPeakOverMean * mean) {
      why = "no texel left brighter than " + std::to_string(static_cast<int>(kPeakOverMean)) +
            "x the map's mean luminance";
      break;
    }
    const double looked = f.cone_radius > 0 ? f.cone_radius : max_radius;
    const auto examine = [&](double radius) {
      examined.push_back({p, radius});
      for (size_t i = 0; i < n; ++i)
        if (!skip[i] && angle_between(dir[i], p) <= radius) skip[i] = 1;
      skip[f.peak] = 1;  // a cone narrower than the peak texel still moves the search on
    };
    if (f.cone_radius == 0) {  // not compact: leave it to PRT, look elsewhere
      ExtractedLight c;
      c.direction = p;
      c.peak_texel = f.peak;
      out.examined.push_back(c);
      examine(looked);
      continue;
    }
    const ExtractedLight L = complete(env, f, out.map_energy);
    // 4. accept, or remember and look at the next peak
    const bool ok = automatic ? L.energy_fraction >= opt.threshold : rgb_luminance(L.power) > 0;
    if (!ok) {
      if (automatic && why.empty())
        out.note = "next light candidate carries " + percent(L.energy_fraction) + " < threshold " +
                   percent(opt.threshold);
      out.examined.push_back(L);
      examine(looked);
      continue;
    }
    rgb.swap(candidate);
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
