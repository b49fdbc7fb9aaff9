// glTF files that once crashed, exhausted memory or were silently misread (issue 12). Each
// must be an InputError naming the file and the field, before the size it declares is
// allocated. Files are written here (tests/gltf_writer.h); OBJ: obj_bad_input_test.cpp.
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
#include "mesh/tests/bad_mesh.h"
#include "mesh/tests/gltf_writer.h"

namespace prt {
namespace {

using namespace testing_gltf;
using namespace testing_bad_mesh;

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

}  // namespace
}  // namespace prt
