#include "core/file_io.h"

#include <atomic>
#include <cerrno>
#include <cstring>
#include <fcntl.h>
#include <filesystem>
#include <sys/stat.h>
#include <unistd.h>

#include "core/error.h"

namespace prt {
namespace {

std::string errno_text(int e) { return std::strerror(e); }

/// "is a FIFO (named pipe)" for a stat mode that is not a regular file.
std::string kind_of(mode_t mode) {
  if (S_ISDIR(mode)) return "is a directory";
  if (S_ISFIFO(mode)) return "is a FIFO (named pipe)";
  if (S_ISCHR(mode)) return "is a character device";
  if (S_ISBLK(mode)) return "is a block device";
  if (S_ISSOCK(mode)) return "is a socket";
  return "is not a regular file";
}

/// Closes a descriptor on every path out.
struct Fd {
  int fd = -1;
  ~Fd() {
    if (fd >= 0) ::close(fd);
  }
};

/// path opened for reading, a regular file (the checks of file_io.h), its size in *size.
void open_regular(const std::string& path, Fd& f, uint64_t* size) {
  struct stat st;
  if (::stat(path.c_str(), &st) != 0)
    throw InputError(path, "", "cannot open: " + errno_text(errno));
  if (!S_ISREG(st.st_mode))
    throw InputError(path, "", kind_of(st.st_mode) + ", not a regular file");
  f.fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
  if (f.fd < 0) throw InputError(path, "", "cannot open: " + errno_text(errno));
  if (::fstat(f.fd, &st) != 0) throw InputError(path, "", "cannot stat: " + errno_text(errno));
  if (!S_ISREG(st.st_mode))
    throw InputError(path, "", kind_of(st.st_mode) + ", not a regular file");
  *size = static_cast<uint64_t>(st.st_size);
}

}  // namespace

uint64_t regular_file_size(const std::string& path) {
  Fd f;
  uint64_t size = 0;
  open_regular(path, f, &size);
  return size;
}

void read_file_at(const std::string& path, uint64_t offset, void* dst, size_t n) {
  Fd f;
  uint64_t size = 0;
  open_regular(path, f, &size);
  auto* out = static_cast<char*>(dst);
  size_t have = 0;
  while (have < n) {
    const ssize_t r = ::pread(f.fd, out + have, n - have, static_cast<off_t>(offset + have));
    if (r < 0) {
      if (errno == EINTR) continue;
      throw InputError(path, "", "read failed: " + errno_text(errno));
    }
    if (r == 0)
      throw InputError(path, "",
                       "truncated: " + std::to_string(offset + have) +
                           " bytes, expected at least " + std::to_string(offset + n));
    have += static_cast<size_t>(r);
  }
}

std::string read_file(const std::string& path) {
  Fd f;
  uint64_t size = 0;
  open_regular(path, f, &size);
  std::string out;
  out.resize(static_cast<size_t>(size));
  size_t have = 0;
  for (;;) {
    if (have == out.size()) out.resize(out.size() + 65536);  // the file grew (or /proc-like)
    const ssize_t n = ::read(f.fd, &out[have], out.size() - have);
    if (n < 0) {
      if (errno == EINTR) continue;
      throw InputError(path, "", "read failed: " + errno_text(errno));
    }
    if (n == 0) break;
    have += static_cast<size_t>(n);
  }
  out.resize(have);
  return out;
}

void make_directories(const std::string& path) {
  if (path.empty()) return;
  std::error_code ec;
  std::filesystem::create_directories(path, ec);
  if (ec) throw InputError(path, "", "cannot create directory: " + ec.message());
}

void check_output_path(const std::string& path) {
  struct stat st;
  if (::stat(path.c_str(), &st) == 0) {
    if (!S_ISREG(st.st_mode))
      throw InputError(path, "",
                       kind_of(st.st_mode) +
                           "; an output must be a regular file or a new path (refusing "
                           "to replace it)");
    return;
  }
  if (errno != ENOENT) throw InputError(path, "", "cannot write: " + errno_text(errno));
  struct stat lst;  // a dangling symlink: rename would replace the link, not create its target
  if (::lstat(path.c_str(), &lst) == 0 && S_ISLNK(lst.st_mode))
    throw InputError(path, "", "is a symlink to a missing file; remove it or name another path");
}

void write_file_atomic(const std::string& path, const std::string& bytes) {
  check_output_path(path);
  std::filesystem::path target(path);
  struct stat lst;
  if (::lstat(path.c_str(), &lst) == 0 && S_ISLNK(lst.st_mode)) {
    std::error_code ec;  // write through the link: replace the file it names
    target = std::filesystem::canonical(path, ec);
    if (ec) throw InputError(path, "", "cannot resolve symlink: " + ec.message());
  }
  if (target.has_parent_path()) make_directories(target.parent_path().string());
  static std::atomic<unsigned> counter{0};
  const std::string tmp =
      target.string() + ".tmp." + std::to_string(::getpid()) + "." + std::to_string(counter++);
  {
    Fd f;
    f.fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0666);
    if (f.fd < 0) throw InputError(path, "", "cannot write: " + errno_text(errno));
    size_t done = 0;
    while (done < bytes.size()) {
      const ssize_t n = ::write(f.fd, bytes.data() + done, bytes.size() - done);
      if (n < 0 && errno == EINTR) continue;
      if (n <= 0) {
        const int e = n < 0 ? errno : ENOSPC;
        ::unlink(tmp.c_str());
        throw InputError(path, "", "write failed: " + errno_text(e));
      }
      done += static_cast<size_t>(n);
    }
    const int fd = f.fd;
    f.fd = -1;
    if (::close(fd) != 0) {  // delayed allocation may report a full disk only here
      const int e = errno;
      ::unlink(tmp.c_str());
      throw InputError(path, "", "write failed: " + errno_text(e));
    }
  }
  if (::rename(tmp.c_str(), target.c_str()) != 0) {
    const int e = errno;
    ::unlink(tmp.c_str());
    throw InputError(path, "", "cannot replace file: " + errno_text(e));
  }
}

long long file_mtime_ns(const std::string& path) {
  struct stat st {};
  if (stat(path.c_str(), &st) != 0) return 0;
  return static_cast<long long>(st.st_mtim.tv_sec) * 1000000000LL + st.st_mtim.tv_nsec;
}

}  // namespace prt
