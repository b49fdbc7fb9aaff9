// prtlab/prtdir/generation_read.cpp — the reading side of prt_dir.h: open_generation checks a
// DIR's meta.json and files before a byte of an array is used, and Generation::unchanged lets a
// reader see that a publish came in while it read (read_one_generation).
#include <filesystem>
#include <string>
#include <vector>

#include "core/error.h"
#include "core/file_io.h"
#include "prtdir/prt_dir.h"

namespace prt {
namespace fs = std::filesystem;
namespace {

/// meta.json's structure, before any field of it is used: meta.json is not hashed, so an edit
/// of it must be refused by field (InputError), never reach a JSON type error (exit 3) or make
/// a reader look outside DIR. Fields the readers use: format, files (name → shape, dtype,
/// sha256, bytes), scene_keys, stages (render's note on the lights stage).
void check_meta(const nlohmann::json& m, const std::string& meta_path, const std::string& rerun) {
  auto fail = [&](const std::string& field, const std::string& what) {
    throw InputError(meta_path, field, what + rerun);
  };
  if (!m.is_object()) fail("", "is not a JSON object");
  if (!m.contains("format") || !m["format"].is_string() ||
      m["format"].get<std::string>() != kPrtDirFormat)
    fail("format", "is not \"" + std::string(kPrtDirFormat) +
                       "\" (written by an older prtlab, or not by prtlab)");
  if (!m.contains("files") || !m["files"].is_object())
    fail("files", "is missing or not an object of file records");
  for (const auto& [name, f] : m["files"].items()) {
    const std::string at = "files/" + name;
    if (name.empty() || name == "." || name == ".." || name.find('/') != std::string::npos ||
        name == "meta.json")
      fail(at, "is not the plain name of a file in the directory");
    if (!f.is_object()) fail(at, "is not an object {shape, dtype, sha256, bytes}");
    if (!f.contains("shape") || !f["shape"].is_array()) fail(at + "/shape", "is not an array");
    for (size_t i = 0; i < f["shape"].size(); ++i)
      if (!f["shape"][i].is_number_unsigned())
        fail(at + "/shape/" + std::to_string(i), "is not a non-negative integer");
    if (!f.contains("dtype") || !f["dtype"].is_string()) fail(at + "/dtype", "is not a string");
    if (!f.contains("sha256") || !f["sha256"].is_string() ||
        f["sha256"].get<std::string>().size() != 64 ||
        f["sha256"].get<std::string>().find_first_not_of("0123456789abcdef") != std::string::npos)
      fail(at + "/sha256", "is not 64 lowercase hex digits");
    if (f.contains("bytes") && !f["bytes"].is_number_unsigned())
      fail(at + "/bytes", "is not a non-negative integer");
  }
  if (m.contains("scene_keys")) {
    const nlohmann::json& k = m["scene_keys"];
    if (!k.is_object()) fail("scene_keys", "is not an object");
    for (const auto& [key, v] : k.items())
      if (!v.is_string()) fail("scene_keys/" + key, "is not a string");
  }
  if (m.contains("stages")) {
    const nlohmann::json& st = m["stages"];
    if (!st.is_array()) fail("stages", "is not an array");
    for (size_t i = 0; i < st.size(); ++i) {
      const std::string at = "stages/" + std::to_string(i);
      if (!st[i].is_object()) fail(at, "is not an object");
      for (const char* key : {"name", "status", "reason"})
        if (st[i].contains(key) && !st[i][key].is_string()) fail(at + "/" + key, "is not a string");
    }
  }
}

}  // namespace

bool Generation::lists(const std::string& name) const {
  return meta.contains("files") && meta["files"].is_object() && meta["files"].contains(name);
}

void Generation::verify(const std::string& name) const {
  const std::string rerun = ": re-run prtlab precompute";
  const std::string p = path(name);
  std::error_code ec;
  if (!lists(name))
    throw InputError(p, "",
                     "is not part of the last precompute of " + dir +
                         " (meta.json does not list it; ask for its mode with --modes)" + rerun);
  const nlohmann::json& f = meta["files"][name];
  if (!fs::is_regular_file(p, ec)) {
    // Present but not a regular file (a FIFO, a device, a directory): read_file refuses it
    // by its kind, before opening it for reading (a FIFO would block).
    if (fs::exists(fs::symlink_status(p, ec))) (void)read_file(p);
    throw InputError(p, "", "is listed in meta.json but missing" + rerun);
  }
  if (f.contains("bytes") && f["bytes"].is_number_unsigned() &&
      fs::file_size(p, ec) != f["bytes"].get<uint64_t>())
    throw InputError(
        p, "",
        "has another size than meta.json records (changed since precompute wrote it)" + rerun);
  if (file_sha256(p) != f["sha256"].get<std::string>())
    throw InputError(p, "sha256",
                     "does not match meta.json (changed since precompute wrote it)" + rerun);
}

namespace {

/// One reading of DIR: meta.json (its text in *meta_text), then each needed file against it.
Generation open_generation_once(const std::string& dir, const std::vector<std::string>& need,
                                const SceneKeys& expect, std::string* meta_text) {
  const std::string rerun = ": re-run prtlab precompute";
  const std::string meta_path = dir + "/meta.json";
  std::error_code ec;
  if (!fs::is_directory(dir, ec))
    throw InputError(dir, "",
                     "is not a directory (expected the DIR of prtlab precompute --out DIR)");
  if (!fs::exists(meta_path, ec))
    throw InputError(meta_path, "",
                     "missing: " + dir + " is not a complete precompute directory" + rerun);
  Generation g;
  g.dir = dir;
  *meta_text = read_file(meta_path);
  g.meta_text = *meta_text;
  try {
    g.meta = nlohmann::json::parse(*meta_text);
  } catch (const nlohmann::json::exception& e) {
    throw InputError(meta_path, "", std::string("is not valid JSON (") + e.what() + ")" + rerun);
  }
  check_meta(g.meta, meta_path, rerun);
  for (const std::string& name : need) g.verify(name);
  const SceneKeys have = SceneKeys::from_json(g.meta.value("scene_keys", nlohmann::json::object()));
  auto check = [&](const std::string& want, const std::string& got, const char* key,
                   const char* what) {
    if (want.empty() || want == got) return;
    throw InputError(meta_path, std::string("scene_keys/") + key,
                     std::string("the arrays were computed for another ") + what +
                         " than this scene's (it changed since)" + rerun);
  };
  check(expect.mesh, have.mesh, "mesh", "geometry");
  check(expect.albedo, have.albedo, "albedo", "albedo");
  check(expect.envmap, have.envmap, "envmap", "environment map");
  check(expect.glossy_vertices, have.glossy_vertices, "glossy_vertices", "set of glossy vertices");
  return g;
}

}  // namespace

bool Generation::unchanged() const {
  try {
    return read_file(dir + "/meta.json") == meta_text;
  } catch (const InputError&) {
    return false;  // gone for a moment: the fallback publish's two renames
  }
}

void changing_generation(const std::string& dir, int attempts) {
  throw InputError(dir + "/meta.json", "",
                   "changed while its arrays were read, " + std::to_string(attempts) +
                       " times in a row (is a prtlab precompute publishing into " + dir +
                       " again and again?)");
}

Generation open_generation(const std::string& dir, const std::vector<std::string>& need,
                           const SceneKeys& expect) {
  // A precompute publishing into DIR meanwhile swaps the whole directory between our reading of
  // meta.json and of an array: the array then "does not match" a meta.json that is no longer
  // DIR's. Before: that was the error ("re-run prtlab precompute", though DIR was complete).
  // Read again while meta.json keeps changing under us; a mismatch it explains is not DIR's.
  constexpr int kAttempts = 5;
  for (int attempt = 1;; ++attempt) {
    std::string meta_text;
    try {
      return open_generation_once(dir, need, expect, &meta_text);
    } catch (const InputError&) {
      std::string now;
      try {
        now = read_file(dir + "/meta.json");
      } catch (const InputError&) {
      }
      if (attempt == kAttempts || meta_text.empty() || now == meta_text) throw;
    }
  }
}

}  // namespace prt
