// The text form of `prtlab info`'s summaries: the JSON that `info --json` prints (cmd_info.cpp
// builds it once), rendered as indented lines for a person. Numbers print with 6 significant
// digits ("-" for null); every entry of j["warnings"] ends the output as "warning: ...".
#pragma once

#include <string>

#include <nlohmann/json.hpp>

namespace prt::cli {

// Print the summary j of the file at path (j["type"]: mesh, envmap, precompute directory,
// array or scene) to stdout.
void print_info_text(const std::string& path, const nlohmann::json& j);

}  // namespace prt::cli
