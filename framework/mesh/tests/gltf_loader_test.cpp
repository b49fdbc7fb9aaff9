// glTF loader tests: every file is written here by hand (tests/gltf_writer.h), and every expected
// value below is worked out by hand from the glTF specification, not taken from the loader.
// Long on purpose: 26 cases, one per rule of the specification the loader implements
// (node transforms, strides, sparse accessors, GLB chunks, each error), sharing the file
// builders of tests/gltf_writer.h; they are gltf_loader.cpp's tests and stay beside it.
#include "mesh/gltf_loader.h"

#include <cmath>
#include <functional>
#include <limits>
#include <random>

#include <glm/geometric.hpp>
#include <gtest/gtest.h>

#include "core/error.h"
#include "mesh/tests/gltf_writer.h"

namespace prt {
namespace {

using namespace testing_gltf;
using nlohmann::json;

// Positions pass through float (and, for transformed ones, a double matrix product rounded to
// float): coordinates of order 10 carry an error below 10·2^-23 ≈ 1.2e-6; 1e-5 leaves margin.
constexpr float kPosTol = 1e-5f;
// Normals are normalised in double and rounded to float: error ≈ 6e-8 per component.
constexpr float kNrmTol = 1e-6f;

std::string tmp(const std::string& name) { return ::testing::TempDir() + "/" + name; }

void expect_vec(const glm::vec3& got, const glm::vec3& want, float tol) {
  EXPECT_NEAR(got.x, want.x, tol);
  EXPECT_NEAR(got.y, want.y, tol);
  EXPECT_NEAR(got.z, want.z, tol);
}

/// Runs f, expects an InputError with this field, returns its message.
template <typename F>
std::string expect_input_error(F&& f, const std::string& field) {
  try {
    f();
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), field) << e.what();
    return e.what();
  }
  ADD_FAILURE() << "no InputError (expected field " << field << ")";
  return "";
}

const std::vector<float> kQuad = {0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0};  // z = 0, CCW from +Z
const std::vector<uint32_t> kQuadIdx = {0, 1, 2, 0, 2, 3};

TEST(GltfLoader, IndexTypesU8U16U32AndNone) {
  for (int ct : {kUByte, kUShort, kUInt, 0}) {
    GltfWriter w;
    json prim = {{"attributes", {{"POSITION", w.add_vec3(kQuad)}}}};
    if (ct == kUByte) prim["indices"] = w.add_indices(std::vector<uint8_t>{0, 1, 2, 0, 2, 3}, ct);
    if (ct == kUShort) prim["indices"] = w.add_indices(std::vector<uint16_t>{0, 1, 2, 0, 2, 3}, ct);
    if (ct == kUInt) prim["indices"] = w.add_indices(kQuadIdx, ct);
    if (ct == 0) {  // non-indexed: six vertices
      GltfWriter w2;
      const std::vector<float> tri2 = {0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 0, 0, 1, 1, 0, 0, 1, 0};
      w2.single({{"attributes", {{"POSITION", w2.add_vec3(tri2)}}}});
      const Mesh m = load_gltf(w2.write_embedded(tmp("noidx.gltf")));
      ASSERT_EQ(m.vertex_count(), 6u);
      EXPECT_EQ(m.indices, (std::vector<uint32_t>{0, 1, 2, 3, 4, 5}));
      for (const auto& n : m.normals) expect_vec(n, {0, 0, 1}, kNrmTol);
      continue;
    }
    w.single(prim);
    const Mesh m = load_gltf(w.write_embedded(tmp("idx" + std::to_string(ct) + ".gltf")));
    ASSERT_EQ(m.vertex_count(), 4u) << ct;
    EXPECT_EQ(m.indices, kQuadIdx) << ct;
    expect_vec(m.positions[2], {1, 1, 0}, 0);
    // Missing normals: area-weighted normals of a flat quad are its face normal.
    for (const auto& n : m.normals) expect_vec(n, {0, 0, 1}, kNrmTol);
    EXPECT_EQ(m.vertex_material, std::vector<uint32_t>(4, 0));
  }
}

