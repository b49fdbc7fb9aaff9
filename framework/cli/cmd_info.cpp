// prtlab info: validate one input file and summarise it — a scene (.json, validated fully:
// its meshes loaded and its envmap built), a mesh (.gltf/.glb/.obj), an envmap (.exr) or an
// array (.npy). Exit 0: valid; 1: invalid (the InputError is printed); 2: bad arguments.
//
// Every summary is built once as JSON; --json prints it, the text form is rendered from it
// (info_text.h).
#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <limits>
#include <numbers>
#include <string>
#include <vector>

#include <glm/geometric.hpp>
#include <nlohmann/json.hpp>

#include "cli/command.h"
#include "cli/info_text.h"
#include "core/error.h"
#include "core/npy.h"
#include "envmap/envmap.h"
#include "envmap/exr_io.h"
#include "mesh/mesh.h"
#include "precompute/plan.h"
#include "precompute/precompute.h"
#include "prtdir/prt_dir.h"
#include "scene/scene.h"
#include "sh/sh.h"

namespace prt::cli {
namespace {

using json = nlohmann::json;

json vec_json(const glm::dvec3& v) { return json::array({v.x, v.y, v.z}); }

json bounds_json(const Bounds& b) {
  return {{"min", vec_json(b.lo)}, {"max", vec_json(b.hi)}, {"diagonal", b.diagonal()}};
}

/// How the normals came about. The Mesh does not record whether the file had normals, so
/// compare with the area-weighted normals a loader computes when it finds none.
json normals_json(const Mesh& mesh) {
  Mesh computed;
  computed.positions = mesh.positions;
  computed.indices = mesh.indices;
  compute_area_weighted_normals(computed);
  double max_deg = 0;
  for (size_t i = 0; i < mesh.normals.size() && i < computed.normals.size(); ++i) {
    double c = glm::dot(glm::dvec3(mesh.normals[i]), glm::dvec3(computed.normals[i]));
    max_deg = std::max(max_deg, std::acos(std::clamp(c, -1.0, 1.0)) * 180.0 / std::numbers::pi);
  }
  // float32 normals agree with a recomputation to ~1e-3 degrees; 0.01° separates "the same".
  const bool same = max_deg < 0.01;
  return {{"source", same ? "area-weighted" : "file"},
          {"max_deviation_from_area_weighted_deg", max_deg},
          {"note", same ? "equal to area-weighted vertex normals (computed, or the file's agree)"
                        : "read from the file (they differ from area-weighted normals)"}};
}

json mesh_json(const Mesh& mesh) {
  MeshStats st = validate_mesh(mesh);
  return {{"vertices", st.vertices},
          {"triangles", st.triangles},
          {"zero_area_triangles", st.zero_area_triangles},
          {"unreferenced_vertices", st.unreferenced_vertices},
          {"bounds", bounds_json(st.bounds)},
          {"surface_area", surface_area(mesh)}};
}

json info_mesh(const std::string& path) {
  std::vector<std::string> warnings;
  Mesh mesh = load_mesh(path, &warnings);
  json j = mesh_json(mesh);
  j["type"] = "mesh";
  j["normals"] = normals_json(mesh);
  j["warnings"] = warnings;
  return j;
}

json envmap_json(const EnvMap& env) {
  EnvMapStats st = envmap_stats(env);
  const bool cube = st.layout == EnvLayout::Cubemap;
  return {{"source", env.source()},
          {"layout", cube ? "cubemap" : "latlong"},
          {"width", st.width},
          {"height", st.height},
          {"texels", st.texels},
          {"min", vec_json(st.min)},
          {"max", vec_json(st.max)},
          {"mean", vec_json(st.mean)},
          {"power", vec_json(st.power)},
          {"noise_clamped", st.cleanup.noise_clamped},
          {"noise_min", st.cleanup.noise_min},
          {"invalid_clamped", st.cleanup.invalid_clamped}};
}

/// A standalone .exr: lat-long or cross by aspect ratio (envmap/exr_io.h). Bad texels (NaN,
/// Inf, negatives beyond compression noise) make the file invalid; the error counts them.
json info_envmap(const std::string& path) {
  json j = envmap_json(load_envmap(path, "auto"));
  j["type"] = "envmap";
  return j;
}

const char* dtype_name(NpyType t) {
  switch (t) {
    case NpyType::F16:
      return "float16";
    case NpyType::F32:
      return "float32";
    case NpyType::F64:
      return "float64";
    case NpyType::I32:
      return "int32";
    case NpyType::U32:
      return "uint32";
    case NpyType::U8:
      return "uint8";
  }
  return "?";
}

json info_npy(const std::string& path) {
  NpyArray a = read_npy(path);
  std::vector<double> v = a.to_f64();
  size_t nan = 0, inf = 0;
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (double x : v) {
    if (std::isnan(x))
      ++nan;
    else if (std::isinf(x))
      ++inf;
    else {
      lo = std::min(lo, x);
      hi = std::max(hi, x);
    }
  }
  json j = {{"type", "array"},  {"dtype", dtype_name(a.type)},
            {"shape", a.shape}, {"size", a.size()},
            {"nan", nan},       {"inf", inf}};
  j["min"] = lo <= hi ? json(lo) : json(nullptr);  // null when there is no finite value
  j["max"] = lo <= hi ? json(hi) : json(nullptr);
  // What the array looks like to the other stages: [(N+1)², 3] is a light, [V, (N+1)²] transfer.
  if (a.shape.size() == 2) {
    auto order_of = [](size_t k) { return static_cast<long>(sh_order_of(k)); };
    if (a.shape[1] == 3 && order_of(a.shape[0]) >= 0)
      j["looks_like"] = "SH light of order " + std::to_string(order_of(a.shape[0]));
    else if (order_of(a.shape[1]) >= 0 && a.shape[1] > 1)
      j["looks_like"] = "transfer of " + std::to_string(a.shape[0]) + " vertices, order " +
                        std::to_string(order_of(a.shape[1]));
  }
  return j;
}

/// What `prtlab precompute SCENE` would do now, stage by stage: the precompute driver's own
/// plan (precompute/plan.h) — with this executable's lesson and the default cache, so a stage
/// whose result is cached says so.
json stages_json(const PrecomputeInputs& in) {
  const Plan plan = plan_precompute(in, PrecomputeOptions{});
  json st = json::array();
  for (const StageRecord& r : plan.stages)
    st.push_back({{"name", r.name}, {"status", to_string(r.status)}, {"reason", r.reason}});
  return st;
}

/// The header of DIR/name against meta.json's record of it. meta.json is not hashed: an edited
/// shape or dtype there (or an array replaced with its sha256) was printed as if it were the
/// file's. Every file of a generation is a .npy (publish_generation records what it read back).
/// The header alone (read_npy_info): open_generation has just read the whole file for its hash.
void check_listed_header(const Generation& g, const std::string& name) {
  const NpyInfo a = read_npy_info(g.path(name));
  const json& f = g.meta["files"][name];
  auto disagree = [&](const char* field, const std::string& listed, const std::string& header) {
    throw InputError(g.path("meta.json"), "files/" + name + "/" + field,
                     "says " + listed + ", but " + g.path(name) + "'s header says " + header +
                         " (edited since precompute wrote them?): re-run prtlab precompute");
  };
  if (f["shape"] != json(a.shape)) disagree("shape", f["shape"].dump(), json(a.shape).dump());
  if (f["dtype"] != npy_descr(a.type))
    disagree("dtype", f["dtype"].dump(), json(npy_descr(a.type)).dump());
}

/// A precompute DIR: its generation checked (prtdir/prt_dir.h) — every listed file present and
/// of its recorded SHA-256, its .npy header the shape and dtype meta.json lists — and, with a
/// scene, that the arrays were computed for it.
json info_dir(const std::string& path, const std::string& scene_path) {
  SceneKeys expect;
  if (!scene_path.empty()) {
    const Scene scene = load_scene(scene_path);
    const Mesh mesh = build_scene_mesh(scene);
    expect = scene_keys(scene, mesh, build_scene_envmap(scene));
  }
  Generation g = open_generation(path, {}, {});
  std::vector<std::string> names;
  for (const auto& [name, _] : g.meta["files"].items()) names.push_back(name);
  g = open_generation(path, names, expect);
  json files = json::array();
  for (const std::string& n : names) {
    const json& f = g.meta["files"][n];
    check_listed_header(g, n);
    files.push_back(
        {{"name", n}, {"shape", f["shape"]}, {"dtype", f["dtype"]}, {"sha256", f["sha256"]}});
  }
  json j = {
      {"type", "precompute directory"}, {"files", files}, {"scene_checked", !scene_path.empty()}};
  for (const char* k :
       {"scene", "order", "modes", "samples", "bounces", "seed", "vertices", "lesson", "stages"})
    if (g.meta.contains(k)) j[k] = g.meta[k];
  return j;
}

json info_scene(const std::string& path, const Lesson& lesson) {
  Scene s = load_scene(path);
  std::vector<std::string> warnings;
  json j = {{"type", "scene"}, {"name", s.name}};

  json mats = json::array();
  for (const auto& m : s.materials)
    mats.push_back({{"name", m.name}, {"type", m.type}, {"albedo", m.albedo}});
  j["materials"] = mats;

  json objs = json::array();
  Mesh all;
  for (size_t i = 0; i < s.objects.size(); ++i) {
    const SceneObject& o = s.objects[i];
    Mesh m = build_object_mesh(s, i, &warnings);
    json oj = mesh_json(m);
    oj["name"] = o.name;
    oj["source"] = o.mesh.empty() ? "primitive:" + o.primitive : o.mesh;
    oj["material"] = s.materials[static_cast<size_t>(o.material)].name;
    objs.push_back(oj);
    append_object_mesh(s, i, m, all);  // the scene's vertex limit, before the next object
  }
  all.source = path;
  j["objects"] = objs;
  j["mesh"] = mesh_json(all);

  // The envmap is built once, for its facts and for the plan. The facts (min, max, mean, power)
  // are those of the texels, and the plan's cache keys hash the texels (prtdir scene_keys), so
  // a procedural map is baked in full. info baked it twice (here and in the plan's inputs):
  // 2 x 1.2 GB of texels and twice the time for a resolution-4096 cubemap.
  const PrecomputeInputs in = load_precompute_inputs(s, lesson);
  j["envmap"] = envmap_json(in.env);

  json modes = json::array();
  for (TransferMode m : s.prt.modes) modes.push_back(to_string(m));
  j["prt"] = {{"order", s.prt.order},     {"coeffs", sh_count(s.prt.order)}, {"modes", modes},
              {"samples", s.prt.samples}, {"bounces", s.prt.bounces},        {"seed", s.prt.seed}};
  j["stages"] = stages_json(in);
  j["camera"] = {{"eye", vec_json(s.camera.eye)}, {"target", vec_json(s.camera.target)},
                 {"up", vec_json(s.camera.up)},   {"fov_deg", s.camera.fov_deg},
                 {"width", s.camera.width},       {"height", s.camera.height}};
  j["render"] = {{"exposure", s.render.exposure},
                 {"light_rotation_deg", vec_json(s.render.light_rotation_deg)}};
  j["warnings"] = warnings;
  return j;
}

std::string lower_extension(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext;
}

int run_info(const Context& ctx, const std::vector<std::string>& argv) {
  Args args(argv, {"--scene"}, {"--json"});
  args.expect_positional(1, "one PATH");
  const std::string path = args.positional()[0];
  const std::string ext = lower_extension(path);
  std::function<json(const std::string&)> summarise;
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec))
    summarise = [&](const std::string& p) { return info_dir(p, args.get("--scene")); };
  else if (args.has("--scene"))
    throw UsageError{
        "--scene SCENE goes with a precompute DIR (it checks what DIR was computed for)"};
  else if (ext == ".json")
    summarise = [&](const std::string& p) { return info_scene(p, ctx.lesson); };
  else if (ext == ".gltf" || ext == ".glb" || ext == ".obj")
    summarise = info_mesh;
  else if (ext == ".exr")
    summarise = info_envmap;
  else if (ext == ".npy")
    summarise = info_npy;
  else
    throw UsageError{"cannot tell the file type of '" + path +
                     "' (expected .json, .gltf, .glb, .obj, .exr, .npy or a precompute DIR)"};
  json j;
  try {
    j = summarise(path);
  } catch (const InputError& e) {
    if (args.has("--json")) {
      json err = {{"file", path},
                  {"valid", false},
                  {"error", {{"file", e.file()}, {"field", e.field()}, {"what", e.reason()}}},
                  {"message", e.what()}};
      std::printf("%s\n", err.dump(2, ' ', false, json::error_handler_t::replace).c_str());
    }
    std::fprintf(stderr, "prtlab info: invalid: %s\n", e.what());
    return 1;
  }
  j["file"] = path;
  j["valid"] = true;
  if (args.has("--json"))
    std::printf("%s\n", j.dump(2, ' ', false, json::error_handler_t::replace).c_str());
  else
    print_info_text(path, j);
  return 0;
}

}  // namespace

Command command_info() {
  return {"info", "validate and summarise a scene, mesh, envmap or array",
          "prtlab info PATH [--json] [--scene SCENE]",
          "  PATH     a scene (.json: validated fully, meshes loaded and envmap built, and the\n"
          "           precompute stages it would run now), a mesh (.gltf, .glb, .obj), an\n"
          "           environment map (.exr), an array (.npy) or a precompute DIR (its meta.json\n"
          "           and every file it lists, checked against their SHA-256)\n"
          "  --scene SCENE  with a DIR: also check that DIR was computed for SCENE\n"
          "  --json   print the summary as one JSON object (on an invalid file:\n"
          "           {\"valid\": false, \"error\": {\"file\", \"field\", \"what\"}})\n"
          "Exit status: 0 valid, 1 invalid (the error is printed), 2 bad arguments.",
          run_info};
}

}  // namespace prt::cli
