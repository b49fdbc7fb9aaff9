// A scratch directory of one's own for a test: ctest runs tests in parallel (-j), so two tests
// (or the plain and the ASan build of one test, run side by side) that share a fixed name in /tmp
// remove each other's files mid-run. The name carries the test suite, the test and the process id.
#pragma once

#include <filesystem>
#include <string>
#include <unistd.h>

#include <gtest/gtest.h>

namespace prt {

/// An empty directory under the system temp dir, named `<prefix>_<Suite>_<Test>_<pid>`;
/// anything left there by an earlier run of the same test is removed first.
inline std::filesystem::path fresh_test_dir(const std::string& prefix) {
  const ::testing::TestInfo* info = ::testing::UnitTest::GetInstance()->current_test_info();
  std::string name = prefix;
  if (info != nullptr) name += std::string("_") + info->test_suite_name() + "_" + info->name();
  name += "_" + std::to_string(::getpid());
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / name;
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

}  // namespace prt
