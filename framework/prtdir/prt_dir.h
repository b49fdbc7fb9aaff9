// prtlab/prtdir/prt_dir.h — the precompute directory (DIR of `prtlab precompute --out DIR`) as
// one generation: what precompute publishes and what render, view and info accept.
//
// A generation is meta.json plus the arrays it lists. meta.json is the record:
//   "format": "prtlab-dir/2"
//   "files": { "<name>.npy": {"shape": [...], "dtype": "<f8", "sha256": "<64 hex>"}, ... }
//   "scene_keys": { "mesh": …, "albedo": …, "envmap": …, "glossy_vertices": … }
// plus the settings and stages of the run (precompute/precompute.h). sha256 is the SHA-256 of
// the whole .npy file (OpenSSL's libcrypto; Python's hashlib.sha256 gives the same digest, so
// tools and tests can check a DIR without prtlab). The scene keys are content hashes of what
// the arrays were computed from (scene_keys() below): a reader with the scene at hand compares
// them and refuses arrays made for another geometry, albedo or envmap.
//
// Publishing (publish_generation) is all-or-nothing: every file of the new generation is
// written into a staging directory beside DIR (".<DIR name>.new-<pid>-<n>"), flushed, and then
// swapped with DIR in one renameat2(RENAME_EXCHANGE) — so a kill or a full disk at any point
// leaves DIR holding the old generation or the new one, never a mix. Files in DIR that are not
// part of a generation (a user's images, say) are carried over (hard links). A filesystem
// without RENAME_EXCHANGE (EINVAL) falls back to two renames with a window of microseconds in
// which DIR is absent; a crash there leaves the new generation in the staging directory
// (docs/cli.md, "the precompute directory").
//
// Reading (open_generation) checks, before a byte of an array is used: meta.json exists and is
// of this format; each file asked for is listed, present, of the listed size and SHA-256; the
// scene keys asked for match. Each failure is an InputError naming the file and what is wrong,
// ending in "re-run prtlab precompute".
#pragma once

#include <functional>
#include <map>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/error.h"
#include "envmap/envmap.h"
#include "mesh/mesh.h"
#include "scene/scene.h"

namespace prt {

inline constexpr const char* kPrtDirFormat = "prtlab-dir/2";

/// What the arrays of a DIR were computed from. Empty strings are "not known" and not compared.
struct SceneKeys {
  std::string mesh;             ///< positions, normals, indices of the scene mesh
  std::string albedo;           ///< per-vertex ρ
  std::string envmap;           ///< the envmap's layout, size and texels
  std::string glossy_vertices;  ///< the glossy vertex list ("" without glossy materials)
  nlohmann::json to_json() const;
  static SceneKeys from_json(const nlohmann::json& j);
};

/// The keys of a scene as loaded (the mesh of build_scene_mesh, the albedo per vertex).
SceneKeys scene_keys(const Mesh& mesh, const std::vector<double>& albedo, const EnvMap& env);
/// The same from the scene (albedo: vertex_albedo(scene, mesh)); what readers check a DIR with.
SceneKeys scene_keys(const Scene& scene, const Mesh& mesh, const EnvMap& env);
std::string mesh_key(const Mesh& mesh);
std::string envmap_key(const EnvMap& env);
std::string glossy_vertices_key(const std::vector<uint32_t>& vertices);

/// SHA-256 of a whole file as 64 lowercase hex digits; InputError when it cannot be read.
std::string file_sha256(const std::string& path);

/// One file of a generation: written by `write(path)` into the staging directory.
struct GenerationFile {
  std::string name;  ///< "light.npy", a plain name (no '/')
  std::function<void(const std::string& path)> write;
};

/// The directory publish_generation(dir) would replace, resolved (absolute, symlink followed),
/// or InputError(dir, "", …) when it cannot be one: the filesystem root, an existing
/// non-directory, or the working directory or one above it (the swap replaces DIR whole).
/// precompute calls it before any work.
std::string check_generation_dir(const std::string& dir);

/// Writes files into a fresh staging directory, records their shape/dtype/sha256 under
/// meta["files"] (read back from what was written), writes meta.json last, and swaps the
/// staging directory with dir (created if absent; its parent is created too). On any error the
/// staging directory is removed and dir is untouched.
void publish_generation(const std::string& dir, const std::vector<GenerationFile>& files,
                        nlohmann::json meta);

/// A verified generation: its meta.json and the paths of the files checked.
struct Generation {
  std::string dir;
  nlohmann::json meta;
  std::string meta_text;  ///< meta.json as read (it lists every file's SHA-256)
  std::string path(const std::string& name) const { return dir + "/" + name; }
  bool lists(const std::string& name) const;
  /// The check open_generation makes of each file it is asked for (listed, present, of the
  /// listed size and SHA-256), for a file a reader needs only when the generation lists it
  /// (the hybrid's lights.npy): called inside read_one_generation's read, it is of the same
  /// generation as the other files. InputError naming the file, as open_generation's.
  void verify(const std::string& name) const;
  /// DIR/meta.json still reads as it did: nothing was published into DIR since. The files are
  /// verified before they are read, so a publish between the two (or between two files) would
  /// mix generations of the same shapes without a word: a reader calls this after reading its
  /// arrays and reads again when it is false (read_one_generation).
  bool unchanged() const;
};

/// Reads DIR/meta.json and verifies the named files and the non-empty keys of `expect`
/// (see the file comment). `need` may name files that are optional: use `lists()` first.
Generation open_generation(const std::string& dir, const std::vector<std::string>& need,
                           const SceneKeys& expect = {});

/// The failure of read_one_generation.
[[noreturn]] void changing_generation(const std::string& dir, int attempts);

/// read(Generation) → T, with g = open_generation(dir, need, expect), again while g is not
/// unchanged() afterwards (a precompute published meanwhile); an InputError naming
/// DIR/meta.json when it changed on each of 5 readings.
template <typename Read>
auto read_one_generation(const std::string& dir, const std::vector<std::string>& need,
                         const SceneKeys& expect, Read&& read) {
  constexpr int kAttempts = 5;
  for (int attempt = 1;; ++attempt) {
    const Generation g = open_generation(dir, need, expect);
    try {
      auto result = read(g);
      if (g.unchanged()) return result;
    } catch (const InputError&) {
      if (g.unchanged()) throw;  // DIR's own fault, not a mix of two generations
    }
    if (attempt == kAttempts) changing_generation(dir, kAttempts);
  }
}

}  // namespace prt