TEST(GltfLoader, InterleavedByteStride) {
  // Per vertex 32 bytes: position (12), normal (12), 8 bytes of padding that must be skipped.
  std::vector<float> data;
  const float pos[3][3] = {{0, 0, 0}, {2, 0, 0}, {0, 3, 0}};
  const float nrm[3][3] = {{0, 0, 1}, {0, 0, 2}, {1, 0, 0}};  // unnormalised on purpose
  for (int i = 0; i < 3; ++i) {
    data.insert(data.end(), pos[i], pos[i] + 3);
    data.insert(data.end(), nrm[i], nrm[i] + 3);
    data.insert(data.end(), {-99.f, -99.f});
  }
  GltfWriter w;
  const int view = w.add_view(bytes_of(data), 32);
  const int pa = w.add_accessor(view, kFloat, 3, "VEC3", 0);
  const int na = w.add_accessor(view, kFloat, 3, "VEC3", 12);
  w.single({{"attributes", {{"POSITION", pa}, {"NORMAL", na}}}});
  const Mesh m = load_gltf(w.write_glb(tmp("stride.glb")));
  ASSERT_EQ(m.vertex_count(), 3u);
  expect_vec(m.positions[1], {2, 0, 0}, 0);
  expect_vec(m.positions[2], {0, 3, 0}, 0);
  expect_vec(m.normals[1], {0, 0, 1}, kNrmTol);  // renormalised
  expect_vec(m.normals[2], {1, 0, 0}, kNrmTol);
}

TEST(GltfLoader, SparseAccessorIsApplied) {
  GltfWriter w;
  const int pa = w.add_vec3({0, 0, 0, 1, 0, 0, 0, 1, 0, 5, 5, 5});
  // Replace elements 1 and 3: (1,0,0) → (2,0,0), (5,5,5) → (0,0,7).
  const int iv = w.add_view(bytes_of(std::vector<uint16_t>{1, 3}));
  const int vv = w.add_view(bytes_of(std::vector<float>{2, 0, 0, 0, 0, 7}));
  w.j["accessors"][pa]["sparse"] = {{"count", 2},
                                    {"indices", {{"bufferView", iv}, {"componentType", kUShort}}},
                                    {"values", {{"bufferView", vv}}}};
  w.single({{"attributes", {{"POSITION", pa}}},
            {"indices", w.add_indices(std::vector<uint8_t>{0, 1, 2, 0, 2, 3}, kUByte)}});
  const Mesh m = load_gltf(w.write_embedded(tmp("sparse.gltf")));
  ASSERT_EQ(m.vertex_count(), 4u);
  expect_vec(m.positions[0], {0, 0, 0}, 0);
  expect_vec(m.positions[1], {2, 0, 0}, 0);
  expect_vec(m.positions[2], {0, 1, 0}, 0);
  expect_vec(m.positions[3], {0, 0, 7}, 0);
}

TEST(GltfLoader, NoBufferViewMeansZerosPlusSparse) {
  GltfWriter w;
  const int pa = w.add_accessor(-1, kFloat, 3, "VEC3");
  const int iv = w.add_view(bytes_of(std::vector<uint8_t>{1, 2}));
  const int vv = w.add_view(bytes_of(std::vector<float>{1, 0, 0, 0, 1, 0}));
  w.j["accessors"][pa]["sparse"] = {{"count", 2},
                                    {"indices", {{"bufferView", iv}, {"componentType", kUByte}}},
                                    {"values", {{"bufferView", vv}}}};
  w.single({{"attributes", {{"POSITION", pa}}}});
  const Mesh m = load_gltf(w.write_glb(tmp("zeros_sparse.glb")));
  ASSERT_EQ(m.vertex_count(), 3u);
  expect_vec(m.positions[0], {0, 0, 0}, 0);
  expect_vec(m.positions[1], {1, 0, 0}, 0);
  expect_vec(m.positions[2], {0, 1, 0}, 0);
  expect_vec(m.normals[0], {0, 0, 1}, kNrmTol);
}

