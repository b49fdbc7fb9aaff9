#include "prtdir/prt_dir.h"

#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fcntl.h>
#include <filesystem>
#include <memory>
#include <set>
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include <openssl/evp.h>

#include "core/content_hash.h"
#include "core/error.h"
#include "core/file_io.h"
#include "core/npy.h"

namespace prt {
namespace fs = std::filesystem;
namespace {

/// The names a generation owns even when its meta.json does not list them (an older prtlab's
/// DIR): they are never carried over from the old DIR into a new generation.
bool generation_name(const std::string& name) {
  auto starts = [&](const char* p) { return name.rfind(p, 0) == 0; };
  return name == "meta.json" || name == "light.npy" || name == "glossy_vertices.npy" ||
         name == "lights.npy" || name == "light_residual.npy" ||
         (starts("transfer_") && name.size() > 4 && name.substr(name.size() - 4) == ".npy");
}

void fsync_path(const std::string& path, bool directory) {
  const int fd = ::open(path.c_str(), (directory ? O_RDONLY | O_DIRECTORY : O_RDONLY) | O_CLOEXEC);
  if (fd < 0) return;  // best effort: a crash of the machine, not of prtlab, is what it guards
  ::fsync(fd);
  ::close(fd);
}

/// Files of the old DIR that no generation owns, hard-linked (or copied) into staging.
void carry_over(const fs::path& old_dir, const fs::path& staging,
                const std::set<std::string>& listed) {
  std::error_code ec;
  if (!fs::is_directory(old_dir, ec)) return;
  for (const auto& e : fs::directory_iterator(old_dir, ec)) {
    const std::string name = e.path().filename().string();
    if (generation_name(name) || listed.count(name) || fs::exists(staging / name)) continue;
    fs::copy(e.path(), staging / name,
             fs::copy_options::recursive | fs::copy_options::create_hard_links, ec);
    if (ec) {  // another filesystem: copy the bytes
      ec.clear();
      fs::copy(e.path(), staging / name, fs::copy_options::recursive, ec);
    }
    if (ec)
      throw InputError(e.path().string(), "",
                       "cannot carry over into the new generation: " + ec.message());
  }
}

std::set<std::string> listed_files(const fs::path& dir) {
  std::set<std::string> out;
  try {
    const nlohmann::json j = nlohmann::json::parse(read_file((dir / "meta.json").string()));
    if (j.contains("files") && j["files"].is_object())
      for (const auto& [name, _] : j["files"].items()) out.insert(name);
  } catch (const std::exception&) {  // no or unreadable meta.json: nothing listed
  }
  return out;
}

std::atomic<int> g_staging_counter{0};

/// Staging directories of runs that were killed (".<name>.new-<pid>-<n>" whose pid is gone):
/// never a generation, removed before a new one is staged.
void remove_dead_staging(const fs::path& parent, const std::string& name) {
  std::error_code ec;
  const std::string prefix = std::string(".").append(name).append(".new-");
  for (const auto& e : fs::directory_iterator(parent, ec)) {
    const std::string f = e.path().filename().string();
    if (f.rfind(prefix, 0) != 0) continue;
    const long pid = std::strtol(f.c_str() + prefix.size(), nullptr, 10);
    if (pid > 0 && ::kill(static_cast<pid_t>(pid), 0) != 0 && errno == ESRCH)
      fs::remove_all(e.path(), ec);
  }
}

}  // namespace

nlohmann::json SceneKeys::to_json() const {
  return {
      {"mesh", mesh}, {"albedo", albedo}, {"envmap", envmap}, {"glossy_vertices", glossy_vertices}};
}

SceneKeys SceneKeys::from_json(const nlohmann::json& j) {
  SceneKeys k;
  auto get = [&](const char* name) {
    return j.contains(name) && j[name].is_string() ? j[name].get<std::string>() : std::string();
  };
  k.mesh = get("mesh");
  k.albedo = get("albedo");
  k.envmap = get("envmap");
  k.glossy_vertices = get("glossy_vertices");
  return k;
}

std::string mesh_key(const Mesh& mesh) {
  ContentHash h;
  h.add(std::string("mesh/v1"))
      .add_vector(mesh.positions)
      .add_vector(mesh.normals)
      .add_vector(mesh.indices);
  return h.hex();
}

std::string envmap_key(const EnvMap& env) {
  ContentHash h;
  h.add(std::string("envmap/v1")).add(static_cast<int64_t>(env.layout()));
  h.add(static_cast<int64_t>(env.width())).add(static_cast<int64_t>(env.height()));
  const int faces = env.layout() == EnvLayout::Cubemap ? 6 : 1;
  for (int f = 0; f < faces; ++f) h.add_vector(env.face(f));
  return h.hex();
}

std::string glossy_vertices_key(const std::vector<uint32_t>& vertices) {
  return ContentHash().add(std::string("glossy_vertices/v1")).add_vector(vertices).hex();
}

SceneKeys scene_keys(const Mesh& mesh, const std::vector<double>& albedo, const EnvMap& env) {
  SceneKeys k;
  k.mesh = mesh_key(mesh);
  k.albedo = ContentHash().add(std::string("albedo/v1")).add_vector(albedo).hex();
  k.envmap = envmap_key(env);
  return k;
}

SceneKeys scene_keys(const Scene& scene, const Mesh& mesh, const EnvMap& env) {
  return scene_keys(mesh, vertex_albedo(scene, mesh), env);
}

std::string file_sha256(const std::string& path) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) throw InputError(path, "", std::string("cannot open: ") + std::strerror(errno));
  std::unique_ptr<EVP_MD_CTX, decltype(&EVP_MD_CTX_free)> ctx(EVP_MD_CTX_new(), EVP_MD_CTX_free);
  PRT_ASSERT(ctx && EVP_DigestInit_ex(ctx.get(), EVP_sha256(), nullptr) == 1, "SHA-256 context");
  std::vector<unsigned char> buf(1 << 20);
  for (;;) {
    const ssize_t n = ::read(fd, buf.data(), buf.size());
    if (n < 0) {
      const int err = errno;
      ::close(fd);
      throw InputError(path, "", std::string("cannot read: ") + std::strerror(err));
    }
    if (n == 0) break;
    EVP_DigestUpdate(ctx.get(), buf.data(), static_cast<size_t>(n));
  }
  ::close(fd);
  unsigned char md[EVP_MAX_MD_SIZE];
  unsigned int len = 0;
  EVP_DigestFinal_ex(ctx.get(), md, &len);
  static const char* hex = "0123456789abcdef";
  std::string out;
  for (unsigned int i = 0; i < len; ++i) out += {hex[md[i] >> 4], hex[md[i] & 15]};
  return out;
}

