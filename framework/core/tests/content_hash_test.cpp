#include "core/content_hash.h"

#include <gtest/gtest.h>
TEST(ContentHash, LengthPrefixed) {
  EXPECT_NE(prt::ContentHash().add(std::string("ab")).add(std::string("c")).hex(),
            prt::ContentHash().add(std::string("a")).add(std::string("bc")).hex());
  EXPECT_EQ(prt::ContentHash().add(1.0).hex().size(), 32u);
}
