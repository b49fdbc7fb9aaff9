#include "core/json_parse.h"

#include <set>
#include <vector>

#include "core/error.h"

namespace prt {
namespace {

using json = nlohmann::json;

std::string line_column(const std::string& text, size_t byte) {
  size_t line = 1, col = 1;  // byte: 1-based offset of the character the parser stopped at
  for (size_t i = 0; i + 1 < byte && i < text.size(); ++i) {
    if (text[i] == '\n') {
      ++line;
      col = 1;
    } else {
      ++col;
    }
  }
  return "line " + std::to_string(line) + ", column " + std::to_string(col);
}

/// A SAX pass that builds nothing and follows the JSON pointer (RFC 6901) of the value being
/// parsed: it remembers the pointer where the parser gives up, and, with a file to name
/// (check_unique_keys), refuses a key an object already had.
class PointerSax : public nlohmann::json_sax<json> {
 public:
  explicit PointerSax(const std::string* unique_keys_file = nullptr) : file_(unique_keys_file) {}
  std::string pointer, token;
  bool failed = false;

  bool null() override { return value(); }
  bool boolean(bool) override { return value(); }
  bool number_integer(number_integer_t) override { return value(); }
  bool number_unsigned(number_unsigned_t) override { return value(); }
  bool number_float(number_float_t, const string_t&) override { return value(); }
  bool string(string_t&) override { return value(); }
  bool binary(binary_t&) override { return value(); }
  bool start_object(std::size_t) override { return open(false); }
  bool start_array(std::size_t) override { return open(true); }
  bool end_object() override { return close(); }
  bool end_array() override { return close(); }
  bool key(string_t& k) override {
    Level& l = levels_.back();
    l.key = k;
    if (file_ && !l.keys.insert(k).second)
      throw InputError(*file_, current(),
                       "duplicate key \"" + k +
                           "\" in this object (a JSON parser keeps one of the two silently)");
    return true;
  }
  bool parse_error(std::size_t, const std::string& last_token,
                   const nlohmann::detail::exception&) override {
    failed = true;
    token = last_token;
    pointer = current();
    return false;
  }

 private:
  struct Level {
    bool array;
    size_t index = 0;
    std::string key;
    std::set<std::string> keys;  ///< only with a file (check_unique_keys)
  };
  std::string current() const {
    std::string p;
    for (const Level& l : levels_) {
      p += "/";
      if (l.array) {
        p += std::to_string(l.index);
        continue;
      }
      for (char c : l.key)
        p += c == '~' ? std::string("~0") : c == '/' ? std::string("~1") : std::string(1, c);
    }
    return p;
  }
  bool value() {
    if (!levels_.empty() && levels_.back().array) ++levels_.back().index;
    return true;
  }
  bool open(bool array) {
    levels_.push_back({array, 0, "", {}});
    return true;
  }
  bool close() {
    levels_.pop_back();
    return value();
  }
  const std::string* file_;
  std::vector<Level> levels_;
};

}  // namespace

void check_json_depth(const std::string& text, const std::string& path, int max_depth) {
  int depth = 0;
  bool in_string = false, escaped = false;
  for (size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (in_string) {
      if (escaped)
        escaped = false;
      else if (c == '\\')
        escaped = true;
      else if (c == '"')
        in_string = false;
      continue;
    }
    if (c == '"') {
      in_string = true;
    } else if (c == '[' || c == '{') {
      if (++depth > max_depth)
        throw InputError(path, line_column(text, i + 1),
                         "JSON nested deeper than " + std::to_string(max_depth) +
                             " levels of arrays/objects (prtlab's limit; no scene or glTF "
                             "needs more)");
    } else if ((c == ']' || c == '}') && depth > 0) {
      --depth;
    }
  }
}

json parse_json(const std::string& text, const std::string& path) {
  check_json_depth(text, path);
  try {
    return json::parse(text);
  } catch (const json::parse_error& e) {
    std::string msg = e.what();
    // "[json.exception.parse_error.101] parse error at line 1, column 2: syntax error …"
    if (auto p = msg.find(": "); p != std::string::npos && msg.find("parse error") < p)
      msg = msg.substr(p + 2);
    throw InputError(path, line_column(text, e.byte), "not valid JSON: " + msg);
  } catch (const json::exception& e) {
    // out_of_range 406 (a number overflows a double) and anything else without a position.
    PointerSax where;
    json::sax_parse(text, &where);
    if (where.failed)
      throw InputError(path, where.pointer.empty() ? "/" : where.pointer,
                       e.id == 406
                           ? "number " + where.token + " is out of range (it overflows a double)"
                           : std::string("not valid JSON: ") + e.what());
    throw InputError(path, "", std::string("not valid JSON: ") + e.what());
  }
}

void check_unique_keys(const std::string& text, const std::string& file) {
  PointerSax sax(&file);
  json::sax_parse(text, &sax);
}

}  // namespace prt