TEST(GltfLoader, NormalizedIntegerAttributes) {
  // [Quant]: UNSIGNED_SHORT normalised positions, BYTE normalised normals.
  GltfWriter w;
  const std::vector<uint16_t> pos = {0, 0, 0, 65535, 0, 0, 0, 32768, 0, 0};  // + 2 bytes pad
  const int pv = w.add_view(bytes_of(pos));
  const int pa = w.add_accessor(pv, kUShort, 3, "VEC3", 0, true);
  const std::vector<int8_t> nrm = {0, 0, 127, 0, 0, -128, -128, 0, 0, 0, 0, 0};
  const int na = w.add_accessor(w.add_view(bytes_of(nrm)), kByte, 3, "VEC3", 0, true);
  w.single({{"attributes", {{"POSITION", pa}, {"NORMAL", na}}}});
  const Mesh m = load_gltf(w.write_embedded(tmp("quant.gltf")));
  expect_vec(m.positions[1], {1, 0, 0}, 0);
  // u16: c / 65535 [glTF §3.11]; 32768/65535 = 0.500007629…
  expect_vec(m.positions[2], {0, float(32768.0 / 65535.0), 0}, 1e-7f);
  expect_vec(m.normals[0], {0, 0, 1}, kNrmTol);
  expect_vec(m.normals[1], {0, 0, -1}, kNrmTol);  // i8 −128 → max(−128/127, −1) = −1
  expect_vec(m.normals[2], {-1, 0, 0}, kNrmTol);
}

TEST(GltfLoader, NormalizedSignedIntegerPositions) {
  // BYTE: max(c/127, −1); SHORT: max(c/32767, −1) [glTF §3.11]. Renormalised normals cannot
  // show these formulas, positions can.
  GltfWriter w;
  const std::vector<int8_t> p8 = {-128, 0, 0, 127, 0, 0, 0, 64, 0, 0, 0, 0};  // 3 × VEC3 + pad
  const int a8 = w.add_accessor(w.add_view(bytes_of(p8)), kByte, 3, "VEC3", 0, true);
  const std::vector<int16_t> p16 = {-32768, 0, 0, 32767, 0, 0, 0, -16384, 0, 0};
  const int a16 = w.add_accessor(w.add_view(bytes_of(p16)), kShort, 3, "VEC3", 0, true);
  w.add_mesh(
      json::array({{{"attributes", {{"POSITION", a8}}}}, {{"attributes", {{"POSITION", a16}}}}}));
  w.set_scene({w.add_node({{"mesh", 0}})});
  const Mesh m = load_gltf(w.write_embedded(tmp("snorm.gltf")));
  ASSERT_EQ(m.vertex_count(), 6u);
  expect_vec(m.positions[0], {-1, 0, 0}, 0);
  expect_vec(m.positions[1], {1, 0, 0}, 0);
  expect_vec(m.positions[2], {0, float(64.0 / 127.0), 0}, 1e-7f);
  expect_vec(m.positions[3], {-1, 0, 0}, 0);
  expect_vec(m.positions[5], {0, float(-16384.0 / 32767.0), 0}, 1e-7f);
}

