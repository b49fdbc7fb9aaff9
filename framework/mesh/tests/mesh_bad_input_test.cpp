// Mesh files that once crashed, exhausted memory or were silently misread (issue 12). Each
// must be an InputError naming the file and the field, before the size it declares is
// allocated. Files are written here (tests/gltf_writer.h, OBJ text).
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <string>
#include <sys/stat.h>
#include <unistd.h>
#include <vector>

#include <gtest/gtest.h>

#include "core/error.h"
#include "mesh/gltf_loader.h"
#include "mesh/mesh.h"
#include "mesh/obj_loader.h"
#include "mesh/tests/gltf_writer.h"

namespace prt {
namespace {

using namespace testing_gltf;

std::string tmp(const std::string& name) { return ::testing::TempDir() + "/bad_mesh_" + name; }

struct Failure {
  std::string file, field, reason;
  double seconds = 0;
};

template <typename F>
Failure failure_of(F&& load) {
  const auto t0 = std::chrono::steady_clock::now();
  Failure f;
  try {
    load();
    f.reason = "<loaded>";
  } catch (const InputError& e) {
    f = {e.file(), e.field(), e.reason()};
  }
  f.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return f;
}

// ---- glTF

// Issue 12: `extras` of 20,000 nested arrays (40 KB) → SIGSEGV, a stack overflow in tinygltf.
TEST(GltfBadInput, DeeplyNestedExtrasDoNotCrash) {
  const int d = 20000;
  const std::string p = tmp("deep.gltf");
  write_bytes(p, "{\"asset\":{\"version\":\"2.0\"},\"extras\":" + std::string(d, '[') +
                     std::string(d, ']') + "}");
  const Failure f = failure_of([&] { load_gltf(p); });
  EXPECT_EQ(f.file, p);
  EXPECT_EQ(f.field, "line 1, column 292");  // the first "[" past 256 levels
  EXPECT_NE(f.reason.find("nested deeper than 256"), std::string::npos) << f.reason;
  // The same inside a GLB's JSON chunk.
  GltfWriter w;
  w.single({{"attributes", {{"POSITION", w.add_vec3({0, 0, 0, 1, 0, 0, 0, 1, 0})}}}});
  w.j["extras"] = nlohmann::json::array();
  nlohmann::json* inner = &w.j["extras"];
  for (int i = 0; i < 300; ++i) {
    inner->push_back(nlohmann::json::array());
    inner = &inner->back();
  }
  EXPECT_NE(failure_of([&] { load_gltf(w.write_glb(tmp("deep.glb"))); }).reason.find("deeper"),
            std::string::npos);
}

// Issue 12: a POSITION accessor of count 2^26 − 1 with no bufferView (all zeros) allocated
// 3.6 GB and ended in bad_alloc (exit 3).
TEST(GltfBadInput, AccessorCountWithoutDataBehindIt) {
  GltfWriter w;
  const int pa = w.add_accessor(-1, kFloat, (size_t(1) << 26) - 1, "VEC3");
  w.single({{"attributes", {{"POSITION", pa}}}});
  const std::string p = w.write_embedded(tmp("zeros_2e26.gltf"));
  Failure f = failure_of([&] { load_gltf(p); });
  EXPECT_EQ(f.file, p);
  EXPECT_EQ(f.field, "nodes");  // first the vertex limit, from the declared count alone
  EXPECT_NE(f.reason.find("67108863 vertices"), std::string::npos) << f.reason;
  EXPECT_LT(f.seconds, 2.0);
  // Under the vertex limit, the accessor itself: 2^20 elements backed by no bytes.
  w.j["accessors"][pa]["count"] = 1 << 20;
  const std::string q = w.write_embedded(tmp("zeros_2e20.gltf"));
  f = failure_of([&] { load_gltf(q); });
  EXPECT_EQ(f.field, "accessors[0]");
  EXPECT_NE(f.reason.find("count 1048576 without a bufferView exceeds the"), std::string::npos)
      << f.reason;
}

// Issue 12: 20,000 nodes instancing one mesh (1.1 MB) exhausted memory. The vertex limit
// counts every instance; it is an option (PRTLAB_MAX_VERTICES) named in the message.
/// A 33 × 33 grid mesh (1089 vertices, 2048 triangles) instanced by `instances` root nodes.
std::string instanced_grid(int instances, const std::string& name) {
  GltfWriter w;
  std::vector<float> grid;  // 33 × 33 vertices, 2048 triangles
  std::vector<uint32_t> idx;
  for (int y = 0; y < 33; ++y)
    for (int x = 0; x < 33; ++x) grid.insert(grid.end(), {float(x), float(y), 0.0f});
  for (uint32_t y = 0; y < 32; ++y)
    for (uint32_t x = 0; x < 32; ++x) {
      const uint32_t a = y * 33 + x;
      idx.insert(idx.end(), {a, a + 1, a + 34, a, a + 34, a + 33});
    }
  w.add_mesh(nlohmann::json::array({{{"attributes", {{"POSITION", w.add_vec3(grid)}}},
                                     {"indices", w.add_indices(idx, kUInt)}}}));
  std::vector<int> roots;
  for (int n = 0; n < instances; ++n)
    roots.push_back(w.add_node({{"mesh", 0}, {"translation", {0.0, 0.0, double(n)}}}));
  w.set_scene(roots);
  return w.write_glb(tmp(name));
}

TEST(GltfBadInput, NodesInstancingOneMeshCountEveryInstance) {
  const std::string p = instanced_grid(20000, "instances.glb");
  const Failure f = failure_of([&] { load_gltf(p); });
  EXPECT_EQ(f.file, p);
  EXPECT_EQ(f.field, "nodes");
  // 20,000 × 1089 vertices and 20,000 × 2048 triangles, counted before any data is read.
  EXPECT_EQ(f.reason,
            "20000 mesh instances hold 21780000 vertices and 40960000 triangles in "
            "all (each instance counts); the limit is 16777216; PRTLAB_MAX_VERTICES "
            "raises it (triangles: twice it)");
  EXPECT_LT(f.seconds, 10.0);
  // The limit is a real option, exact at the boundary: 3 instances hold 3267 vertices.
  const std::string three = instanced_grid(3, "three.glb");
  ::setenv("PRTLAB_MAX_VERTICES", "3266", 1);
  EXPECT_EQ(failure_of([&] { load_gltf(three); }).field, "nodes");
  ::setenv("PRTLAB_MAX_VERTICES", "3267", 1);
  EXPECT_EQ(load_gltf(three).vertex_count(), 3267u);
  ::unsetenv("PRTLAB_MAX_VERTICES");
}

// A buffer uri naming a FIFO must not block tinygltf's reader.
TEST(GltfBadInput, BufferUriNamingAFifo) {
  GltfWriter w;
  w.single({{"attributes", {{"POSITION", w.add_vec3({0, 0, 0, 1, 0, 0, 0, 1, 0})}}}});
  const std::string dir = ::testing::TempDir();
  const std::string fifo = dir + "/bad_mesh_fifo.bin";
  ::unlink(fifo.c_str());
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  write_bytes(tmp("fifo.gltf"), w.with_buffer("bad_mesh_fifo.bin").dump());
  const Failure f = failure_of([&] { load_gltf(tmp("fifo.gltf")); });
  EXPECT_EQ(f.field, "buffers[0].uri");
  EXPECT_NE(f.reason.find("not a regular file"), std::string::npos) << f.reason;
}

// A quaternion is normalised by its largest component first: (1e200, 0, 0, 1e200) overflowed
// its length to Inf, q / Inf was 0 and mat4_cast(0) the identity, so the 90° rotation about X
// was dropped (exit 0); (1e-200, 0, 0, 1e-200) underflowed and was called "zero quaternion".
TEST(GltfBadInput, QuaternionsOfAnyScaleRotate) {
  for (double k : {1e200, 1.0, 1e-200}) {
    GltfWriter w;
    w.add_mesh(nlohmann::json::array(
        {{{"attributes", {{"POSITION", w.add_vec3({0, 0, 0, 1, 0, 0, 0, 1, 0})}}}}}));
    w.set_scene({w.add_node({{"mesh", 0}, {"rotation", {k, 0, 0, k}}})});
    const Mesh m = load_gltf(w.write_embedded(tmp("quat.gltf")));
    // 90° about X: (0, 1, 0) → (0, 0, 1).
    EXPECT_NEAR(m.positions[2].y, 0.0, 1e-6) << k;
    EXPECT_NEAR(m.positions[2].z, 1.0, 1e-6) << k;
  }
}

// [glTF §3.7.2.1]: a node matrix must be decomposable to T · R · S, so its bottom row is
// (0, 0, 0, 1). A matrix written row-major (translation in the bottom row) loaded with its
// translation silently dropped: prtlab reads x, y, z of M·p and ignores w.
TEST(GltfBadInput, NodeMatrixMustBeAffine) {
  GltfWriter w;
  w.add_mesh(nlohmann::json::array(
      {{{"attributes", {{"POSITION", w.add_vec3({0, 0, 0, 1, 0, 0, 0, 1, 0})}}}}}));
  const nlohmann::json row_major = {1, 0, 0, 5, /**/ 0, 1, 0, 0, /**/ 0, 0, 1, 0, /**/ 0, 0, 0, 1};
  w.set_scene({w.add_node({{"mesh", 0}, {"matrix", row_major}})});
  const std::string p = w.write_embedded(tmp("row_major.gltf"));
  const Failure f = failure_of([&] { load_gltf(p); });
  EXPECT_EQ(f.file, p);
  EXPECT_EQ(f.field, "nodes[0].matrix");
  EXPECT_NE(f.reason.find("bottom row must be (0, 0, 0, 1), got (5, 0, 0, 1)"), std::string::npos)
      << f.reason;
}

// tinygltf quoted a failing data URI whole: a 1 MB embedded buffer whose byteLength is off by
// one was a 1.4 MB error line ("Failed to decode 'uri' : data:…"). Now the URI's form and
// decoded length are checked first, and quoted by its first 40 characters.
TEST(GltfBadInput, DataUrisAreCheckedAndNotEchoedWhole) {
  GltfWriter w;
  std::vector<float> xyz(3 * 87382, 0.0f);  // 1 MB of positions
  xyz[3] = 1, xyz[7] = 1;
  w.single({{"attributes", {{"POSITION", w.add_vec3(xyz)}}}});
  nlohmann::json doc = w.with_buffer("data:application/octet-stream;base64," + base64(w.bin));
  doc["buffers"][0]["byteLength"] = w.bin.size() + 1;
  const std::string p = tmp("uri_length.gltf");
  write_bytes(p, doc.dump());
  Failure f = failure_of([&] { load_gltf(p); });
  EXPECT_EQ(f.file, p);
  EXPECT_EQ(f.field, "buffers[0].uri");
  EXPECT_LT(f.reason.size(), 200u) << f.reason.substr(0, 200);
  EXPECT_NE(f.reason.find("holds 1048584 bytes, byteLength says 1048585"), std::string::npos)
      << f.reason.substr(0, 200);
  for (const char* bad : {"data:application/octet-stream;base64,AAA!", "data:text/csv;base64,AAAA",
                          "data:application/octet-stream;base64AAAA"}) {
    doc["buffers"][0]["uri"] = bad;
    write_bytes(p, doc.dump());
    f = failure_of([&] { load_gltf(p); });
    EXPECT_EQ(f.field, "buffers[0].uri") << bad << ": " << f.reason;
  }
}

// [glTF §3.7.2.2] A morph target with a non-zero weight changes the shape; prtlab does not
// apply them, and loaded the base POSITION as if it were the mesh (exit 0). Zero weights are
// the base shape and load.
TEST(GltfBadInput, MorphTargetsWithWeightsAreRefused) {
  for (const double weight : {0.5, 0.0}) {
    GltfWriter w;
    const int pa = w.add_vec3({0, 0, 0, 1, 0, 0, 0, 1, 0});
    const int ta = w.add_vec3({0, 0, 5, 0, 0, 5, 0, 0, 5});
    w.j["meshes"].push_back(
        {{"primitives", {{{"attributes", {{"POSITION", pa}}}, {"targets", {{{"POSITION", ta}}}}}}},
         {"weights", {weight}}});
    w.set_scene({w.add_node({{"mesh", 0}})});
    const std::string p = w.write_embedded(tmp("morph.gltf"));
    const Failure f = failure_of([&] { load_gltf(p); });
    if (weight == 0.0) {
      EXPECT_EQ(f.reason, "<loaded>");
      continue;
    }
    EXPECT_EQ(f.file, p);
    EXPECT_EQ(f.field, "meshes[0].weights");
    EXPECT_NE(f.reason.find("morph target 0 has weight 0.5"), std::string::npos) << f.reason;
  }
}

// ---- OBJ

std::string write_obj(const std::string& name, const std::string& text) {
  const std::string p = tmp(name);
  std::ofstream(p, std::ios::binary) << text;
  return p;
}

// Issue 12: tinyobjloader reads `v nan 0 0` and `v inf 0 0` as 0.
TEST(ObjBadInput, NanAndInfCoordinates) {
  for (const char* bad : {"nan", "inf", "-inf", "NaN", "1e999", "abc"}) {
    const std::string p =
        write_obj("nan.obj", std::string("v 0 0 0\nv ") + bad + " 0 0\nv 0 1 0\nf 1 2 3\n");
    const Failure f = failure_of([&] { load_obj(p); });
    EXPECT_EQ(f.file, p);
    EXPECT_EQ(f.field, "v 2") << bad;
    EXPECT_EQ(f.reason, std::string("line 2: coordinate '") + bad + "' is not a finite number");
  }
  const std::string p =
      write_obj("nanvn.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nvn 0 0 1\nvn nan 0 1\nf 1//1 2//2 3//1\n");
  EXPECT_EQ(failure_of([&] { load_obj(p); }).field, "vn 2");
  const std::string huge = write_obj("huge.obj", "v 0 0 0\nv 2e16 0 0\nv 0 1 0\nf 1 2 3\n");
  EXPECT_NE(failure_of([&] { load_obj(huge); }).reason.find("exceeds 1e+16"), std::string::npos);
}

// A mesh none of whose triangles has area (collinear or repeated corners) has no surface and no
// normals: before, it loaded with a warning, every vertex got the +Y fallback normal, and
// precompute went on (exit 0). A mesh with some such triangles still loads (counted, warned).
TEST(ObjBadInput, EveryTriangleZeroAreaIsRefused) {
  for (const char* text : {"v 0 0 0\nv 1 1 1\nv 2 2 2\nf 1 2 3\n",              // collinear
                           "v 0 0 0\nv 0 0 0\nv 0 0 0\nf 1 2 3\n",              // one point
                           "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 1 1\nf 2 2 3\n"}) {  // repeated
    const std::string p = write_obj("flat.obj", text);
    const Failure f = failure_of([&] { load_obj(p); });
    EXPECT_EQ(f.file, p) << text;
    EXPECT_EQ(f.field, "indices") << text << f.reason;
    EXPECT_NE(f.reason.find("zero area"), std::string::npos) << f.reason;
  }
  std::vector<std::string> warnings;
  EXPECT_EQ(
      load_obj(write_obj("half.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\nf 1 1 2\n"), &warnings)
          .triangle_count(),
      2u);
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_NE(warnings[0].find("1 zero-area triangles (kept)"), std::string::npos) << warnings[0];
}

// A coordinate of a million digits was echoed whole (a 1 MB error message).
TEST(ObjBadInput, LongTokensAreShortenedInMessages) {
  const std::string p = write_obj(
      "long.obj", "v " + std::string(1000000, '1') + "x 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
  const Failure f = failure_of([&] { load_obj(p); });
  EXPECT_EQ(f.field, "v 1");
  EXPECT_LT(f.reason.size(), 200u) << f.reason.substr(0, 200);
  EXPECT_NE(f.reason.find("(1000001 characters)"), std::string::npos) << f.reason.substr(0, 200);
}

// Issue 12: the face index 99999999999999999999 was accepted (it overflows an int).
TEST(ObjBadInput, FaceIndicesOutOfRange) {
  const std::string base = "v 0 0 0\nv 1 0 0\nv 0 1 0\n";
  for (const char* face : {"f 1 2 99999999999999999999", "f 1 2 -99999999999999999999", "f 1 2 0",
                           "f 1 2 4", "f 1 2 -4", "f 1 2 x", "f 1/1 2 3", "f 1//9 2 3"}) {
    const std::string p = write_obj("idx.obj", base + face + "\n");
    const Failure f = failure_of([&] { load_obj(p); });
    EXPECT_EQ(f.file, p) << face;
    EXPECT_EQ(f.field, "face 1") << face << ": " << f.reason;
    EXPECT_NE(f.reason.find("out of range"), std::string::npos) << face << ": " << f.reason;
  }
  // Relative indices are fine, and count back from the vertices defined so far.
  EXPECT_NO_THROW(load_obj(write_obj("rel.obj", base + "f -3 -2 -1\n")));
}

// Lines ending in a lone "\r" (classic Mac): tinyobjloader splits them, the checks split only
// at "\n", so the whole file was one unchecked line: `v nan 0 5` loaded as (0, 0, 5) (exit 0),
// the index 99999999999999999999 was misread, a 200,000-corner face hung (> 100 s).
TEST(ObjBadInput, CarriageReturnLineEndingsAreCheckedToo) {
  Failure f = failure_of(
      [&] { load_obj(write_obj("cr_nan.obj", "v 0 0 0\rv nan 0 5\rv 0 1 0\rf 1 2 3\r")); });
  EXPECT_EQ(f.field, "v 2");
  EXPECT_EQ(f.reason, "line 2: coordinate 'nan' is not a finite number");
  f = failure_of([&] {
    load_obj(write_obj("cr_idx.obj", "v 0 0 0\r\nv 1 0 0\rv 0 1 0\nf 1 2 99999999999999999999\r"));
  });
  EXPECT_EQ(f.field, "face 1");
  EXPECT_NE(f.reason.find("line 4: position index"), std::string::npos) << f.reason;
  std::string text;
  const int n = 200000;
  for (int i = 0; i < n; ++i)
    text += "v " + std::to_string(i % 2) + " " + std::to_string(i % 3) + " 0\r";
  text += "f";
  for (int i = 1; i <= n; ++i) text += " " + std::to_string(i);
  f = failure_of([&] { load_obj(write_obj("cr_corners.obj", text + "\r")); });
  EXPECT_EQ(f.field, "face 1");
  EXPECT_NE(f.reason.find("200000 corners"), std::string::npos) << f.reason;
  EXPECT_LT(f.seconds, 10.0);
  EXPECT_EQ(
      load_obj(write_obj("cr_ok.obj", "v 0 0 0\rv 1 0 0\rv 0 1 0\rf 1 2 3\r")).triangle_count(),
      1u);
}

// strtod reads hex ("0x10" = 16, "0x1p3" = 8) where tinyobjloader reads 0: the check passed a
// coordinate that then loaded as 0, silently.
TEST(ObjBadInput, HexCoordinatesAreRefused) {
  for (const char* bad : {"0x10", "0x1p3", "-0X2"}) {
    const Failure f = failure_of([&] {
      load_obj(write_obj("hex.obj", std::string("v 0 0 0\nv ") + bad + " 0 5\nv 0 1 0\nf 1 2 3\n"));
    });
    EXPECT_EQ(f.field, "v 2") << bad;
    EXPECT_EQ(f.reason, std::string("line 2: coordinate '") + bad + "' is not a finite number");
  }
  EXPECT_NO_THROW(
      load_obj(write_obj("dec.obj", "v 0 0 0\nv +1.5E+0 -.0 5e-1\nv 0 1 0\nf 1 2 3\n")));
}

// tinyobjloader reads a line up to a NUL byte: "v 0 1\0 3" was (0, 1, 0), and loaded.
TEST(ObjBadInput, NulByteIsRefused) {
  const std::string p =
      write_obj("nul.obj", std::string("v 0 0 0\nv 1 0 0\nv 0 1") + '\0' + " 3\nf 1 2 3\n");
  const Failure f = failure_of([&] { load_obj(p); });
  EXPECT_EQ(f.file, p);
  EXPECT_EQ(f.reason, "line 3: a NUL byte (binary data, not OBJ text)");
}

// tinyobjloader's ear clipping gives up on a polygon it cannot cut and drops the rest of it:
// this non-planar hexagon (found by the fuzz corpus, tools/fuzz/fuzz_structured.py) came back
// as 2 triangles, not 4, and loaded without a word. Planar polygons, convex or not and in any
// plane, still triangulate whole.
TEST(ObjBadInput, PolygonsTriangulationCannotCutAreRefused) {
  const std::string verts =
      "v 5.702 3.523 -6.425\nv 5.733 -4.189 -5.312\nv -9.709 -8.915 -0.557\n"
      "v 7.138 7.844 -1.124\nv 0.531 -0.453 -5.59\nv -6.436 8.631 6.503\n"
      "v 5.295 -2.421 -4.097\nv -7.807 -6.701 -3.492\nv 1.096 -7.825 8.52\n"
      "v 9.758 2.884 2.593\n";
  const std::string p = write_obj("nonplanar.obj", verts + "f 7 5 10 1 2 6\n");
  const Failure f = failure_of([&] { load_obj(p); });
  EXPECT_EQ(f.file, p);
  EXPECT_EQ(f.field, "face 1");
  EXPECT_NE(f.reason.find("line 11: the polygon of 6 corners triangulates into"), std::string::npos)
      << f.reason;
  std::string star, tilted;  // a concave 10-pointed star in z = 0; a 40-gon in a tilted plane
  for (int n : {10, 40})
    for (int i = 0; i < n; ++i) {
      const double a = 6.283185307179586 * i / n, r = i % 2 ? 0.4 : 1.0;
      const double x = r * std::cos(a), y = r * std::sin(a);
      if (n == 10) star += "v " + std::to_string(x) + " " + std::to_string(y) + " 0\n";
      if (n == 40)
        tilted += "v " + std::to_string(x) + " " + std::to_string(0.6 * y) + " " +
                  std::to_string(0.8 * y + 0.3 * x) + "\n";
    }
  star += "f 1 2 3 4 5 6 7 8 9 10\n";
  tilted += "f";
  for (int i = 1; i <= 40; ++i) tilted += " " + std::to_string(i);
  EXPECT_EQ(load_obj(write_obj("star.obj", star)).triangle_count(), 8u);
  EXPECT_EQ(load_obj(write_obj("tilted.obj", tilted + "\n")).triangle_count(), 38u);
}

// Issue 12: one 200,000-corner face hung tinyobjloader's triangulation (quadratic: 4,000
// corners 0.9 s, 16,000 corners 12.6 s measured). The limit is an option.
TEST(ObjBadInput, PolygonWithTooManyCorners) {
  std::string text;
  const int n = 200000;
  for (int i = 0; i < n; ++i) {
    const double a = 6.283185307179586 * i / n;
    text += "v " + std::to_string(std::cos(a)) + " " + std::to_string(std::sin(a)) + " 0\n";
  }
  text += "f";
  for (int i = 1; i <= n; ++i) text += " " + std::to_string(i);
  const std::string p = write_obj("corners.obj", text + "\n");
  const Failure f = failure_of([&] { load_obj(p); });
  EXPECT_EQ(f.field, "face 1");
  EXPECT_EQ(f.reason,
            "line 200001: polygon with 200000 corners; the limit is 4096; "
            "PRTLAB_MAX_FACE_CORNERS raises it");
  EXPECT_LT(f.seconds, 10.0);
}

}  // namespace
}  // namespace prt
