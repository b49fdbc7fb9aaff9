#include <gtest/gtest.h>
#include <cstdio>
#include "core/error.h"
#include "core/npy.h"
TEST(Npy, RoundTripF64) {
  std::string p = testing::TempDir() + "/rt.npy";
  double d[6] = {1, 2, 3, 4, 5, 6.5};
  prt::write_npy(p, d, {2, 3});
  auto a = prt::read_npy_checked(p, {2, 3});
  EXPECT_EQ(a.to_f64()[5], 6.5);
  EXPECT_THROW(prt::read_npy_checked(p, {3, -1}), prt::InputError);
}