TEST(GltfLoader, NodeHierarchyTrsAndMatrix) {
  // parent: T = (1,2,3), R = 90° about Z (x,y,z → −y,x,z), S = (2,1,1);
  // child:  matrix = [Rx(90°) | (0,0,5)] (x,y,z → x,−z,y), column-major.
  // World = parent · child. Hand-derived (see the comments at each expectation).
  GltfWriter w;
  const int pa = w.add_vec3({0, 0, 0, 1, 0, 0, 0, 1, 0});
  const float s = float(std::sqrt(0.5));
  const int na = w.add_vec3({s, s, 0, s, s, 0, s, s, 0});
  w.add_mesh(json::array({{{"attributes", {{"POSITION", pa}, {"NORMAL", na}}}}}));
  const json child_matrix = {1, 0, 0, 0, /**/ 0, 0, 1, 0, /**/ 0, -1, 0, 0, /**/ 0, 0, 5, 1};
  const int child = w.add_node({{"mesh", 0}, {"matrix", child_matrix}});
  const int parent = w.add_node({{"children", {child}},
                                 {"translation", {1, 2, 3}},
                                 {"rotation", {0, 0, std::sqrt(0.5), std::sqrt(0.5)}},
                                 {"scale", {2, 1, 1}}});
  w.set_scene({parent});
  const Mesh m = load_gltf(w.write_embedded(tmp("nodes.gltf")));
  ASSERT_EQ(m.vertex_count(), 3u);
  // (0,0,0) → child (0,0,5) → S (0,0,5) → Rz (0,0,5) → T (1,2,8)
  expect_vec(m.positions[0], {1, 2, 8}, kPosTol);
  // (1,0,0) → (1,0,5) → (2,0,5) → (0,2,5) → (1,4,8)
  expect_vec(m.positions[1], {1, 4, 8}, kPosTol);
  // (0,1,0) → Rx (0,0,1) + (0,0,5) = (0,0,6) → (0,0,6) → (0,0,6) → (1,2,9)
  expect_vec(m.positions[2], {1, 2, 9}, kPosTol);
  // n = (1,1,0)/√2: child rotation → (1,0,1)/√2; parent (R S)^-T = R S^-1 → R (1/2, 0, 1)
  // = (0, 1/2, 1) → normalised (0, 1, 2)/√5.
  const float r5 = float(1 / std::sqrt(5.0));
  for (const auto& n : m.normals) expect_vec(n, {0, r5, 2 * r5}, kNrmTol);
}

TEST(GltfLoader, MirrorFlipsWindingAndKeepsNormalsConsistent) {
  GltfWriter w;
  w.add_mesh(
      json::array({{{"attributes", {{"POSITION", w.add_vec3({0, 0, 0, 1, 0, 0, 0, 1, 0})}}}}}));
  w.set_scene({w.add_node({{"mesh", 0}, {"scale", {-1, 1, 1}}})});
  const Mesh m = load_gltf(w.write_embedded(tmp("mirror.gltf")));
  // Local normal +Z; (diag(−1,1,1))^-T keeps +Z. Mirrored positions (0,0,0), (−1,0,0), (0,1,0)
  // in file order wind clockwise seen from +Z, so the loader must have swapped two indices.
  for (const auto& n : m.normals) expect_vec(n, {0, 0, 1}, kNrmTol);
  const glm::vec3 a = m.positions[m.indices[0]], b = m.positions[m.indices[1]],
                  c = m.positions[m.indices[2]];
  EXPECT_GT(glm::dot(glm::cross(b - a, c - a), m.normals[0]), 0.f);
  expect_vec(m.positions[1], {-1, 0, 0}, 0);
}

TEST(GltfLoader, MissingNormalsAreAreaWeighted) {
  // Two triangles sharing vertices 0 and 1: T1 = (0,1,2) with cross = (0,0,1) (area 1/2),
  // T2 = (1,0,3) with cross = (−1,0,0) × (−1,0,2) = (0,2,0) (area 1). Area weighting gives
  // n0 = n1 = (0,2,1)/√5; an unweighted average would give (0,1,1)/√2.
  GltfWriter w;
  w.single({{"attributes", {{"POSITION", w.add_vec3({0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 2})}}},
            {"indices", w.add_indices(std::vector<uint16_t>{0, 1, 2, 1, 0, 3}, kUShort)}});
  const Mesh m = load_gltf(w.write_embedded(tmp("tent.gltf")));
  const float r5 = float(1 / std::sqrt(5.0));
  expect_vec(m.normals[0], {0, 2 * r5, r5}, kNrmTol);
  expect_vec(m.normals[1], {0, 2 * r5, r5}, kNrmTol);
  expect_vec(m.normals[2], {0, 0, 1}, kNrmTol);
  expect_vec(m.normals[3], {0, 1, 0}, kNrmTol);
}

