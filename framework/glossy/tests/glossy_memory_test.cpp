// Tests of glossy/glossy_memory.h: the size table and the storage-buffer message.
#include "glossy/glossy_memory.h"

#include <string>

#include <gtest/gtest.h>

#include "core/error.h"

namespace prt {
namespace {

TEST(GlossyMemory, BytesPerVertexTable) {
  // The header's table, K² · 4 with K = (N+1)², written out by hand.
  const uint64_t f32[] = {4, 64, 324, 1024, 2500, 5184, 9604, 16384, 26244};
  for (int order = 0; order <= 8; ++order) {
    EXPECT_EQ(glossy_matrix_bytes(1, order, GlossyPrecision::F32), f32[order]) << order;
    EXPECT_EQ(glossy_matrix_bytes(1, order, GlossyPrecision::F16), f32[order] / 2) << order;
  }
  EXPECT_EQ(glossy_matrix_bytes(1000000, 8, GlossyPrecision::F32), 26244000000ull);  // no overflow
}

TEST(GlossyMemory, LimitIsLavapipes128MiB) {
  EXPECT_EQ(kLavapipeMaxStorageBufferRange, 134217728ull);
  // 134217728 / 324 = 414252.2: the largest order-2 mesh that fits.
  EXPECT_NO_THROW(check_glossy_memory(414252, 2, GlossyPrecision::F32, "s.json", "/prt/order"));
  EXPECT_THROW(check_glossy_memory(414253, 2, GlossyPrecision::F32, "s.json", "/prt/order"),
               InputError);
}

TEST(GlossyMemory, MessageListsTheOptions) {
  // 60,000 vertices at order 4: 143.1 MiB; order 3 fits (58.6 MiB), float16 fits (71.5 MiB),
  // at most 53,687 vertices (134217728 / 2500) at order 4.
  try {
    check_glossy_memory(60000, 4, GlossyPrecision::F32, "scenes/g.json", "/prt/order");
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    const std::string m = e.what();
    EXPECT_EQ(e.file(), "scenes/g.json");
    EXPECT_EQ(e.field(), "/prt/order");
    EXPECT_NE(m.find("143.1 MiB"), std::string::npos) << m;
    EXPECT_NE(m.find("order 3: 58.6 MiB"), std::string::npos) << m;
    EXPECT_NE(m.find("float16 storage (71.5 MiB"), std::string::npos) << m;
    EXPECT_NE(m.find("at most 53,687"), std::string::npos) << m;
    EXPECT_NE(m.find("maxStorageBufferRange"), std::string::npos) << m;
  }
  const std::string line = format_glossy_memory(20480, 2, GlossyPrecision::F32);
  EXPECT_NE(line.find("20,480 vertices × 9 × 9 × 4 B (float32) = 6.3 MiB"), std::string::npos)
      << line;
}

}  // namespace
}  // namespace prt
