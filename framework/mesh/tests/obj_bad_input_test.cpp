// OBJ files that once hung, or were silently misread (issue 12 and the garbage passes). Each
// must be an InputError naming the file and the field (tinyobjloader reads what our prescan
// lets through: obj_loader.cpp).
#include <cmath>
#include <fstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "core/error.h"
#include "mesh/mesh.h"
#include "mesh/obj_loader.h"
#include "mesh/tests/bad_mesh.h"

namespace prt {
namespace {

using namespace testing_bad_mesh;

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
  for (int i = 1; i <= n; ++i) text.append(" ").append(std::to_string(i));  // GCC 12 -Wrestrict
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
  for (int i = 1; i <= n; ++i) text.append(" ").append(std::to_string(i));  // GCC 12 -Wrestrict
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