TEST(GltfLoader, TwoPrimitivesAndInstancedNodesAndDefaultScene) {
  GltfWriter w;
  const int p0 = w.add_vec3({0, 0, 0, 1, 0, 0, 0, 1, 0});
  const int n0 = w.add_vec3({0, 0, 1, 0, 0, 1, 0, 0, 1});
  const int p1 = w.add_vec3({0, 0, 0, 0, 0, 1, 1, 0, 0});  // y = 0, CCW from +Y
  const int i1 = w.add_indices(std::vector<uint8_t>{0, 1, 2}, kUByte);
  w.add_mesh(json::array({{{"attributes", {{"POSITION", p0}, {"NORMAL", n0}}}},
                          {{"attributes", {{"POSITION", p1}}}, {"indices", i1}}}));
  const int a = w.add_node({{"mesh", 0}});
  const int b = w.add_node({{"mesh", 0}, {"translation", {10, 0, 0}}});
  w.j["scenes"] = json::array({{{"nodes", {a, b}}}, {{"nodes", {b}}}});
  w.j["scene"] = 0;
  const Mesh m = load_gltf(w.write_embedded(tmp("two_prims.gltf")));
  ASSERT_EQ(m.vertex_count(), 12u);
  ASSERT_EQ(m.triangle_count(), 4u);
  EXPECT_EQ(m.indices[3], 3u);  // second primitive offset by the first's 3 vertices
  expect_vec(m.normals[3], {0, 1, 0}, kNrmTol);
  expect_vec(m.positions[6], {10, 0, 0}, kPosTol);
  w.j["scene"] = 1;  // only the translated instance
  const Mesh m1 = load_gltf(w.write_embedded(tmp("two_prims_s1.gltf")));
  ASSERT_EQ(m1.vertex_count(), 6u);
  expect_vec(m1.positions[0], {10, 0, 0}, kPosTol);
  w.j.erase("scene");
  w.j.erase("scenes");  // no scene: all root nodes
  EXPECT_EQ(load_gltf(w.write_embedded(tmp("two_prims_ns.gltf"))).vertex_count(), 12u);
}

TEST(GltfLoader, MoreThan65535VerticesWithU32Indices) {
  const int n = 300;  // 300² = 90000 vertices
  std::vector<float> pos;
  std::vector<uint32_t> idx;
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) pos.insert(pos.end(), {float(i), 0.f, float(j)});
  for (int j = 0; j + 1 < n; ++j)
    for (int i = 0; i + 1 < n; ++i) {
      const uint32_t a = j * n + i, b = a + 1, c = a + n + 1, d = a + n;
      idx.insert(idx.end(), {a, c, b, a, d, c});  // CCW from +Y
    }
  GltfWriter w;
  w.single(
      {{"attributes", {{"POSITION", w.add_vec3(pos)}}}, {"indices", w.add_indices(idx, kUInt)}});
  const Mesh m = load_gltf(w.write_glb(tmp("big.glb")));
  ASSERT_EQ(m.vertex_count(), 90000u);
  ASSERT_EQ(m.triangle_count(), size_t(2 * 299 * 299));
  EXPECT_EQ(*std::max_element(m.indices.begin(), m.indices.end()), 89999u);
  expect_vec(m.positions[89999], {299, 0, 299}, 0);
  expect_vec(m.normals[70000], {0, 1, 0}, kNrmTol);
}

TEST(GltfLoader, ExternalBinFile) {
  GltfWriter w;
  w.single({{"attributes", {{"POSITION", w.add_vec3(kQuad)}}},
            {"indices", w.add_indices(kQuadIdx, kUInt)}});
  const Mesh m = load_gltf(w.write_with_bin(tmp("ext.gltf"), ::testing::TempDir(), "ext data.bin"));
  EXPECT_EQ(m.triangle_count(), 2u);
}

// ---- malformed files ------------------------------------------------------------------------

GltfWriter triangle_writer() {
  GltfWriter w;
  w.single({{"attributes", {{"POSITION", w.add_vec3({0, 0, 0, 1, 0, 0, 0, 1, 0})}}}});
  return w;
}

