// prtlab/core/json_parse.h — JSON text to a document, with every failure naming where.
//
// parse_json is the one way prtlab parses a JSON file (scenes, the glTF pre-check):
//   1. check_json_depth: a linear scan, allocating nothing, refuses nesting deeper than
//      kMaxJsonDepth (core/limits.h) before any parser sees the text. tinygltf 2.7 parses
//      recursively and overflows the stack near 20,000 levels (a 40 KB file); nlohmann copes
//      but spends ~25 bytes of memory per byte of such input. Brackets inside strings (with \"
//      escapes) do not count; nothing else is validated by the scan.
//   2. nlohmann's parser. A syntax error → InputError(path, "line L, column C", "not valid
//      JSON: …"); a number too large for a double (1e400) → InputError(path, JSON pointer of
//      the number, "number 1e400 is out of range (it overflows a double)"). nlohmann reports
//      the latter as out_of_range 406 with no position; a second pass with a SAX handler that
//      follows the pointer finds it.
#pragma once

#include <string>

#include <nlohmann/json.hpp>

#include "core/limits.h"

namespace prt {

/// InputError(path, "line L, column C", "JSON nested deeper than 256 levels …") at the first
/// bracket past max_depth.
void check_json_depth(const std::string& text, const std::string& path,
                      int max_depth = kMaxJsonDepth);

/// check_json_depth, then parse (see above).
nlohmann::json parse_json(const std::string& text, const std::string& path);

/// InputError(file, JSON pointer of the second occurrence, "duplicate key …") when an object of
/// the JSON text has a key twice: the parser keeps the last value and drops the first silently
/// (two "samples", or two "objects" arrays of which one is lost). text must parse. The same
/// pointer-following SAX pass as parse_json's second pass; scenes call it (a glTF or meta.json
/// with a duplicate key is taken as nlohmann reads it).
void check_unique_keys(const std::string& text, const std::string& file);

}  // namespace prt
