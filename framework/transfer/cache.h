// prtlab/transfer/cache.h — the content-keyed cache of precompute results.
//
// An entry is one .npy file, <cache dir>/<kind>-<key>.npy, where kind is "light" or
// "transfer_<mode>" and key is a ContentHash (core/content_hash.h) of everything the array
// depends on (docs/cli.md):
//   light     the envmap's layout, size and texels + order + the executable
//   transfer  positions, normals, indices, per-vertex albedo + order, samples, seed
//             (+ bounces and the bounce-0 input for interreflected) + the executable
// "The executable" is its identity (core/executable_identity.h): a hash of every byte of
// /proc/self/exe but the build-id note and the lesson's embedded GLSL (the renderer's fallback,
// which no precompute result depends on). Rebuilding prtlab after editing C++ — a part of the
// lesson or the framework — changes other bytes and so every key: a stale result is never
// served. Rebuilding after editing only a lesson shader (assignments/shaders/) changes only
// those left-out bytes: every entry stays valid. Entries are written atomically; an entry that
// cannot be read back (truncated, wrong shape) counts as a miss and is rewritten.
#pragma once

#include <string>
#include <vector>

#include "core/npy.h"
#include "envmap/envmap.h"
#include "mesh/mesh.h"
#include "scene/scene.h"

namespace prt {

/// executable_identity_hash of the running executable's bytes (computed once per process);
/// "unknown-executable" where /proc/self/exe cannot be read.
const std::string& executable_hash();

/// $PRTLAB_CACHE if set and non-empty; else, for a binary in its build tree,
/// <repository>/.cache/prtlab; else (installed or copied) $XDG_CACHE_HOME/prtlab or
/// ~/.cache/prtlab.
std::string default_cache_dir();

/// extra: what else the light depends on (the lesson's name and identity, lesson_table.h).
std::string light_cache_key(const EnvMap& env, int order, const std::string& extra = "");

/// extra: anything else the mode depends on (for interreflected: bounces and the content hash
/// of an --inputs-from bounce-0 file), folded into the key.
std::string transfer_cache_key(TransferMode mode, const Mesh& mesh,
                               const std::vector<double>& albedo, const PrtSettings& prt,
                               const std::string& extra);

class ArrayCache {
 public:
  /// enabled = false: every lookup misses and store() does nothing (--no-cache).
  ArrayCache(std::string dir, bool enabled) : dir_(std::move(dir)), enabled_(enabled) {}
  bool enabled() const { return enabled_; }
  std::string path(const std::string& kind, const std::string& key) const;
  /// The entry if present and of the expected shape; false otherwise (a bad entry is a miss).
  bool load(const std::string& kind, const std::string& key, const std::vector<size_t>& shape,
            NpyArray* out) const;
  /// Whether an entry is there and large enough for shape (for planning: the header is not
  /// parsed; load() still checks everything).
  bool has(const std::string& kind, const std::string& key, const std::vector<size_t>& shape) const;
  /// A text kept beside an entry (<entry>.note): the TODO warnings of a result computed through
  /// a stub, replayed when the entry is served. store_note("") removes it; load_note → "" if none.
  void store_note(const std::string& kind, const std::string& key, const std::string& text) const;
  std::string load_note(const std::string& kind, const std::string& key) const;
  void store(const std::string& kind, const std::string& key, const double* data,
             const std::vector<size_t>& shape) const;
  void store(const std::string& kind, const std::string& key, const float* data,
             const std::vector<size_t>& shape) const;

 private:
  std::string dir_;
  bool enabled_;
};

}  // namespace prt
