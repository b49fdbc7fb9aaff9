// Scene files → Scene (scene/scene.h). The schema is documented in docs/scenes.md; this file
// is its executable form: one parse_* function per JSON object, each listing its keys.
// Long on purpose: the schema's one parser, read top to bottom beside docs/scenes.md; split, its
// class would move to a header that nothing else includes.
#include <algorithm>
#include <cmath>
#include <filesystem>

#include <nlohmann/json.hpp>

#include "core/error.h"
#include "core/file_io.h"
#include "core/json_parse.h"
#include "core/limits.h"
#include "scene/json_reader.h"
#include "scene/scene.h"
#include "scene/transform.h"

namespace prt {
namespace {

using json = nlohmann::json;
namespace fs = std::filesystem;

// Limits (docs/scenes.md). Order 30 keeps (N+1)² = 961 coefficients per vertex: float32
// transfer arrays of a 100k-vertex mesh are then 384 MB — beyond it nothing is "low frequency".
constexpr int64_t kMaxOrder = 30;
constexpr int64_t kMaxSamples = 1000000;
constexpr int64_t kMaxBounces = 64;
constexpr int64_t kMaxImageSize = 8192;
constexpr int64_t kMaxEnvResolution = 4096;  // make_procedural_envmap's limit
constexpr double kMaxExposureStops = 64;
constexpr double kMinScale = 1e-12, kMaxScale = 1e12;  // transform/scale, per component
// camera/fov_deg. Below 0.1° a pixel of an 8192-line image spans less than 2.2e-7 of the
// distance to the target, two float32 ulps: neighbouring pixels see the same float positions
// (and fov 1e-300 became tan(0) = 0 in float, an infinite projection, every pixel NaN). Near 180°
// the float half-angle rounds to π/2 and the tangent's sign can flip; 179° keeps clear of it.
constexpr double kMinFovDeg = 0.1, kMaxFovDeg = 179;
// Euler angles (transform/rotate_deg, render/light_rotation_deg): one turn either way reaches
// every rotation; an angle of 1e300° is a typo (doubles there are 1e284° apart), not a rotation.
constexpr double kMaxAngleDeg = 360;

/// The material an object without "material" gets (created on demand when not defined).
constexpr const char* kDefaultMaterial = "default";

class SceneParser {
 public:
  SceneParser(const std::string& file, const std::string& base_dir)
      : r_(file), base_dir_(base_dir) {}

  Scene parse(const json& j);

 private:
  std::string resolve(const json& v, const std::string& ptr) const;
  void parse_envmap(const json& j, const std::string& ptr, EnvSpec& env) const;
  void parse_materials(const json& j, const std::string& ptr, std::vector<Material>& out) const;
  void parse_objects(const json& j, const std::string& ptr, Scene& scene) const;
  glm::dmat4 parse_transform(const json& j, const std::string& ptr) const;
  void parse_prt(const json& j, const std::string& ptr, PrtSettings& prt) const;
  void parse_camera(const json& j, const std::string& ptr, Camera& cam) const;
  /// XYZ Euler angles in degrees, each within ±kMaxAngleDeg.
  glm::dvec3 angles(const json& v, const std::string& ptr) const;
  void parse_render(const json& j, const std::string& ptr, RenderSettings& rs) const;
  std::map<std::string, double> parse_params(const json& j, const std::string& ptr) const;

