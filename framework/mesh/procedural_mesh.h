// prtlab/mesh/procedural_mesh.h — deterministic test and demo shapes, and their registry.
//
// Every shape is built from closed-form vertex positions (no randomness), with analytic unit
// normals, counter-clockwise winding seen from the normal side (mesh.h), vertex_material 0 and
// source "procedural:<name>". Axes: +Y is up; planes and floors lie in y = 0.
//
//   shape            topology                               normals
//   sphere           UV sphere: one vertex per pole, rings−1  outward, p/|p|
//                    latitude circles of `segments` vertices
//                    (seam shared): closed, χ = 2
//   plane            (divisions+1)² grid, [−s/2, s/2]² in XZ  +Y
//   box              6 faces, each a (divisions+1)² grid,     outward, per face
//                    vertices split per face (welded: χ = 2)
//   torus            segments × sides grid, seams shared,     outward from the tube's centre
//                    closed, χ = 0                            circle
//   closed-box       box with inward normals and winding      inward (a room seen from inside)
//   open-box         closed-box without its top (+Y) face,    inward, sphere outward
//                    floor at y = 0, plus a sphere on the
//                    floor
//   sphere-on-plane  sphere resting on a plane at y = 0       sphere outward, plane +Y
//
// A UV sphere (not an icosphere) was chosen because its vertex count and layout follow directly
// from (segments, rings), which makes counts and per-vertex results easy to predict in tests;
// triangles are smaller near the poles, which per-vertex transfer does not mind.
//
// The registry make_primitive() is what scene files use ("primitive": "sphere", "params": {...}).
// Its parameter names and defaults (integers must be whole numbers):
//   sphere:          radius 1, segments 64 (≥ 3), rings 32 (≥ 2)
//   plane:           size 4, divisions 32 (≥ 1)
//   box:             size 1, divisions 8 (≥ 1)
//   torus:           major_radius 1, minor_radius 0.25 (< major_radius), segments 64 (≥ 3),
//                    sides 32 (≥ 3)
//   sphere-on-plane: radius 1, plane_size 6, plane_divisions 64, segments 64, rings 32
//   open-box:        size 2, divisions 16, object_radius 0.5 (< size/2), segments 48, rings 24
//   closed-box:      size 2, divisions 16
// Counts are capped at 4096 per parameter (a typo like 1e6 should not allocate gigabytes).
#pragma once

#include <map>
#include <string>
#include <vector>

#include "mesh/mesh.h"

namespace prt {

/// UV sphere of `radius` centred at the origin: 2 + segments·(rings − 1) vertices,
/// 2·segments·(rings − 1) triangles. Preconditions: segments ≥ 3, rings ≥ 2, radius > 0.
Mesh make_sphere(double radius = 1.0, int segments = 64, int rings = 32);

/// Square of side `size` in y = 0 centred at the origin, normal +Y, divisions² quads split into
/// two triangles each: (divisions+1)² vertices. Preconditions: size > 0, divisions ≥ 1.
Mesh make_plane(double size = 4.0, int divisions = 32);

/// Axis-aligned cube of edge `size` centred at the origin, outward normals, each face a
/// divisions × divisions grid with its own vertices: 6·(divisions+1)² vertices.
Mesh make_box(double size = 1.0, int divisions = 8);

/// Torus around the Y axis: tube centre circle of radius R in y = 0, tube radius r < R.
/// segments around Y, sides around the tube: segments·sides vertices, 2× as many triangles.
Mesh make_torus(double R = 1.0, double r = 0.25, int segments = 64, int sides = 32);

/// Sphere of `radius` centred at (0, radius, 0), touching a plane (make_plane) at the origin.
Mesh make_sphere_on_plane(double radius = 1.0, double plane_size = 6.0, int plane_divisions = 64,
                          int segments = 64, int rings = 32);

/// Cube of edge `size` with inward normals (and inward winding), centred at the origin: a closed
/// room for interreflection tests. 6·(divisions+1)² vertices.
Mesh make_closed_box(double size = 2.0, int divisions = 16);

/// make_closed_box without its +Y face, moved up so that the floor is y = 0 (spans
/// [−size/2, size/2] × [0, size] × [−size/2, size/2]), with a sphere of object_radius resting
/// on the floor's centre (outward normals). Precondition: object_radius < size/2.
Mesh make_open_box_with_object(double size = 2.0, int divisions = 16, double object_radius = 0.5,
                               int segments = 48, int rings = 24);

/// One parameter of a registered primitive.
struct PrimitiveParam {
  std::string name;
  double default_value;
  double min_value;  ///< inclusive for integers, exclusive for reals (a radius > 0)
  bool integer;
  std::string doc;
};

/// One registered primitive: name, one-line description, parameters in documentation order.
struct PrimitiveInfo {
  std::string name;
  std::string doc;
  std::vector<PrimitiveParam> params;
};

/// All primitives make_primitive() knows, in documentation order.
const std::vector<PrimitiveInfo>& primitive_registry();

/// Builds a registered primitive; missing params take their defaults. Errors name the source:
/// when source_for_errors has the form "<file>: <JSON pointer>" (the scene parser passes
/// "scene.json: /objects/2") the InputError is (file, pointer + "/primitive" or
/// pointer + "/params/<name>", what); otherwise (source_for_errors, "primitive" or
/// "params/<name>", what). Unknown names and parameters list what is valid; out-of-range or
/// non-integral values give the range.
Mesh make_primitive(const std::string& name, const std::map<std::string, double>& params,
                    const std::string& source_for_errors);

}  // namespace prt
