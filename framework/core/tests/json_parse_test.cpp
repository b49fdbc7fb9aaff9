// core/json_parse.h. Issue 12 reproducers: 20,000 nested arrays crashed tinygltf (stack
// overflow) and "albedo": 1e400 was "internal error: number overflow", naming no file or field.
#include "core/json_parse.h"

#include <gtest/gtest.h>

#include "core/error.h"

namespace prt {
namespace {

std::string nested(int depth) {
  return "{\"asset\":{\"version\":\"2.0\"},\"extras\":" + std::string(size_t(depth), '[') +
         std::string(size_t(depth), ']') + "}";
}

TEST(JsonParse, DepthLimitRefusesBeforeParsing) {
  try {
    parse_json(nested(20000), "deep.gltf");
    FAIL() << "20,000 levels accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), "deep.gltf");
    // The outer "{" is level 1, so the 256th "[" is the first past the limit; 36 characters
    // come before the first "[".
    EXPECT_EQ(e.field(), "line 1, column " + std::to_string(36 + kMaxJsonDepth));
    EXPECT_NE(e.reason().find("deeper than 256"), std::string::npos) << e.reason();
  }
  EXPECT_NO_THROW(parse_json(nested(kMaxJsonDepth - 1), "ok.gltf"));  // + the outer object
}

TEST(JsonParse, BracketsInsideStringsDoNotCount) {
  const std::string s =
      "{\"a\": \"" + std::string(1000, '[') + "\\\"" + std::string(1000, '{') + "\"}";
  EXPECT_EQ(parse_json(s, "s.json")["a"].get<std::string>().size(), 2001u);
}

TEST(JsonParse, NumberOverflowNamesThePointer) {
  const std::string text =
      "{\"materials\": [{\"name\": \"a\", \"albedo\": 0.5}, {\"name\": \"b\", \"albedo\": 1e400}]}";
  try {
    parse_json(text, "scene.json");
    FAIL() << "1e400 accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), "scene.json");
    EXPECT_EQ(e.field(), "/materials/1/albedo");
    EXPECT_EQ(e.reason(), "number 1e400 is out of range (it overflows a double)");
  }
  try {
    parse_json("[1, 2, -1e999]", "a.json");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "/2");
  }
  try {
    parse_json("{\"a/b~c\": 1e309}", "k.json");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "/a~1b~0c");  // RFC 6901 escaping
  }
}

TEST(JsonParse, SyntaxErrorHasLineAndColumn) {
  try {
    parse_json("{\n  \"a\": [1, 2,,]\n}", "bad.json");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "line 2, column 14");
    EXPECT_EQ(e.reason().rfind("not valid JSON: ", 0), 0u) << e.reason();
  }
}

}  // namespace
}  // namespace prt
