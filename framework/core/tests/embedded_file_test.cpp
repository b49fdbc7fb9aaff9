#include "core/embedded_file.h"

#include <string>

#include <gtest/gtest.h>

namespace prt {
namespace {

// A block as embed_files.cmake writes it with BLOCK_SIZE: records, then zero padding.
std::string block_of(const std::string& records, size_t size) {
  std::string b = records;
  b.resize(size, '\0');
  return b;
}

TEST(EmbeddedBlock, ReadsEveryRecordUpToThePadding) {
  using namespace std::string_literals;
  const std::string b = block_of("a.glsl\0dir/a.glsl\0text a\0b.glsl\0dir/b.glsl\0\0"s, 64);
  const std::vector<EmbeddedFile> files = parse_embedded_block(b.data(), b.size());
  ASSERT_EQ(files.size(), 2u);
  EXPECT_EQ(files[0].name, "a.glsl");
  EXPECT_EQ(files[0].path, "dir/a.glsl");
  EXPECT_EQ(files[0].text, "text a");
  EXPECT_EQ(files[1].name, "b.glsl");
  EXPECT_EQ(files[1].text, "");  // an empty file is a file
}

TEST(EmbeddedBlock, ARecordCutByTheEndOfTheBlockIsNotRead) {
  using namespace std::string_literals;
  const std::string b = "a.glsl\0a\0x\0b.glsl\0b\0no terminator"s;
  const std::vector<EmbeddedFile> files = parse_embedded_block(b.data(), b.size());
  ASSERT_EQ(files.size(), 1u);
  EXPECT_EQ(files[0].text, "x");
  EXPECT_TRUE(parse_embedded_block(b.data(), 0).empty());
}

}  // namespace
}  // namespace prt
