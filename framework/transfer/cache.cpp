#include "transfer/cache.h"

#include <cstdio>
#include <cstdlib>
#include <sys/stat.h>

#include "core/content_hash.h"
#include "core/error.h"
#include "core/executable_identity.h"
#include "core/executable_path.h"
#include "core/file_io.h"

#ifndef PRTLAB_SOURCE_DIR
#define PRTLAB_SOURCE_DIR "."
#endif

namespace prt {

const std::string& executable_hash() {
  static const std::string hash = [] {
    try {
      // Every byte but the build-id and the lesson's embedded GLSL (core/executable_identity.h).
      return executable_identity_hash(read_file("/proc/self/exe"));
    } catch (const InputError&) {
      // No /proc (not Linux): nothing identifies the binary, so nothing may be reused.
      return std::string("unknown-executable");
    }
  }();
  return hash;
}

std::string default_cache_dir() {
  if (const char* env = std::getenv("PRTLAB_CACHE"); env && *env) return env;
  // A build tree's binary keeps its cache in its source tree (what `make clean` leaves); an
  // installed or copied one has no source tree to write into.
  if (running_from_build_tree()) return std::string(PRTLAB_SOURCE_DIR) + "/.cache/prtlab";
  if (const char* xdg = std::getenv("XDG_CACHE_HOME"); xdg && *xdg)
    return std::string(xdg) + "/prtlab";
  if (const char* home = std::getenv("HOME"); home && *home)
    return std::string(home) + "/.cache/prtlab";
  return ".cache/prtlab";
}

std::string light_cache_key(const EnvMap& env, int order, const std::string& extra) {
  ContentHash h;
  h.add(std::string("light/v1")).add(executable_hash()).add(extra).add(static_cast<int64_t>(order));
  h.add(static_cast<int64_t>(env.layout() == EnvLayout::Cubemap ? 0 : 1));
  h.add(static_cast<int64_t>(env.width())).add(static_cast<int64_t>(env.height()));
  const int faces = env.layout() == EnvLayout::Cubemap ? 6 : 1;
  for (int f = 0; f < faces; ++f) h.add_vector(env.face(f));
  return h.hex();
}

std::string transfer_cache_key(TransferMode mode, const Mesh& mesh,
                               const std::vector<double>& albedo, const PrtSettings& prt,
                               const std::string& extra) {
  ContentHash h;
  h.add(std::string("transfer/v1")).add(std::string(to_string(mode))).add(executable_hash());
  h.add_vector(mesh.positions).add_vector(mesh.normals).add_vector(mesh.indices);
  h.add_vector(albedo);
  h.add(static_cast<int64_t>(prt.order)).add(static_cast<int64_t>(prt.samples));
  h.add(static_cast<int64_t>(prt.seed)).add(extra);
  return h.hex();
}

std::string ArrayCache::path(const std::string& kind, const std::string& key) const {
  return dir_ + "/" + kind + "-" + key + ".npy";
}

bool ArrayCache::load(const std::string& kind, const std::string& key,
                      const std::vector<size_t>& shape, NpyArray* out) const {
  if (!enabled_) return false;
  const std::string p = path(kind, key);
  struct stat st;
  if (::stat(p.c_str(), &st) != 0) return false;
  try {
    NpyArray a = read_npy(p);
    if (a.shape != shape) return false;
    *out = std::move(a);
    return true;
  } catch (const InputError&) {
    return false;  // a damaged entry: recompute and overwrite
  }
}

bool ArrayCache::has(const std::string& kind, const std::string& key,
                     const std::vector<size_t>& shape) const {
  if (!enabled_) return false;
  size_t n = 1;
  for (size_t d : shape) n *= d;
  struct stat st;
  return ::stat(path(kind, key).c_str(), &st) == 0 && S_ISREG(st.st_mode) &&
         static_cast<size_t>(st.st_size) >= n * sizeof(float);
}

void ArrayCache::store_note(const std::string& kind, const std::string& key,
                            const std::string& text) const {
  if (!enabled_) return;
  const std::string p = path(kind, key) + ".note";
  if (text.empty()) {
    std::remove(p.c_str());
    return;
  }
  write_file_atomic(p, text);
}

std::string ArrayCache::load_note(const std::string& kind, const std::string& key) const {
  if (!enabled_) return "";
  const std::string p = path(kind, key) + ".note";
  struct stat st;
  if (::stat(p.c_str(), &st) != 0) return "";
  try {
    return read_file(p);
  } catch (const InputError&) {
    return "";
  }
}

void ArrayCache::store(const std::string& kind, const std::string& key, const double* data,
                       const std::vector<size_t>& shape) const {
  if (enabled_) write_npy(path(kind, key), data, shape);
}

void ArrayCache::store(const std::string& kind, const std::string& key, const float* data,
                       const std::vector<size_t>& shape) const {
  if (enabled_) write_npy(path(kind, key), data, shape);
}

}  // namespace prt
