// prtlab extract-lights: the hybrid's light extraction on one environment map (Part 7 on its
// own, docs/handout.md#part-7): the lesson's extract_light run by the framework's search
// (lights/light_extraction.h), so that a student can look at the split and the grader can check
// it without a scene.
//
//   ENVMAP            an .exr (lat-long, or a cube cross) or a scene .json (its "envmap")
//   --out DIR         written: DIR/lights.npy [k, 7] float64 (direction x, y, z, solid angle,
//                     power R, G, B: precompute's lights.npy), DIR/residual.npy [texels, 3]
//                     float32 in texel order (envmap.h: row-major lat-long; a cubemap's faces one
//                     after the other), DIR/lights.json (the note, each light's peak texel, cone
//                     and energy fraction, the candidates examined and not kept, map energy)
//   --lights auto|K   as precompute (default auto); --threshold F (auto: default 0.05)
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "cli/command.h"
#include "cli/envmap_arg.h"
#include "core/error.h"
#include "core/npy.h"
#include "lights/light_extraction.h"

namespace prt::cli {
namespace {

nlohmann::json light_json(const ExtractedLight& l) {
  return {{"direction", {l.direction.x, l.direction.y, l.direction.z}},
          {"power", {l.power.x, l.power.y, l.power.z}},
          {"solid_angle", l.solid_angle},
          {"angular_radius", l.angular_radius},
          {"cone_radius", l.cone_radius},
          {"cone_solid_angle", l.cone_solid_angle},
          {"energy_fraction", l.energy_fraction},
          {"peak_texel", l.peak_texel}};
}

std::vector<float> flat_texels(const EnvMap& env) {
  std::vector<float> rgb;
  rgb.reserve(3 * env.texel_count());
  for (size_t i = 0, n = env.texel_count(); i < n; ++i) {
    const EnvTexel t = env.texel(i);
    rgb.insert(rgb.end(), {static_cast<float>(t.radiance.x), static_cast<float>(t.radiance.y),
                           static_cast<float>(t.radiance.z)});
  }
  return rgb;
}

int run_extract_lights(const Context& ctx, const std::vector<std::string>& argv) {
  Args args(argv, {"--out", "--lights", "--threshold", "--layout"}, {"--clamp-invalid"});
  args.expect_positional(1, "one ENVMAP (.exr or scene .json)");
  if (!args.has("--out")) throw UsageError{"missing --out"};
  const std::string path = args.positional()[0], out = args.get("--out");
  LightExtractionOptions lo;
  const std::string lights = args.get("--lights", "auto");
  lo.count = lights == "auto" ? -1 : static_cast<int>(args.get_int("--lights", -1, 0, kMaxLights));
  lo.threshold = args.get_double("--threshold", lo.threshold);
  if (!(lo.threshold > 0 && lo.threshold <= 1))
    throw UsageError{"--threshold must be in (0, 1], got " + args.get("--threshold")};
  const EnvMap env = load_envmap_argument(path, args);
  const LightExtraction x = extract_lights(ctx.lesson, env, lo);

  std::filesystem::create_directories(out);
  std::vector<double> rows;
  for (const auto& l : x.lights)
    rows.insert(rows.end(), {l.direction.x, l.direction.y, l.direction.z, l.solid_angle, l.power.x,
                             l.power.y, l.power.z});
  write_npy(out + "/lights.npy", rows.data(), {x.lights.size(), size_t{7}});
  const std::vector<float> res = flat_texels(x.residual);
  write_npy(out + "/residual.npy", res.data(), {x.residual.texel_count(), size_t{3}});
  nlohmann::json j = {{"note", x.note},
                      {"lesson", ctx.lesson.name},
                      {"map_energy", x.map_energy},
                      {"texels", env.texel_count()},
                      {"setting", lo.count < 0 ? nlohmann::json("auto") : nlohmann::json(lo.count)},
                      {"threshold", lo.threshold},
                      {"lights", nlohmann::json::array()},
                      {"examined", nlohmann::json::array()}};
  for (const auto& l : x.lights) j["lights"].push_back(light_json(l));
  for (const auto& l : x.examined) j["examined"].push_back(light_json(l));
  std::ofstream(out + "/lights.json") << j.dump(1) << "\n";
  std::printf("extract-lights: %s by the %s lesson -> %s\n", x.note.c_str(),
              ctx.lesson.name.c_str(), out.c_str());
  return 0;
}

}  // namespace

Command command_extract_lights() {
  return {
      "extract-lights", "the hybrid's light extraction on one envmap (Part 7)",
      "prtlab extract-lights ENVMAP --out DIR [--lights auto|K] [--threshold F] "
      "[--layout latlong|cubemap-cross] [--clamp-invalid]",
      "  ENVMAP          an .exr (lat-long or a cube cross) or a scene .json whose envmap is used\n"
      "  --out DIR       written: lights.npy [k,7] (direction, solid angle, power RGB),\n"
      "                  residual.npy [texels,3] float32 (the map without them, texel order),\n"
      "                  lights.json (the note, each light's cone, the candidates not kept)\n"
      "  --lights auto|K K <= 4 lights, or auto (default): those carrying >= the threshold\n"
      "  --threshold F   auto's fraction of the map's luminous energy (default 0.05)\n"
      "  Each light is found and cut out by the lesson's extract_light\n"
      "  (assignments/prt/light_extraction.cpp); docs/hybrid.md describes the method.",
      run_extract_lights};
}

}  // namespace prt::cli