TEST(GltfLoaderErrors, TruncatedGlb) {
  std::string glb = triangle_writer().glb();
  write_bytes(tmp("trunc.glb"), glb.substr(0, glb.size() - 8));
  EXPECT_NE(expect_input_error([] { load_gltf(tmp("trunc.glb")); }, "").find("truncated"),
            std::string::npos);
  write_bytes(tmp("tiny.glb"), glb.substr(0, 5));
  EXPECT_NE(expect_input_error([] { load_gltf(tmp("tiny.glb")); }, "").find("truncated"),
            std::string::npos);
  write_bytes(tmp("empty.glb"), "");
  expect_input_error([] { load_gltf(tmp("empty.glb")); }, "");
  write_bytes(tmp("magic.glb"), "glTX" + glb.substr(4));
  expect_input_error([] { load_gltf(tmp("magic.glb")); }, "");
  // A chunk length that runs past the declared total.
  std::string bad = glb;
  bad[12] = char(0xff);
  bad[13] = char(0xff);
  write_bytes(tmp("chunk.glb"), bad);
  expect_input_error([] { load_gltf(tmp("chunk.glb")); }, "");
}

TEST(GltfLoaderErrors, BadJson) {
  write_bytes(tmp("bad.gltf"), "{ \"asset\": { \"version\": \"2.0\" ");
  // The input ends after 31 characters; the parser reports the last one it read.
  EXPECT_NE(expect_input_error([] { load_gltf(tmp("bad.gltf")); }, "line 1, column 31")
                .find("not valid JSON"),
            std::string::npos);
  EXPECT_THROW(load_gltf(tmp("does_not_exist.gltf")), InputError);
}

TEST(GltfLoaderErrors, IndexOutOfRange) {
  GltfWriter w;
  w.single({{"attributes", {{"POSITION", w.add_vec3({0, 0, 0, 1, 0, 0, 0, 1, 0})}}},
            {"indices", w.add_indices(std::vector<uint16_t>{0, 1, 5}, kUShort)}});
  const std::string msg = expect_input_error([&] { load_gltf(w.write_embedded(tmp("oor.gltf"))); },
                                             "meshes[0].primitives[0].indices");
  EXPECT_NE(msg.find("index 5"), std::string::npos) << msg;
}

TEST(GltfLoaderErrors, AccessorPastItsBufferView) {
  GltfWriter w = triangle_writer();
  w.j["accessors"][0]["count"] = 10;  // the view holds 3 vec3
  expect_input_error([&] { load_gltf(w.write_embedded(tmp("acc_oob.gltf"))); }, "accessors[0]");
  GltfWriter w2 = triangle_writer();
  w2.j["accessors"][0]["byteOffset"] = 4;  // 4 + 36 > 36
  expect_input_error([&] { load_gltf(w2.write_glb(tmp("acc_off.glb"))); }, "accessors[0]");
}

TEST(GltfLoaderErrors, BufferViewPastItsBuffer) {
  GltfWriter w = triangle_writer();
  w.j["bufferViews"][0]["byteOffset"] = 8;  // 8 + 36 > 36-byte buffer
  expect_input_error([&] { load_gltf(w.write_embedded(tmp("bv_oob.gltf"))); }, "bufferViews[0]");
}

TEST(GltfLoaderErrors, AccessorIndexOutOfRange) {
  GltfWriter w = triangle_writer();
  w.j["meshes"][0]["primitives"][0]["attributes"]["POSITION"] = 9;
  expect_input_error([&] { load_gltf(w.write_embedded(tmp("acc_idx.gltf"))); },
                     "meshes[0].primitives[0].attributes.POSITION");
}

TEST(GltfLoaderErrors, WrongComponentTypes) {
  GltfWriter w = triangle_writer();
  w.j["accessors"][0]["componentType"] = kUInt;  // POSITION may not be UNSIGNED_INT
  expect_input_error([&] { load_gltf(w.write_embedded(tmp("ct_pos.gltf"))); }, "accessors[0]");
  GltfWriter w2;
  const int pa = w2.add_vec3({0, 0, 0, 1, 0, 0, 0, 1, 0});
  const int ia =
      w2.add_accessor(w2.add_view(bytes_of(std::vector<float>{0, 1, 2})), kFloat, 3, "SCALAR");
  w2.single({{"attributes", {{"POSITION", pa}}}, {"indices", ia}});
  expect_input_error([&] { load_gltf(w2.write_embedded(tmp("ct_idx.gltf"))); }, "accessors[1]");
  GltfWriter w3 = triangle_writer();
  w3.j["accessors"][0]["type"] = "VEC2";
  expect_input_error([&] { load_gltf(w3.write_embedded(tmp("type.gltf"))); }, "accessors[0]");
}