std::string check_generation_dir(const std::string& dir_arg) {
  if (dir_arg.empty()) throw InputError("<DIR>", "", "an empty path is not a directory");
  std::error_code ec;
  // Absolute first: "." and ".." must name the directories they are, so that the staging
  // directory goes beside DIR (before, "--out ." staged inside DIR and copied DIR into itself).
  fs::path dir = fs::absolute(fs::path(dir_arg), ec).lexically_normal();
  if (ec) throw InputError(dir_arg, "", "cannot resolve the path: " + ec.message());
  if (dir.filename().empty()) dir = dir.parent_path();        // "out/" → "out"
  if (fs::is_symlink(dir, ec)) dir = fs::canonical(dir, ec);  // swap the target, not the link
  if (!dir.has_relative_path())
    throw InputError(dir_arg, "", "is the root directory, not a precompute DIR of its own");
  if (fs::exists(dir, ec) && !fs::is_directory(dir, ec))
    throw InputError(dir_arg, "", "exists and is not a directory (expected a precompute DIR)");
  // The whole DIR is swapped for the new generation: never the directory a user works in or
  // one above it ("--out .", "--out ..", "--out ~" from inside it).
  const fs::path cwd = fs::weakly_canonical(fs::current_path(ec), ec);
  const fs::path real = fs::weakly_canonical(dir, ec);
  if (!ec && !cwd.empty()) {
    auto c = cwd.begin();
    auto r = real.begin();
    while (r != real.end() && c != cwd.end() && *r == *c) ++r, ++c;
    if (r == real.end())
      throw InputError(dir_arg, "",
                       "is the working directory or one above it (" + cwd.string() +
                           "); precompute replaces DIR whole: give a directory of its own, "
                           "e.g. --out prt");
  }
  // Where the staging directory will be made (DIR's parent, or the nearest part of it that
  // exists), probed with a directory made and removed: an unwritable place (a read-only
  // filesystem, /sys, a directory without write permission) failed only at publish, after all
  // of the precompute's work.
  fs::path at = dir.parent_path();
  while (!at.empty() && !fs::exists(at, ec) && at != at.parent_path()) at = at.parent_path();
  if (!fs::is_directory(at, ec))
    throw InputError(dir_arg, "", at.string() + " is not a directory: DIR cannot be made there");
  const fs::path probe =
      at / ("." + dir.filename().string() + ".probe-" + std::to_string(::getpid()));
  if (::mkdir(probe.c_str(), 0700) != 0)
    throw InputError(dir_arg, "",
                     "cannot create a directory in " + at.string() + " (" + std::strerror(errno) +
                         "): precompute would fail after all its work");
  ::rmdir(probe.c_str());
  return dir.string();
}

