#include "mesh/procedural_mesh.h"

#include <cmath>
#include <cstdio>
#include <functional>
#include <numbers>

#include <glm/geometric.hpp>

#include "core/error.h"
#include "core/limits.h"

namespace prt {

namespace {

void finish(Mesh& m, const std::string& name) {
  m.vertex_material.assign(m.positions.size(), 0);
  m.source = "procedural:" + name;
}

/// Adds a grid of (n+1)² vertices p(u, v) = origin + u·du + v·dv for u, v in [0, 1], normal
/// `normal`, two triangles per cell wound so that they face `normal` (du × dv must be parallel
/// to normal, either sign: the winding is chosen from the sign).
void add_grid(Mesh& m, const glm::dvec3& origin, const glm::dvec3& du, const glm::dvec3& dv,
              const glm::dvec3& normal, int n) {
  const uint32_t base = uint32_t(m.positions.size());
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i) {
      m.positions.emplace_back(origin + du * (double(i) / n) + dv * (double(j) / n));
      m.normals.emplace_back(normal);
    }
  const bool ccw = glm::dot(glm::cross(du, dv), normal) > 0.0;
  auto at = [&](int i, int j) { return base + uint32_t(j * (n + 1) + i); };
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const uint32_t a = at(i, j), b = at(i + 1, j), c = at(i + 1, j + 1), d = at(i, j + 1);
      if (ccw) {
        m.indices.insert(m.indices.end(), {a, b, c, a, c, d});
      } else {
        m.indices.insert(m.indices.end(), {a, c, b, a, d, c});
      }
    }
}

/// The six faces of a cube of edge s centred at c, each with its normal ±axis times `sign`
/// (+1 outward, −1 inward); skip_top leaves out the +Y face.
void add_box_faces(Mesh& m, const glm::dvec3& c, double s, int n, double sign, bool skip_top) {
  const double h = s / 2;
  for (int axis = 0; axis < 3; ++axis)
    for (int side = -1; side <= 1; side += 2) {
      if (skip_top && axis == 1 && side == 1) continue;
      glm::dvec3 normal(0.0), du(0.0), dv(0.0);
      normal[axis] = side;
      du[(axis + 1) % 3] = s;
      dv[(axis + 2) % 3] = s;
      const glm::dvec3 origin = c + normal * h - du * 0.5 - dv * 0.5;
      add_grid(m, origin, du, dv, normal * sign, n);
    }
}

}  // namespace

Mesh make_sphere(double radius, int segments, int rings) {
  PRT_ASSERT(segments >= 3 && rings >= 2 && radius > 0, "make_sphere: bad parameters");
  Mesh m;
  // Vertex 0: north pole (+Y); then rings − 1 latitude circles; last: south pole.
  auto add = [&](const glm::dvec3& unit) {
    m.positions.emplace_back(unit * radius);
    m.normals.emplace_back(unit);
  };
  add({0, 1, 0});
  for (int r = 1; r < rings; ++r) {
    const double theta = std::numbers::pi * r / rings;  // polar angle from +Y
    for (int s = 0; s < segments; ++s) {
      const double phi = 2 * std::numbers::pi * s / segments;
      add({std::sin(theta) * std::cos(phi), std::cos(theta), -std::sin(theta) * std::sin(phi)});
    }
  }
  add({0, -1, 0});
  const uint32_t south = uint32_t(m.positions.size() - 1);
  auto ring = [&](int r, int s) { return uint32_t(1 + (r - 1) * segments + (s % segments)); };
  // φ increases counter-clockwise seen from +Y (x → −z), so (pole, s, s+1) faces outward.
  for (int s = 0; s < segments; ++s)
    m.indices.insert(m.indices.end(), {0u, ring(1, s), ring(1, s + 1)});
  for (int r = 1; r + 1 < rings; ++r)
    for (int s = 0; s < segments; ++s) {
      const uint32_t a = ring(r, s), b = ring(r + 1, s), c = ring(r + 1, s + 1), d = ring(r, s + 1);
      m.indices.insert(m.indices.end(), {a, b, c, a, c, d});
    }
  for (int s = 0; s < segments; ++s)
    m.indices.insert(m.indices.end(), {south, ring(rings - 1, s + 1), ring(rings - 1, s)});
  finish(m, "sphere");
  return m;
}

