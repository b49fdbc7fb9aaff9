// Regular files only, in and out (core/file_io.h). Issue 12 reproducers: a FIFO given as an
// input blocked forever, a symlink to /dev/zero was read until bad_alloc, and `--out` onto a
// device replaced the device node with a regular file.
#include "core/file_io.h"

#include <chrono>
#include <fstream>
#include <future>
#include <string>
#include <sys/stat.h>
#include <sys/sysmacros.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include "core/error.h"

namespace prt {
namespace {

std::string dir_for(const std::string& name) {
  const std::string d =
      ::testing::TempDir() + "/file_io_" + name + "_" + std::to_string(::getpid());
  make_directories(d);
  return d;
}

/// The InputError's reason, or "(no error)"; fails the test if it takes more than 10 s (a read
/// that blocks on a FIFO would hang here forever without the async guard).
std::string reason_of(std::function<void()> f) {
  auto fut = std::async(std::launch::async, [f] {
    try {
      f();
    } catch (const InputError& e) {
      return e.reason();
    }
    return std::string("(no error)");
  });
  if (fut.wait_for(std::chrono::seconds(10)) != std::future_status::ready) {
    ADD_FAILURE() << "blocked for 10 s";
    std::_Exit(1);  // the blocked thread cannot be joined
  }
  return fut.get();
}

TEST(FileIo, FifoInputIsRefusedWithoutBlocking) {
  const std::string d = dir_for("fifo");
  const std::string fifo = d + "/light.npy";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  EXPECT_EQ(reason_of([&] { read_file(fifo); }), "is a FIFO (named pipe), not a regular file");
}

TEST(FileIo, SymlinkToDevZeroIsRefusedBeforeReading) {
  const std::string d = dir_for("zero");
  const std::string link = d + "/scene.json";
  ASSERT_EQ(::symlink("/dev/zero", link.c_str()), 0);
  EXPECT_EQ(reason_of([&] { read_file(link); }), "is a character device, not a regular file");
}

TEST(FileIo, DirectoryInputIsRefused) {
  const std::string d = dir_for("dir");
  EXPECT_EQ(reason_of([&] { read_file(d); }), "is a directory, not a regular file");
}

TEST(FileIo, RegularFileAndSymlinkToOneAreRead) {
  const std::string d = dir_for("reg");
  std::ofstream(d + "/a.txt") << "hello";
  ASSERT_EQ(::symlink((d + "/a.txt").c_str(), (d + "/b.txt").c_str()), 0);
  EXPECT_EQ(read_file(d + "/a.txt"), "hello");
  EXPECT_EQ(read_file(d + "/b.txt"), "hello");
  EXPECT_EQ(read_file("/proc/self/exe").substr(1, 3), "ELF");  // a symlink the cache hashes
}

TEST(FileIo, OutputOntoADeviceNodeIsRefusedAndTheNodeStays) {
  const std::string d = dir_for("dev");
  const std::string node = d + "/null";
  // A private copy of /dev/null's node (char 1:3), so that a regression replaces only it.
  if (::mknod(node.c_str(), S_IFCHR | 0666, makedev(1, 3)) != 0)
    GTEST_SKIP() << "mknod needs root (CAP_MKNOD); the FIFO test below covers the rule";
  EXPECT_EQ(reason_of([&] { write_file_atomic(node, "x"); }).rfind("is a character device", 0), 0u);
  struct stat st;
  ASSERT_EQ(::lstat(node.c_str(), &st), 0);
  EXPECT_TRUE(S_ISCHR(st.st_mode)) << "the device node was replaced";
}

TEST(FileIo, OutputOntoFifoOrDirectoryIsRefusedAndLeftAlone) {
  const std::string d = dir_for("outs");
  const std::string fifo = d + "/out.npy", sub = d + "/sub";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  make_directories(sub);
  EXPECT_EQ(reason_of([&] { write_file_atomic(fifo, "x"); }).rfind("is a FIFO", 0), 0u);
  EXPECT_EQ(reason_of([&] { write_file_atomic(sub, "x"); }).rfind("is a directory", 0), 0u);
  struct stat st;
  ASSERT_EQ(::lstat(fifo.c_str(), &st), 0);
  EXPECT_TRUE(S_ISFIFO(st.st_mode));
  ASSERT_EQ(::lstat(sub.c_str(), &st), 0);
  EXPECT_TRUE(S_ISDIR(st.st_mode));
  // and nothing was left behind: no "<path>.tmp.*" files
  EXPECT_EQ(reason_of([&] {
              read_file(d + "/out.npy.tmp." + std::to_string(::getpid()) + ".0");
            }).rfind("cannot open", 0),
            0u);
}

TEST(FileIo, WritesThroughASymlinkToARegularFile) {
  const std::string d = dir_for("wlink");
  std::ofstream(d + "/real.npy") << "old";
  ASSERT_EQ(::symlink("real.npy", (d + "/link.npy").c_str()), 0);
  write_file_atomic(d + "/link.npy", "new");
  struct stat st;
  ASSERT_EQ(::lstat((d + "/link.npy").c_str(), &st), 0);
  EXPECT_TRUE(S_ISLNK(st.st_mode)) << "the link itself was replaced";
  EXPECT_EQ(read_file(d + "/real.npy"), "new");
}

TEST(FileIo, NewPathAndReplacement) {
  const std::string d = dir_for("new");
  write_file_atomic(d + "/deeper/x.bin", std::string("a\0b", 3));
  EXPECT_EQ(read_file(d + "/deeper/x.bin"), std::string("a\0b", 3));
  write_file_atomic(d + "/deeper/x.bin", "second");
  EXPECT_EQ(read_file(d + "/deeper/x.bin"), "second");
}

}  // namespace
}  // namespace prt