void publish_generation(const std::string& dir_arg, const std::vector<GenerationFile>& files,
                        nlohmann::json meta) {
  const fs::path dir = check_generation_dir(dir_arg);
  std::error_code ec;
  const fs::path parent = dir.parent_path();
  make_directories(parent.string());
  remove_dead_staging(parent, dir.filename().string());
  // (Built with append: GCC 12's -Wrestrict misfires on "literal" + std::string at -O3.)
  std::string name = ".";
  name.append(dir.filename().string()).append(".new-").append(std::to_string(::getpid()));
  name.append("-").append(std::to_string(g_staging_counter++));
  const fs::path staging = parent / name;
  fs::remove_all(staging, ec);
  make_directories(staging.string());
  try {
    nlohmann::json listed = nlohmann::json::object();
    for (const GenerationFile& f : files) {
      PRT_ASSERT(!f.name.empty() && f.name.find('/') == std::string::npos && f.name != "meta.json",
                 "a generation file is a plain name");
      const std::string path = (staging / f.name).string();
      f.write(path);
      const NpyArray a = read_npy(path);  // what was really written, not what was meant
      listed[f.name] = {{"shape", a.shape},
                        {"dtype", npy_descr(a.type)},
                        {"sha256", file_sha256(path)},
                        {"bytes", fs::file_size(path)}};
      fsync_path(path, false);
    }
    meta["format"] = kPrtDirFormat;
    meta["files"] = listed;
    // Strings that are not UTF-8 (a Latin-1 scene path) as U+FFFD: dump would throw after
    // the whole precompute (type_error.316, exit 3).
    write_file_atomic((staging / "meta.json").string(),
                      meta.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) + "\n");
    fsync_path((staging / "meta.json").string(), false);
    carry_over(dir, staging, listed_files(dir));
    fsync_path(staging.string(), true);
    if (!fs::exists(dir, ec)) {
      if (::rename(staging.c_str(), dir.c_str()) != 0)
        throw InputError(dir_arg, "", std::string("cannot publish: ") + std::strerror(errno));
    } else if (::renameat2(AT_FDCWD, staging.c_str(), AT_FDCWD, dir.c_str(), RENAME_EXCHANGE) !=
               0) {
      if (errno != EINVAL && errno != ENOSYS)
        throw InputError(dir_arg, "", std::string("cannot publish: ") + std::strerror(errno));
      // No RENAME_EXCHANGE here: old DIR aside, new one in, old one removed below.
      const fs::path aside = staging.string() + ".old";
      if (::rename(dir.c_str(), aside.c_str()) != 0 || ::rename(staging.c_str(), dir.c_str()) != 0)
        throw InputError(dir_arg, "", std::string("cannot publish: ") + std::strerror(errno));
      fs::rename(aside, staging, ec);
    }
    fsync_path(parent.string(), true);
  } catch (...) {
    fs::remove_all(staging, ec);
    throw;
  }
  fs::remove_all(staging, ec);  // now the old generation (or nothing)
}

}  // namespace prt