Mesh make_plane(double size, int divisions) {
  PRT_ASSERT(size > 0 && divisions >= 1, "make_plane: bad parameters");
  Mesh m;
  add_grid(m, {-size / 2, 0, -size / 2}, {size, 0, 0}, {0, 0, size}, {0, 1, 0}, divisions);
  finish(m, "plane");
  return m;
}

Mesh make_box(double size, int divisions) {
  PRT_ASSERT(size > 0 && divisions >= 1, "make_box: bad parameters");
  Mesh m;
  add_box_faces(m, glm::dvec3(0.0), size, divisions, +1.0, false);
  finish(m, "box");
  return m;
}

Mesh make_torus(double R, double r, int segments, int sides) {
  PRT_ASSERT(R > r && r > 0 && segments >= 3 && sides >= 3, "make_torus: bad parameters");
  Mesh m;
  for (int s = 0; s < segments; ++s) {
    const double phi = 2 * std::numbers::pi * s / segments;
    const glm::dvec3 radial(std::cos(phi), 0, -std::sin(phi));  // counter-clockwise from +Y
    for (int k = 0; k < sides; ++k) {
      const double psi = 2 * std::numbers::pi * k / sides;
      const glm::dvec3 n = radial * std::cos(psi) + glm::dvec3(0, 1, 0) * std::sin(psi);
      m.positions.emplace_back(radial * R + n * r);
      m.normals.emplace_back(n);
    }
  }
  auto at = [&](int s, int k) { return uint32_t((s % segments) * sides + (k % sides)); };
  for (int s = 0; s < segments; ++s)
    for (int k = 0; k < sides; ++k) {
      // ∂P/∂φ × ∂P/∂ψ points along +n (outward; at φ = ψ = 0 it is (0,0,−1) × (0,1,0) = +x),
      // so each cell is wound (s,k) → (s+1,k) → (s+1,k+1).
      const uint32_t a = at(s, k), b = at(s + 1, k), c = at(s + 1, k + 1), d = at(s, k + 1);
      m.indices.insert(m.indices.end(), {a, b, c, a, c, d});
    }
  finish(m, "torus");
  return m;
}

Mesh make_sphere_on_plane(double radius, double plane_size, int plane_divisions, int segments,
                          int rings) {
  Mesh m = make_plane(plane_size, plane_divisions);
  Mesh sphere = make_sphere(radius, segments, rings);
  for (glm::vec3& p : sphere.positions) p.y += float(radius);
  m.append(sphere);
  m.source = "procedural:sphere-on-plane";
  return m;
}

Mesh make_closed_box(double size, int divisions) {
  PRT_ASSERT(size > 0 && divisions >= 1, "make_closed_box: bad parameters");
  Mesh m;
  add_box_faces(m, glm::dvec3(0.0), size, divisions, -1.0, false);
  finish(m, "closed-box");
  return m;
}

Mesh make_open_box_with_object(double size, int divisions, double object_radius, int segments,
                               int rings) {
  PRT_ASSERT(size > 0 && divisions >= 1 && object_radius > 0 && object_radius < size / 2,
             "make_open_box_with_object: bad parameters");
  Mesh m;
  add_box_faces(m, glm::dvec3(0, size / 2, 0), size, divisions, -1.0, true);
  finish(m, "open-box");
  Mesh sphere = make_sphere(object_radius, segments, rings);
  for (glm::vec3& p : sphere.positions) p.y += float(object_radius);
  m.append(sphere);
  return m;
}

// ---------------------------------------------------------------------------------------------
// Registry

