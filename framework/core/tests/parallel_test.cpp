#include "core/parallel.h"

#include <vector>

#include <gtest/gtest.h>
TEST(Parallel, EachIndexOnce) {
  std::vector<int> hit(1000, 0);
  prt::parallel_for(1000, 7, [&](size_t b, size_t e, int) {
    for (size_t i = b; i < e; ++i) hit[i]++;
  });
  for (int h : hit) EXPECT_EQ(h, 1);
}
