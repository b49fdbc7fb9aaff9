// core/limits.h: the table, the environment overrides, overflow-free size products; and the
// exit status of a failed PRT_ASSERT (core/error.h: 3, not the 134 of abort()).
#include "core/limits.h"

#include <cstdlib>

#include <gtest/gtest.h>

#include "core/error.h"

namespace prt {
namespace {

TEST(Limits, DefaultsAndOverride) {
  ::unsetenv("PRTLAB_MAX_FACE_CORNERS");
  EXPECT_EQ(limit_value(Limit::FaceCorners), 4096u);
  EXPECT_EQ(limit_value(Limit::ImagePixels), 16384u * 8192u);
  EXPECT_EQ(limit_value(Limit::MeshVertices), 1u << 24);
  EXPECT_EQ(limit_value(Limit::ArrayBytes), 1u << 30);
  ::setenv("PRTLAB_MAX_FACE_CORNERS", "100000", 1);
  EXPECT_EQ(limit_value(Limit::FaceCorners), 100000u);
  EXPECT_EQ(limit_note(Limit::FaceCorners),
            "the limit is 100000; PRTLAB_MAX_FACE_CORNERS raises it");
  for (const char* bad : {"", "0", "-5", "12k", "99999999999999999999999"}) {
    ::setenv("PRTLAB_MAX_FACE_CORNERS", bad, 1);
    try {
      limit_value(Limit::FaceCorners);
      ADD_FAILURE() << "accepted '" << bad << "'";
    } catch (const InputError& e) {
      EXPECT_EQ(e.file(), "PRTLAB_MAX_FACE_CORNERS");
    }
  }
  ::unsetenv("PRTLAB_MAX_FACE_CORNERS");
}

TEST(Limits, CheckedProducts) {
  uint64_t r = 0;
  EXPECT_TRUE(checked_mul(1ull << 31, 1ull << 32, &r));
  EXPECT_EQ(r, 1ull << 63);
  EXPECT_FALSE(checked_mul(1ull << 61, 24, &r));  // 3·2^64: wraps to 0 with a plain '*'
  EXPECT_NO_THROW(check_array_bytes(1000, 1000, 8, "f", "shape", "test"));
  // sh-eval: 20,000 directions at L = 200 → 20000 · 40401 · 8 = 6,464,160,000 bytes.
  try {
    check_array_bytes(20000, 40401, 8, "dirs.npy", "shape", "Y");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.reason(),
              "Y: 20000 x 40401 x 8 bytes = 6464160000; the limit is 1073741824; "
              "PRTLAB_MAX_ARRAY_BYTES raises it");
  }
  EXPECT_THROW(check_array_bytes(1ull << 62, 1ull << 62, 8, "f", "shape", "wraps"), InputError);
}

TEST(ExitStatus, FailedAssertExitsWithThreeNotAbort) {
  EXPECT_EXIT(PRT_ASSERT(1 + 1 == 3, "arithmetic"), ::testing::ExitedWithCode(3),
              "internal error at .*limits_test.cpp:[0-9]+: arithmetic \\(1 \\+ 1 == 3\\)");
}

}  // namespace
}  // namespace prt
