// Tests of the lecture demos' choices that need no rendering (apps/demos/lecture_demos.h).
#include "apps/demos/lecture_demos.h"

#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "core/tests/test_dir.h"

namespace prt {
namespace {

namespace fs = std::filesystem;

fs::path fresh_dir(const char* name) { return fresh_test_dir(std::string("prtlab_demos_") + name); }

void touch(const fs::path& p) { std::ofstream(p) << "x"; }

// Regression: the choice inserted courtyard.exr at the front of the list it was walking. With
// four files the vector is full, the insert reallocates, and the loop reads freed memory
// (AddressSanitizer: heap-use-after-free; _GLIBCXX_DEBUG: "attempt to increment a singular
// iterator"), which `make envmaps` made the usual case. Seen failing under both before the fix.
TEST(DemoEnvmap, CourtyardIsChosenAmongOthersWithoutTouchingTheListBeingWalked) {
  const fs::path d = fresh_dir("courtyard");
  for (const char* n : {"city.exr", "courtyard.exr", "forest.exr", "sunset.exr", "notes.txt"})
    touch(d / n);
  EXPECT_EQ(demo_envmap_file(d.string()), (d / "courtyard.exr").string());
}

TEST(DemoEnvmap, WithoutCourtyardTheFirstExrByName) {
  const fs::path d = fresh_dir("first");
  for (const char* n : {"sunset.exr", "city.exr", "readme.md"}) touch(d / n);
  EXPECT_EQ(demo_envmap_file(d.string()), (d / "city.exr").string());
}

TEST(DemoEnvmap, NoExrOrNoDirectoryMeansTheProceduralSky) {
  const fs::path d = fresh_dir("none");
  touch(d / "readme.md");
  EXPECT_EQ(demo_envmap_file(d.string()), "");
  EXPECT_EQ(demo_envmap_file((d / "missing").string()), "");
}

}  // namespace
}  // namespace prt
