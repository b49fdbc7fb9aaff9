// prtlab/scene/json_reader.h — typed, strict access to a parsed JSON document.
//
// Every accessor takes the value and its JSON pointer (RFC 6901: "/objects/1/material") and
// throws InputError(file, pointer, what) on a wrong type or range, quoting the bad value:
//   scenes/demo.json: /prt/order: expected an integer, got string "2"
//   scenes/demo.json: /camera/fov_deg: must be in [0.1, 179] degrees, got 180 (...)
// check_keys() rejects keys a schema does not know, so that a typo ("sampels") is an error
// instead of a silently ignored setting. Used by scene_json.cpp; small enough to reuse.
#pragma once

#include <cstdint>
#include <initializer_list>
#include <string>

#include <glm/vec3.hpp>
#include <nlohmann/json.hpp>

namespace prt {

class JsonReader {
 public:
  using json = nlohmann::json;

  /// file: the document's path as the user gave it (for messages).
  explicit JsonReader(std::string file) : file_(std::move(file)) {}

  [[noreturn]] void fail(const std::string& pointer, const std::string& what) const;

  /// "/a" + "b~c/d" → "/a/b~0c~1d" (RFC 6901 escaping); index form for arrays.
  static std::string child(const std::string& pointer, const std::string& key);
  static std::string child(const std::string& pointer, size_t index);
  /// How a value is quoted in messages: `string "abc"`, `number 1.5`, `array of 2 elements`, …
  static std::string describe(const json& v);

  /// v must be an object whose keys are all in allowed.
  void check_object(const json& v, const std::string& pointer,
                    std::initializer_list<const char*> allowed) const;
  /// The member or nullptr when absent (v must be an object).
  static const json* find(const json& v, const char* key);

  double number(const json& v, const std::string& pointer) const;  ///< finite
  /// An integer in [lo, hi]; an integral float such as 1e6 is accepted.
  int64_t integer(const json& v, const std::string& pointer, int64_t lo, int64_t hi) const;
  uint64_t unsigned_integer(const json& v, const std::string& pointer) const;
  std::string string(const json& v, const std::string& pointer) const;
  bool boolean(const json& v, const std::string& pointer) const;
  /// An array of exactly three finite numbers.
  glm::dvec3 vec3(const json& v, const std::string& pointer) const;

  const std::string& file() const { return file_; }

 private:
  std::string file_;
};

/// "must be in [lo, hi), got 1.2"-style helpers: the number as the shortest round-trip string.
std::string format_number(double v);

}  // namespace prt