namespace {

struct Entry {
  PrimitiveInfo info;
  std::function<Mesh(const std::map<std::string, double>&)> build;
  /// The vertex count build() would make, computed before anything is allocated.
  std::function<uint64_t(const std::map<std::string, double>&)> vertices;
};

/// Vertices of make_sphere, make_plane (a grid of n cells a side) and make_torus.
uint64_t sphere_vertices(double segments, double rings) {
  return 2 + uint64_t(rings - 1) * uint64_t(segments);
}
uint64_t grid_vertices(double n) { return uint64_t(n + 1) * uint64_t(n + 1); }

constexpr double kMaxCount = 4096;
constexpr double kMinSize = 1e-6, kMaxSize = 1e6;  // lengths: radius, size, ...

const std::vector<Entry>& entries() {
  using P = PrimitiveParam;
  static const std::vector<Entry> table = [] {
    auto I = [](const std::string& n, double d, double lo, const std::string& doc) {
      return P{n, d, lo, true, doc};
    };
    auto R = [](const std::string& n, double d, const std::string& doc) {
      return P{n, d, 0.0, false, doc};
    };
    auto i = [](const std::map<std::string, double>& p, const char* k) { return int(p.at(k)); };
    std::vector<Entry> t;
    t.push_back({{"sphere",
                  "UV sphere centred at the origin",
                  {R("radius", 1, "sphere radius"), I("segments", 64, 3, "vertices around Y"),
                   I("rings", 32, 2, "latitude bands, pole to pole")}},
                 [=](const auto& p) {
                   return make_sphere(p.at("radius"), i(p, "segments"), i(p, "rings"));
                 },
                 [](const auto& p) { return sphere_vertices(p.at("segments"), p.at("rings")); }});
    t.push_back({{"plane",
                  "square in y = 0, normal +Y",
                  {R("size", 4, "side length"), I("divisions", 32, 1, "grid cells per side")}},
                 [=](const auto& p) { return make_plane(p.at("size"), i(p, "divisions")); },
                 [](const auto& p) { return grid_vertices(p.at("divisions")); }});
    t.push_back({{"box",
                  "cube centred at the origin, outward normals",
                  {R("size", 1, "edge length"), I("divisions", 8, 1, "grid cells per face side")}},
                 [=](const auto& p) { return make_box(p.at("size"), i(p, "divisions")); },
                 [](const auto& p) { return 6 * grid_vertices(p.at("divisions")); }});
    t.push_back(
        {{"torus",
          "torus around Y in y = 0",
          {R("major_radius", 1, "radius of the tube's centre circle"),
           R("minor_radius", 0.25, "tube radius (< major_radius)"),
           I("segments", 64, 3, "vertices around Y"),
           I("sides", 32, 3, "vertices around the tube")}},
         [=](const auto& p) {
           return make_torus(p.at("major_radius"), p.at("minor_radius"), i(p, "segments"),
                             i(p, "sides"));
         },
         [](const auto& p) { return uint64_t(p.at("segments")) * uint64_t(p.at("sides")); }});
    t.push_back({{"sphere-on-plane",
                  "sphere resting on a plane at y = 0 (shadows)",
                  {R("radius", 1, "sphere radius"), R("plane_size", 6, "plane side length"),
                   I("plane_divisions", 64, 1, "plane grid cells per side"),
                   I("segments", 64, 3, "sphere vertices around Y"),
                   I("rings", 32, 2, "sphere latitude bands")}},
                 [=](const auto& p) {
                   return make_sphere_on_plane(p.at("radius"), p.at("plane_size"),
                                               i(p, "plane_divisions"), i(p, "segments"),
                                               i(p, "rings"));
                 },
                 [](const auto& p) {
                   return grid_vertices(p.at("plane_divisions")) +
                          sphere_vertices(p.at("segments"), p.at("rings"));
                 }});
    t.push_back({{"open-box",
                  "box open at +Y, inward normals, floor y = 0, sphere inside",
                  {R("size", 2, "edge length"), I("divisions", 16, 1, "grid cells per face side"),
                   R("object_radius", 0.5, "radius of the sphere on the floor (< size/2)"),
                   I("segments", 48, 3, "sphere vertices around Y"),
                   I("rings", 24, 2, "sphere latitude bands")}},
                 [=](const auto& p) {
                   return make_open_box_with_object(p.at("size"), i(p, "divisions"),
                                                    p.at("object_radius"), i(p, "segments"),
                                                    i(p, "rings"));
                 },
                 [](const auto& p) {
                   return 5 * grid_vertices(p.at("divisions")) +
                          sphere_vertices(p.at("segments"), p.at("rings"));
                 }});
    t.push_back({{"closed-box",
                  "closed cube centred at the origin, inward normals (a room)",
                  {R("size", 2, "edge length"), I("divisions", 16, 1, "grid cells per face side")}},
                 [=](const auto& p) { return make_closed_box(p.at("size"), i(p, "divisions")); },
                 [](const auto& p) { return 6 * grid_vertices(p.at("divisions")); }});
    return t;
  }();
  return table;
}

std::string fmt(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

}  // namespace

const std::vector<PrimitiveInfo>& primitive_registry() {
  static const std::vector<PrimitiveInfo> infos = [] {
    std::vector<PrimitiveInfo> v;
    for (const Entry& e : entries()) v.push_back(e.info);
    return v;
  }();
  return infos;
}

Mesh make_primitive(const std::string& name, const std::map<std::string, double>& params,
                    const std::string& source_for_errors) {
  // "scene.json: /objects/2" → file "scene.json", pointer "/objects/2".
  std::string file = source_for_errors, prefix;
  const size_t split = source_for_errors.rfind(": /");
  if (split != std::string::npos) {
    file = source_for_errors.substr(0, split);
    prefix = source_for_errors.substr(split + 2);
  }
  const std::string sep = prefix.empty() ? "" : "/";
  const std::string name_field = prefix + sep + "primitive";
  auto param_field = [&](const std::string& p) { return prefix + sep + "params/" + p; };

  const Entry* entry = nullptr;
  std::string names;
  for (const Entry& e : entries()) {
    if (e.info.name == name) entry = &e;
    names += (names.empty() ? "" : ", ") + e.info.name;
  }
  if (!entry)
    throw InputError(file, name_field,
                     "unknown primitive \"" + name + "\" (expected one of: " + names + ")");

  std::map<std::string, double> values;
  std::string valid;
  for (const PrimitiveParam& p : entry->info.params) {
    values[p.name] = p.default_value;
    valid += (valid.empty() ? "" : ", ") + p.name + " (default " + fmt(p.default_value) + ")";
  }
  for (const auto& [key, value] : params) {
    auto it = values.find(key);
    if (it == values.end())
      throw InputError(file, param_field(key),
                       "unknown parameter for \"" + name + "\" (valid: " + valid + ")");
    it->second = value;
  }
  for (const PrimitiveParam& p : entry->info.params) {
    const double v = values[p.name];
    if (!std::isfinite(v))
      throw InputError(file, param_field(p.name), "must be a finite number, got " + fmt(v));
    if (p.integer) {
      if (v != std::floor(v) || v < p.min_value || v > kMaxCount)
        throw InputError(file, param_field(p.name),
                         "must be a whole number in [" + fmt(p.min_value) + ", " + fmt(kMaxCount) +
                             "], got " + fmt(v));
    } else if (!(v > p.min_value) || !(v >= kMinSize) || v > kMaxSize) {
      // Before: any positive size was taken; radius 1e-300 is 0 in float32, so every position
      // was the origin (a sphere drawn as nothing, exit 0). Twelve decades, as transform/scale.
      throw InputError(file, param_field(p.name), "must be in [1e-6, 1e6], got " + fmt(v));
    }
  }
  if (name == "torus" && !(values["minor_radius"] < values["major_radius"]))
    throw InputError(file, param_field("minor_radius"),
                     "must be smaller than major_radius (" + fmt(values["major_radius"]) +
                         "), got " + fmt(values["minor_radius"]));
  if (name == "open-box" && !(values["object_radius"] < values["size"] / 2))
    throw InputError(file, param_field("object_radius"),
                     "must be smaller than size/2 (" + fmt(values["size"] / 2) + "), got " +
                         fmt(values["object_radius"]));
  // Counts up to kMaxCount each still make 6·4097² ≈ 10⁸ vertices (a box): checked against the
  // mesh limit before a byte is allocated, as a loaded mesh's declared counts are.
  const uint64_t vertices = entry->vertices(values);
  if (vertices > limit_value(Limit::MeshVertices))
    throw InputError(file, prefix + sep + "params",
                     "\"" + name + "\" with these parameters has " + std::to_string(vertices) +
                         " vertices; " + limit_note(Limit::MeshVertices));
  return entry->build(values);
}

}  // namespace prt