TEST(GltfLoaderErrors, NanCoordinate) {
  GltfWriter w;
  w.single({{"attributes",
             {{"POSITION",
               w.add_vec3({0, 0, 0, 1, std::numeric_limits<float>::quiet_NaN(), 0, 0, 1, 0})}}}});
  const std::string msg =
      expect_input_error([&] { load_gltf(w.write_glb(tmp("nan.glb"))); }, "accessors[0]");
  EXPECT_NE(msg.find("element 1"), std::string::npos) << msg;
  GltfWriter w2;
  w2.single({{"attributes",
              {{"POSITION",
                w2.add_vec3({0, 0, 0, 1, 0, 0, 0, std::numeric_limits<float>::infinity(), 0})}}}});
  expect_input_error([&] { load_gltf(w2.write_glb(tmp("inf.glb"))); }, "accessors[0]");
}

TEST(GltfLoaderErrors, MissingBin) {
  GltfWriter w = triangle_writer();
  write_bytes(tmp("missing.gltf"), w.with_buffer("nowhere.bin").dump());
  const std::string msg =
      expect_input_error([] { load_gltf(tmp("missing.gltf")); }, "buffers[0].uri");
  EXPECT_NE(msg.find("nowhere.bin"), std::string::npos) << msg;
  // A .bin shorter than byteLength.
  write_bytes(tmp("short.bin"), "abcd");
  write_bytes(tmp("short.gltf"), w.with_buffer("short.bin").dump());
  expect_input_error([] { load_gltf(tmp("short.gltf")); }, "buffers[0]");
}

TEST(GltfLoaderErrors, EmptyMesh) {
  GltfWriter none;  // no meshes at all
  expect_input_error([&] { load_gltf(none.write_embedded(tmp("nomesh.gltf"))); }, "meshes");
  std::vector<std::string> warnings;
  GltfWriter lines = triangle_writer();
  lines.j["meshes"][0]["primitives"][0]["mode"] = 1;  // LINES: skipped, nothing left
  expect_input_error([&] { load_gltf(lines.write_embedded(tmp("lines.gltf")), &warnings); },
                     "meshes");
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_NE(warnings[0].find("meshes[0].primitives[0]"), std::string::npos) << warnings[0];
}

TEST(GltfLoaderErrors, ZeroAreaTrianglesAreCountedNotErrors) {
  GltfWriter w;
  // Triangle 2 is collinear: (0,0,0), (1,0,0), (2,0,0).
  w.single({{"attributes", {{"POSITION", w.add_vec3({0, 0, 0, 1, 0, 0, 0, 1, 0, 2, 0, 0})}}},
            {"indices", w.add_indices(std::vector<uint8_t>{0, 1, 2, 0, 1, 3}, kUByte)}});
  std::vector<std::string> warnings;
  const Mesh m = load_gltf(w.write_embedded(tmp("zero_area.gltf")), &warnings);
  EXPECT_EQ(validate_mesh(m).zero_area_triangles, 1u);
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_NE(warnings[0].find("1 zero-area"), std::string::npos) << warnings[0];
  // Vertex 3 touches only the degenerate triangle: fallback normal +Y, still unit.
  expect_vec(m.normals[3], {0, 1, 0}, 0);
}

TEST(GltfLoaderErrors, DracoAndMeshoptRequired) {
  for (const char* ext : {"KHR_draco_mesh_compression", "EXT_meshopt_compression"}) {
    GltfWriter w = triangle_writer();
    w.j["extensionsUsed"] = {ext};
    w.j["extensionsRequired"] = {ext};
    const std::string msg = expect_input_error(
        [&] { load_gltf(w.write_glb(tmp("compressed.glb"))); }, "extensionsRequired");
    EXPECT_NE(msg.find(ext), std::string::npos) << msg;
  }
}

