#include "scene/json_reader.h"

#include <cmath>
#include <vector>

#include "core/error.h"

namespace prt {

std::string format_number(double v) { return nlohmann::json(v).dump(); }

namespace {

/// A number as the document wrote it, for "got …": nlohmann parses "-0" as the signed integer 0,
/// which dump() writes "0" — a message "must be >= 0, got 0" quoted what the user did not write.
/// Parsed non-negative integers are unsigned, so a signed 0 can only have been "-0" (the
/// readers are given parsed documents; a json(0) built in code would also print "-0").
std::string written(const nlohmann::json& v) {
  return v.is_number_integer() && v.get<int64_t>() == 0 ? "-0" : v.dump();
}

}  // namespace

void JsonReader::fail(const std::string& pointer, const std::string& what) const {
  throw InputError(file_, pointer, what);
}

std::string JsonReader::child(const std::string& pointer, const std::string& key) {
  std::string out = pointer + "/";
  for (char c : key) {
    if (c == '~')
      out += "~0";
    else if (c == '/')
      out += "~1";
    else
      out += c;
  }
  return out;
}

std::string JsonReader::child(const std::string& pointer, size_t index) {
  return pointer + "/" + std::to_string(index);
}

std::string JsonReader::describe(const json& v) {
  switch (v.type()) {
    case json::value_t::null:
      return "null";
    case json::value_t::boolean:
      return std::string("boolean ") + (v.get<bool>() ? "true" : "false");
    case json::value_t::number_integer:
    case json::value_t::number_unsigned:
    case json::value_t::number_float:
      return "number " + v.dump();
    case json::value_t::string: {
      std::string s = v.dump();  // quoted and escaped
      if (s.size() > 64) s = s.substr(0, 60) + "...\"";
      return "string " + s;
    }
    case json::value_t::array:
      return "array of " + std::to_string(v.size()) + (v.size() == 1 ? " element" : " elements");
    case json::value_t::object:
      return "object";
    default:
      return "unsupported value";
  }
}

void JsonReader::check_object(const json& v, const std::string& pointer,
                              std::initializer_list<const char*> allowed) const {
  if (!v.is_object()) fail(pointer, "expected an object, got " + describe(v));
  for (auto it = v.begin(); it != v.end(); ++it) {
    bool known = false;
    for (const char* a : allowed) known = known || it.key() == a;
    if (known) continue;
    std::string list;
    for (const char* a : allowed) list += (list.empty() ? "" : ", ") + std::string(a);
    fail(child(pointer, it.key()),
         "unknown key \"" + it.key() + "\" (expected one of: " + list + ")");
  }
}

const nlohmann::json* JsonReader::find(const json& v, const char* key) {
  auto it = v.find(key);
  return it == v.end() ? nullptr : &*it;
}

double JsonReader::number(const json& v, const std::string& pointer) const {
  if (!v.is_number()) fail(pointer, "expected a number, got " + describe(v));
  double d = v.get<double>();
  // JSON has no NaN, but 1e999 parses to infinity.
  if (!std::isfinite(d)) fail(pointer, "expected a finite number, got " + v.dump());
  return d;
}

int64_t JsonReader::integer(const json& v, const std::string& pointer, int64_t lo,
                            int64_t hi) const {
  const std::string range = "must be in " + std::to_string(lo) + ".." + std::to_string(hi);
  if (!v.is_number()) fail(pointer, "expected an integer, got " + describe(v));
  int64_t i = 0;
  if (v.is_number_unsigned()) {
    uint64_t u = v.get<uint64_t>();
    if (u > static_cast<uint64_t>(hi)) fail(pointer, range + ", got " + written(v));
    i = static_cast<int64_t>(u);
  } else if (v.is_number_integer()) {
    i = v.get<int64_t>();
  } else {
    double d = v.get<double>();
    if (!std::isfinite(d) || d != std::floor(d))
      fail(pointer, "expected an integer, got " + describe(v));
    if (d < static_cast<double>(lo) || d > static_cast<double>(hi))
      fail(pointer, range + ", got " + written(v));
    i = static_cast<int64_t>(d);
  }
  if (i < lo || i > hi) fail(pointer, range + ", got " + written(v));
  return i;
}

uint64_t JsonReader::unsigned_integer(const json& v, const std::string& pointer) const {
  if (v.is_number_unsigned()) return v.get<uint64_t>();
  // JSON's -0 is 0 (as -0.0 is, below): only a value below zero is refused.
  if (v.is_number_integer() && v.get<int64_t>() == 0) return 0;
  if (v.is_number_integer()) fail(pointer, "must be >= 0, got " + written(v));
  if (v.is_number_float()) {
    double d = v.get<double>();
    // Above 2^53 a double no longer holds every integer: the seed the user typed may be lost.
    if (std::isfinite(d) && d == std::floor(d) && d >= 0 && d <= 9007199254740992.0)
      return static_cast<uint64_t>(d);
  }
  fail(pointer, "expected a non-negative integer, got " + describe(v));
}

std::string JsonReader::string(const json& v, const std::string& pointer) const {
  if (!v.is_string()) fail(pointer, "expected a string, got " + describe(v));
  return v.get<std::string>();
}

bool JsonReader::boolean(const json& v, const std::string& pointer) const {
  if (!v.is_boolean()) fail(pointer, "expected true or false, got " + describe(v));
  return v.get<bool>();
}

glm::dvec3 JsonReader::vec3(const json& v, const std::string& pointer) const {
  if (!v.is_array() || v.size() != 3)
    fail(pointer, "expected an array of 3 numbers, got " + describe(v));
  return {number(v[0], child(pointer, size_t{0})), number(v[1], child(pointer, size_t{1})),
          number(v[2], child(pointer, size_t{2}))};
}

}  // namespace prt