  JsonReader r_;
  std::string base_dir_;
};

std::string SceneParser::resolve(const json& v, const std::string& ptr) const {
  std::string s = r_.string(v, ptr);
  if (s.empty()) r_.fail(ptr, "expected a file path, got an empty string");
  fs::path p(s);
  if (p.is_relative() && !base_dir_.empty()) p = fs::path(base_dir_) / p;
  std::string resolved = p.lexically_normal().string();
  std::error_code ec;
  const fs::file_status st = fs::status(resolved, ec);  // follows symlinks
  if (!fs::exists(st)) {
    // The real assets are unpacked from Debian packages, not shipped: say which target does it.
    const std::string hint =
        resolved.find("assets/models/") != std::string::npos    ? " (run `make models`)"
        : resolved.find("assets/envmaps/") != std::string::npos ? " (run `make envmaps`)"
                                                                : "";
    r_.fail(ptr, "file not found: \"" + s + "\" (resolved to " + resolved + ")" + hint);
  }
  if (!fs::is_regular_file(st))  // a FIFO would block the loader, a device never end
    r_.fail(ptr, "\"" + s + "\" (resolved to " + resolved + ") is " +
                     (fs::is_directory(st) ? "a directory" : "a FIFO, socket or device") +
                     ", not a regular file");
  return resolved;
}

std::map<std::string, double> SceneParser::parse_params(const json& j,
                                                        const std::string& ptr) const {
  if (!j.is_object()) r_.fail(ptr, "expected an object of numbers, got " + JsonReader::describe(j));
  std::map<std::string, double> out;
  for (auto it = j.begin(); it != j.end(); ++it)
    out[it.key()] = r_.number(it.value(), JsonReader::child(ptr, it.key()));
  return out;
}

void SceneParser::parse_envmap(const json& j, const std::string& ptr, EnvSpec& env) const {
  r_.check_object(
      j, ptr, {"file", "layout", "faces", "procedural", "resolution", "params", "clamp_invalid"});
  const char* sources[] = {"file", "faces", "procedural"};
  std::vector<std::string> given;
  for (const char* s : sources)
    if (JsonReader::find(j, s)) given.emplace_back(s);
  if (given.empty()) r_.fail(ptr, "needs one of \"file\", \"faces\" or \"procedural\"");
  if (given.size() > 1)
    r_.fail(ptr, "has both \"" + given[0] + "\" and \"" + given[1] + "\"; give exactly one source");
  auto only_with = [&](const char* key, const char* source) {
    if (JsonReader::find(j, key) && given[0] != source)
      r_.fail(JsonReader::child(ptr, key), std::string("only applies to \"") + source +
                                               "\" (this envmap uses \"" + given[0] + "\")");
  };
  only_with("layout", "file");
  only_with("resolution", "procedural");
  only_with("params", "procedural");

  if (const json* f = JsonReader::find(j, "file")) env.file = resolve(*f, ptr + "/file");
  if (const json* l = JsonReader::find(j, "layout")) {
    env.layout = r_.string(*l, ptr + "/layout");
    if (env.layout != "latlong" && env.layout != "cubemap-cross")
      r_.fail(ptr + "/layout",
              "unknown layout \"" + env.layout + "\" (expected latlong or cubemap-cross)");
  }
  if (const json* f = JsonReader::find(j, "faces")) {
    const std::string fp = ptr + "/faces";
    if (!f->is_array() || f->size() != 6)
      r_.fail(fp, "expected an array of 6 file paths (+X, -X, +Y, -Y, +Z, -Z), got " +
                      JsonReader::describe(*f));
    for (size_t i = 0; i < 6; ++i) env.faces.push_back(resolve((*f)[i], JsonReader::child(fp, i)));
  }
  if (const json* p = JsonReader::find(j, "procedural")) {
    env.procedural = r_.string(*p, ptr + "/procedural");
    if (env.procedural.empty()) r_.fail(ptr + "/procedural", "expected a procedural envmap name");
  }
  if (const json* res = JsonReader::find(j, "resolution"))
    env.resolution = static_cast<int>(r_.integer(*res, ptr + "/resolution", 1, kMaxEnvResolution));
  if (const json* p = JsonReader::find(j, "params")) env.params = parse_params(*p, ptr + "/params");
  if (const json* c = JsonReader::find(j, "clamp_invalid"))
    env.clamp_invalid = r_.boolean(*c, ptr + "/clamp_invalid");
}

void SceneParser::parse_materials(const json& j, const std::string& ptr,
                                  std::vector<Material>& out) const {
  if (!j.is_object())
    r_.fail(ptr, "expected an object mapping names to materials, got " + JsonReader::describe(j));
  for (auto it = j.begin(); it != j.end(); ++it) {  // nlohmann keeps keys sorted: stable indices
    const std::string mp = JsonReader::child(ptr, it.key());
    if (it.key().empty()) r_.fail(mp, "a material needs a non-empty name");
    const json& m = it.value();
    r_.check_object(m, mp, {"type", "albedo", "exponent"});
    Material mat;
    mat.name = it.key();
    if (const json* t = JsonReader::find(m, "type")) {
      mat.type = r_.string(*t, mp + "/type");
      if (mat.type != "diffuse" && mat.type != "glossy")
        r_.fail(mp + "/type",
                "unknown material type \"" + mat.type + "\" (expected diffuse or glossy)");
    }
    if (const json* e = JsonReader::find(m, "exponent")) {  // glossy: docs/glossy.md
      if (mat.type != "glossy")
        r_.fail(mp + "/exponent",
                "only glossy materials have an exponent (add \"type\": \"glossy\")");
      mat.exponent = r_.number(*e, mp + "/exponent");
      if (!(mat.exponent >= 0 && mat.exponent <= 1e5))  // glossy/phong_lobe.h kMaxPhongExponent
        r_.fail(mp + "/exponent", "must be in [0, 100000], got " + e->dump());
    }
    if (const json* a = JsonReader::find(m, "albedo")) {
      mat.albedo = r_.number(*a, mp + "/albedo");
      if (mat.albedo < 0) r_.fail(mp + "/albedo", "must be in [0, 1), got " + a->dump());
      if (mat.albedo >= 1)
        r_.fail(mp + "/albedo",
                "must be in [0, 1), got " + a->dump() +
                    ": a surface reflecting all the light it receives makes interreflection "
                    "diverge (the bounce series would not converge)");
    }
    out.push_back(mat);
  }
}

glm::dmat4 SceneParser::parse_transform(const json& j, const std::string& ptr) const {
  r_.check_object(j, ptr, {"translate", "rotate_deg", "scale"});
  glm::dvec3 t(0.0), rot(0.0), s(1.0);
  if (const json* v = JsonReader::find(j, "translate")) {
    t = r_.vec3(*v, ptr + "/translate");
    for (int c = 0; c < 3; ++c)  // as mesh coordinates and the camera (core/limits.h)
      if (std::fabs(t[c]) > kMaxCoordinateMagnitude)
        r_.fail(JsonReader::child(ptr + "/translate", static_cast<size_t>(c)),
                "must be within ±" + format_limit(kMaxCoordinateMagnitude) + ", got " +
                    format_number(t[c]));
  }
  if (const json* v = JsonReader::find(j, "rotate_deg")) rot = angles(*v, ptr + "/rotate_deg");
  if (const json* v = JsonReader::find(j, "scale")) {
    const std::string sp = ptr + "/scale";
    if (v->is_number())
      s = glm::dvec3(r_.number(*v, sp));
    else if (v->is_array())
      s = r_.vec3(*v, sp);
    else
      r_.fail(sp, "expected a number or an array of 3 numbers, got " + JsonReader::describe(*v));
    for (int i = 0; i < 3; ++i) {
      const std::string at = v->is_array() ? JsonReader::child(sp, static_cast<size_t>(i)) : sp;
      if (!(s[i] > 0))
        r_.fail(at, "must be > 0, got " + format_number(s[i]) +
                        " (zero flattens the object; mirroring is not supported)");
      // Below 1e-12 the normal matrix (the inverse of the scale, cubed in its determinant)
      // leaves double's range and float positions round to a point: scale 1e-120 gave every
      // normal the +Y fallback and every triangle zero area, silently.
      if (s[i] < kMinScale || s[i] > kMaxScale)
        r_.fail(at, "must be in [1e-12, 1e12], got " + format_number(s[i]) +
                        " (a scale outside it collapses the object or overflows its "
                        "coordinates; rescale the mesh file instead)");
    }
  }
  return make_transform(t, rot, s);
}

void SceneParser::parse_objects(const json& j, const std::string& ptr, Scene& scene) const {
  if (!j.is_array()) r_.fail(ptr, "expected an array of objects, got " + JsonReader::describe(j));
  if (j.empty()) r_.fail(ptr, "needs at least one object");
  for (size_t i = 0; i < j.size(); ++i) {
    const std::string op = JsonReader::child(ptr, i);
    const json& o = j[i];
    r_.check_object(o, op, {"name", "mesh", "primitive", "params", "material", "transform"});
    SceneObject obj;
    obj.pointer = op;
    obj.name = "object" + std::to_string(i);
    if (const json* n = JsonReader::find(o, "name")) obj.name = r_.string(*n, op + "/name");
    const json* mesh = JsonReader::find(o, "mesh");
    const json* prim = JsonReader::find(o, "primitive");
    if (!mesh && !prim)
      r_.fail(op, "needs \"mesh\" (a file) or \"primitive\" (a procedural shape)");
    if (mesh && prim) r_.fail(op, "has both \"mesh\" and \"primitive\"; give exactly one");
    if (mesh) obj.mesh = resolve(*mesh, op + "/mesh");
    if (prim) {
      obj.primitive = r_.string(*prim, op + "/primitive");
      if (obj.primitive.empty()) r_.fail(op + "/primitive", "expected a primitive name");
    }
    if (const json* p = JsonReader::find(o, "params")) {
      if (mesh) r_.fail(op + "/params", "only applies to \"primitive\" objects");
      obj.params = parse_params(*p, op + "/params");
    }
    std::string mat = kDefaultMaterial;
    bool implicit = true;
    if (const json* m = JsonReader::find(o, "material")) {
      mat = r_.string(*m, op + "/material");
      implicit = false;
    }
    auto& mats = scene.materials;
    auto it =
        std::find_if(mats.begin(), mats.end(), [&](const Material& x) { return x.name == mat; });
    if (it == mats.end()) {
      if (!implicit) {
        std::string defined;
        for (const auto& x : mats) defined += (defined.empty() ? "" : ", ") + x.name;
        r_.fail(op + "/material", "unknown material \"" + mat +
                                      "\" (defined: " + (defined.empty() ? "none" : defined) + ")");
      }
      Material d;
      d.name = kDefaultMaterial;
      mats.push_back(d);
      it = mats.end() - 1;
    }
    obj.material = static_cast<int>(it - mats.begin());
    if (const json* t = JsonReader::find(o, "transform"))
      obj.transform = parse_transform(*t, op + "/transform");
    scene.objects.push_back(obj);
  }
}

void SceneParser::parse_prt(const json& j, const std::string& ptr, PrtSettings& prt) const {
  r_.check_object(j, ptr,
                  {"order", "modes", "samples", "bounces", "seed", "glossy_precision", "lights",
                   "light_threshold"});
  if (const json* v = JsonReader::find(j, "lights")) {  // docs/hybrid.md
    if (v->is_string()) {
      if (v->get<std::string>() != "auto")
        r_.fail(ptr + "/lights",
                "expected \"auto\" or an integer 0..4, got \"" + v->get<std::string>() + "\"");
      prt.lights = -1;
    } else {
      prt.lights = static_cast<int>(r_.integer(*v, ptr + "/lights", 0, 4));
    }
  }
  if (const json* v = JsonReader::find(j, "light_threshold")) {
    prt.light_threshold = r_.number(*v, ptr + "/light_threshold");
    if (!(prt.light_threshold > 0 && prt.light_threshold <= 1))
      r_.fail(ptr + "/light_threshold", "must be in (0, 1] (a fraction of the map's energy), got " +
                                            JsonReader::describe(*v));
  }
  if (const json* v = JsonReader::find(j, "order"))
    prt.order = static_cast<int>(r_.integer(*v, ptr + "/order", 0, kMaxOrder));
  if (const json* v = JsonReader::find(j, "samples"))
    prt.samples = static_cast<int>(r_.integer(*v, ptr + "/samples", 1, kMaxSamples));
  if (const json* v = JsonReader::find(j, "bounces"))
    prt.bounces = static_cast<int>(r_.integer(*v, ptr + "/bounces", 0, kMaxBounces));
  if (const json* v = JsonReader::find(j, "seed"))
    prt.seed = r_.unsigned_integer(*v, ptr + "/seed");
  if (const json* v = JsonReader::find(j, "glossy_precision")) {  // docs/glossy.md#float16
    const std::string name = r_.string(*v, ptr + "/glossy_precision");
    if (name == "float32")
      prt.glossy_precision = GlossyPrecision::F32;
    else if (name == "float16")
      prt.glossy_precision = GlossyPrecision::F16;
    else
      r_.fail(ptr + "/glossy_precision",
              "unknown precision \"" + name + "\" (expected float32 or float16)");
  }
  if (const json* v = JsonReader::find(j, "modes")) {
    const std::string mp = ptr + "/modes";
    if (!v->is_array())
      r_.fail(mp, "expected an array of mode names, got " + JsonReader::describe(*v));
    if (v->empty()) r_.fail(mp, "needs at least one mode");
    prt.modes.clear();
    for (size_t i = 0; i < v->size(); ++i) {
      const std::string ip = JsonReader::child(mp, i);
      std::string name = r_.string((*v)[i], ip);
      TransferMode m;
      if (!parse_transfer_mode(name, &m)) {
        std::string list;
        for (const auto& n : transfer_mode_names()) list += (list.empty() ? "" : ", ") + n;
        r_.fail(ip, "unknown transfer mode \"" + name + "\" (expected " + list + ")");
      }
      if (std::find(prt.modes.begin(), prt.modes.end(), m) != prt.modes.end())
        r_.fail(ip, "duplicate transfer mode \"" + name + "\"");
      prt.modes.push_back(m);
    }
  }
}

glm::dvec3 SceneParser::angles(const json& v, const std::string& ptr) const {
  const glm::dvec3 a = r_.vec3(v, ptr);
  for (int c = 0; c < 3; ++c)
    if (!(std::fabs(a[c]) <= kMaxAngleDeg))
      r_.fail(JsonReader::child(ptr, static_cast<size_t>(c)),
              "must be within ±360 degrees, got " + format_number(a[c]));
  return a;
}

void SceneParser::parse_camera(const json& j, const std::string& ptr, Camera& cam) const {
  r_.check_object(j, ptr, {"eye", "target", "up", "fov_deg", "width", "height"});
  // Bounded like mesh coordinates (core/limits.h): the camera's float matrices stay finite.
  auto point = [&](const json& v, const std::string& p) {
    const glm::dvec3 x = r_.vec3(v, p);
    for (int c = 0; c < 3; ++c)
      if (std::fabs(x[c]) > kMaxCoordinateMagnitude)
        r_.fail(p + "/" + std::to_string(c), "must be within ±" +
                                                 format_limit(kMaxCoordinateMagnitude) + ", got " +
                                                 format_number(x[c]));
    return x;
  };
  if (const json* v = JsonReader::find(j, "eye")) cam.eye = point(*v, ptr + "/eye");
  if (const json* v = JsonReader::find(j, "target")) cam.target = point(*v, ptr + "/target");
  if (const json* v = JsonReader::find(j, "up")) cam.up = point(*v, ptr + "/up");
  if (const json* v = JsonReader::find(j, "fov_deg")) {
    cam.fov_deg = r_.number(*v, ptr + "/fov_deg");
    if (!(cam.fov_deg >= kMinFovDeg && cam.fov_deg <= kMaxFovDeg))
      r_.fail(ptr + "/fov_deg", "must be in [0.1, 179] degrees, got " + v->dump() +
                                    " (the vertical field of view; 40 is a usual lens)");
  }
  if (const json* v = JsonReader::find(j, "width"))
    cam.width = static_cast<int>(r_.integer(*v, ptr + "/width", 1, kMaxImageSize));
  if (const json* v = JsonReader::find(j, "height"))
    cam.height = static_cast<int>(r_.integer(*v, ptr + "/height", 1, kMaxImageSize));
  const glm::dvec3 view = cam.target - cam.eye;
  const double vlen = std::sqrt(view.x * view.x + view.y * view.y + view.z * view.z);
  if (!(vlen > 0)) r_.fail(ptr + "/target", "must differ from the eye position");
  const glm::dvec3 u = cam.up;
  const double ulen = std::sqrt(u.x * u.x + u.y * u.y + u.z * u.z);
  if (!(ulen > 0)) r_.fail(ptr + "/up", "must not be the zero vector");
  const glm::dvec3 c(view.y * u.z - view.z * u.y, view.z * u.x - view.x * u.z,
                     view.x * u.y - view.y * u.x);
  // |view × up| / (|view||up|) = sin of the angle between them; below 1e-6 the basis is undefined.
  if (std::sqrt(c.x * c.x + c.y * c.y + c.z * c.z) < 1e-6 * vlen * ulen)
    r_.fail(ptr + "/up", "is parallel to the view direction (target - eye)");
}

void SceneParser::parse_render(const json& j, const std::string& ptr, RenderSettings& rs) const {
  r_.check_object(j, ptr, {"exposure", "light_rotation_deg"});
  if (const json* v = JsonReader::find(j, "exposure")) {
    rs.exposure = r_.number(*v, ptr + "/exposure");
    // Stops: 2^±64 times any radiance the limits allow stays finite in the tone map.
    if (!(std::fabs(rs.exposure) <= kMaxExposureStops))
      r_.fail(ptr + "/exposure", "must be in [-64, 64] stops, got " + v->dump());
  }
  if (const json* v = JsonReader::find(j, "light_rotation_deg"))
    rs.light_rotation_deg = angles(*v, ptr + "/light_rotation_deg");
}

Scene SceneParser::parse(const json& j) {
  r_.check_object(
      j, "", {"name", "description", "envmap", "materials", "objects", "prt", "camera", "render"});
  Scene scene;
  scene.path = r_.file();
  scene.name = fs::path(r_.file()).stem().string();
  if (const json* v = JsonReader::find(j, "name")) scene.name = r_.string(*v, "/name");
  if (const json* v = JsonReader::find(j, "description")) r_.string(*v, "/description");
  const json* env = JsonReader::find(j, "envmap");
  if (!env) r_.fail("/envmap", "missing: a scene needs an environment map");
  parse_envmap(*env, "/envmap", scene.envmap);
  if (const json* v = JsonReader::find(j, "materials"))
    parse_materials(*v, "/materials", scene.materials);
  const json* objs = JsonReader::find(j, "objects");
  if (!objs) r_.fail("/objects", "missing: a scene needs at least one object");
  parse_objects(*objs, "/objects", scene);
  if (const json* v = JsonReader::find(j, "prt")) parse_prt(*v, "/prt", scene.prt);
  if (const json* v = JsonReader::find(j, "camera")) parse_camera(*v, "/camera", scene.camera);
  if (const json* v = JsonReader::find(j, "render")) parse_render(*v, "/render", scene.render);
  return scene;
}

}  // namespace

Scene parse_scene(const json& j, const std::string& path_for_errors, const std::string& base_dir) {
  return SceneParser(path_for_errors, base_dir).parse(j);
}

Scene load_scene(const std::string& path) {
  // Depth, syntax and number-range errors with the position or the JSON pointer
  // (core/json_parse.h).
  const std::string text = read_file(path);
  const json j = parse_json(text, path);
  check_unique_keys(text, path);
  return parse_scene(j, path, fs::path(path).parent_path().string());
}

}  // namespace prt