TEST(GltfLoaderErrors, SparseIndexOutOfRangeAndNodeCycle) {
  GltfWriter w;
  const int pa = w.add_accessor(-1, kFloat, 3, "VEC3");
  const int iv = w.add_view(bytes_of(std::vector<uint8_t>{1, 3}));
  const int vv = w.add_view(bytes_of(std::vector<float>{1, 0, 0, 0, 1, 0}));
  w.j["accessors"][pa]["sparse"] = {{"count", 2},
                                    {"indices", {{"bufferView", iv}, {"componentType", kUByte}}},
                                    {"values", {{"bufferView", vv}}}};
  w.single({{"attributes", {{"POSITION", pa}}}});
  expect_input_error([&] { load_gltf(w.write_embedded(tmp("sparse_oor.gltf"))); },
                     "accessors[0].sparse.indices");

  GltfWriter c = triangle_writer();
  c.j["nodes"] = json::array({{{"mesh", 0}, {"children", {1}}}, {{"children", {0}}}});
  expect_input_error([&] { load_gltf(c.write_embedded(tmp("cycle.gltf"))); }, "nodes[0]");
}

TEST(GltfLoaderErrors, CorruptedNumbersNeverCrash) {
  // A structured fuzzer: a valid file (indices, sparse, strides, nodes) with one or two numeric
  // fields replaced by hostile values. Every load must succeed or throw InputError; under the
  // sanitizer build an out-of-bounds read would abort. Fixed seed: the same 400 files each run.
  GltfWriter w;
  const int pa = w.add_vec3({0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0});
  const int iv = w.add_view(bytes_of(std::vector<uint16_t>{1, 3}));
  const int vv = w.add_view(bytes_of(std::vector<float>{2, 0, 0, 0, 0, 7}));
  w.j["accessors"][pa]["sparse"] = {{"count", 2},
                                    {"indices", {{"bufferView", iv}, {"componentType", kUShort}}},
                                    {"values", {{"bufferView", vv}}}};
  const int ia = w.add_indices(std::vector<uint8_t>{0, 1, 2, 0, 2, 3}, kUByte);
  w.add_mesh(json::array({{{"attributes", {{"POSITION", pa}}}, {"indices", ia}}}));
  const int child = w.add_node({{"mesh", 0}, {"scale", {1, 2, 3}}});
  w.set_scene({w.add_node({{"children", {child}}, {"translation", {1, 0, 0}}})});
  const json base = w.with_buffer("");
  std::vector<json::json_pointer> leaves;
  std::function<void(const json&, const json::json_pointer&)> walk =
      [&](const json& v, const json::json_pointer& at) {
        if (v.is_number()) leaves.push_back(at);
        if (v.is_object())
          for (auto it = v.begin(); it != v.end(); ++it) walk(it.value(), at / it.key());
        if (v.is_array())
          for (size_t k = 0; k < v.size(); ++k) walk(v[k], at / k);
      };
  walk(base, json::json_pointer());
  ASSERT_GT(leaves.size(), 30u);
  const std::vector<double> hostile = {-1,           0,    1,    2,    3,    4,     7,
                                       13,           255,  5121, 5123, 5126, 65535, 2147483647.0,
                                       4294967295.0, 1e18, -1e9};
  std::mt19937 rng(20240601u);
  int loaded = 0, rejected = 0;
  std::vector<std::string> warnings;
  for (int iter = 0; iter < 400; ++iter) {
    GltfWriter f = w;
    json j = base;
    const int edits = 1 + int(rng() % 2);
    for (int e = 0; e < edits; ++e)
      j[leaves[rng() % leaves.size()]] = hostile[rng() % hostile.size()];
    f.j = j;
    f.j.erase("buffers");  // glb() adds buffer 0 from f.bin
    const std::string path = tmp("fuzz.glb");
    if (iter % 2) {
      f.write_glb(path);
    } else {
      write_bytes(tmp("fuzz.gltf"),
                  f.with_buffer("data:application/octet-stream;base64," + base64(f.bin)).dump());
    }
    try {
      const Mesh m = load_gltf(iter % 2 ? path : tmp("fuzz.gltf"), &warnings);
      (void)m;
      ++loaded;
    } catch (const InputError&) {
      ++rejected;
    }
  }
  EXPECT_GT(rejected, 70);  // most edits break something
  EXPECT_GT(loaded, 10);    // some are harmless (a translation, a scale)
}

}  // namespace
}  // namespace prt
