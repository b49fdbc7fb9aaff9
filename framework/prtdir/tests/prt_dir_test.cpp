// Tests of the precompute directory as one generation (prtdir/prt_dir.h): publish and open,
// all-or-nothing on failure, stale and foreign files, and every refusal a reader makes.
#include "prtdir/prt_dir.h"

#include <atomic>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <stdexcept>
#include <string>
#include <thread>
#include <unistd.h>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "core/error.h"
#include "core/npy.h"
#include "mesh/procedural_mesh.h"

namespace prt {
namespace {
namespace fs = std::filesystem;

class PrtDir : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    root_ = fs::temp_directory_path() /
            ("prtlab_prtdir_" + std::string(info->name()) + "_" + std::to_string(::getpid()));
    fs::remove_all(root_);
    fs::create_directories(root_);
    dir_ = (root_ / "out").string();
  }
  void TearDown() override { fs::remove_all(root_); }

  static GenerationFile array_file(const std::string& name, std::vector<double> values) {
    return {name, [values](const std::string& p) { write_npy(p, values.data(), {values.size()}); }};
  }
  std::string read(const std::string& name) const {
    std::ifstream f(dir_ + "/" + name, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(f), {});
  }
  fs::path root_;
  std::string dir_;
};

TEST(FileSha256, KnownDigest) {
  // SHA-256("abc") from FIPS 180-2, appendix B.1.
  const std::string p =
      (fs::temp_directory_path() / ("prtlab_sha_" + std::to_string(::getpid()))).string();
  std::ofstream(p) << "abc";
  EXPECT_EQ(file_sha256(p), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  fs::remove(p);
}

TEST_F(PrtDir, PublishesAndOpensAGeneration) {
  publish_generation(dir_, {array_file("light.npy", {1, 2, 3}), array_file("transfer_a.npy", {4})},
                     {{"order", 0}, {"scene_keys", SceneKeys{"m", "a", "e", ""}.to_json()}});
  const Generation g =
      open_generation(dir_, {"light.npy", "transfer_a.npy"}, SceneKeys{"m", "a", "e", ""});
  EXPECT_EQ(g.meta["order"], 0);
  EXPECT_EQ(g.meta["files"]["light.npy"]["shape"], nlohmann::json({3}));
  EXPECT_EQ(g.meta["files"]["light.npy"]["dtype"], "<f8");
  EXPECT_EQ(g.meta["files"]["light.npy"]["sha256"], file_sha256(dir_ + "/light.npy"));
  EXPECT_EQ(read_npy(g.path("light.npy")).to_f64(), (std::vector<double>{1, 2, 3}));
}

// A scene path that is not UTF-8 (a Latin-1 file name, "sc\xff.json") went into meta.json
// and nlohmann's dump threw type_error.316 after the whole precompute: exit 3, nothing written.
// Such bytes are written as U+FFFD; the generation publishes and opens.
TEST_F(PrtDir, MetaWithBytesThatAreNotUtf8Publishes) {
  publish_generation(dir_, {array_file("light.npy", {1})}, {{"scene", "sc\xff.json"}});
  const Generation g = open_generation(dir_, {"light.npy"});
  EXPECT_EQ(g.meta["scene"], "sc\xef\xbf\xbd.json");
}

// A DIR where no directory can be made (/proc here; a read-only filesystem, or no write
// permission, for a user) was found only at publish, after the whole precompute: now
// check_generation_dir, which precompute calls before any work, refuses it.
TEST_F(PrtDir, AnUnwritablePlaceIsRefusedBeforeAnyWork) {
  for (const std::string dir : {"/proc/prtlab_no_such/out", "/proc/out"}) {
    try {
      check_generation_dir(dir);
      ADD_FAILURE() << "accepted " << dir;
    } catch (const InputError& e) {
      EXPECT_EQ(e.file(), dir);
      EXPECT_NE(e.reason().find("cannot create a directory in /proc"), std::string::npos)
          << e.reason();
    }
  }
  EXPECT_NO_THROW(check_generation_dir(dir_ + "/deeper/still"));
  EXPECT_FALSE(fs::exists(dir_ + "/deeper"));  // the probe leaves nothing behind
  for (const auto& e : fs::directory_iterator(root_)) ADD_FAILURE() << "left: " << e.path();
}

TEST_F(PrtDir, AFailedPublishLeavesTheOldGenerationWhole) {
  publish_generation(dir_, {array_file("light.npy", {1}), array_file("transfer_a.npy", {2})}, {});
  const std::string light = read("light.npy"), meta = read("meta.json");
  // The second file of the new generation fails (a full disk, say): nothing of it shows.
  const GenerationFile failing{"transfer_a.npy", [](const std::string&) {
                                 throw InputError("transfer_a.npy", "",
                                                  "write failed (disk full?)");
                               }};
  EXPECT_THROW(publish_generation(dir_, {array_file("light.npy", {9}), failing}, {}), InputError);
  EXPECT_EQ(read("light.npy"), light);
  EXPECT_EQ(read("meta.json"), meta);
  EXPECT_NO_THROW(open_generation(dir_, {"light.npy", "transfer_a.npy"}));
  for (const auto& e : fs::directory_iterator(root_))
    EXPECT_EQ(e.path().filename(), "out") << "left behind: " << e.path();
}

TEST_F(PrtDir, OnlyTheNewGenerationsFilesAndForeignOnesRemain) {
  publish_generation(dir_,
                     {array_file("light.npy", {1}), array_file("transfer_shadowed.npy", {2}),
                      array_file("transfer_glossy_shadowed.npy", {3})},
                     {});
  std::ofstream(dir_ + "/render.png") << "an image of the user's";
  fs::create_directories(dir_ + "/frames");
  std::ofstream(dir_ + "/frames/0.png") << "frame";
  publish_generation(
      dir_, {array_file("light.npy", {1}), array_file("transfer_unshadowed.npy", {5})}, {});
  EXPECT_FALSE(fs::exists(dir_ + "/transfer_shadowed.npy"));
  EXPECT_FALSE(fs::exists(dir_ + "/transfer_glossy_shadowed.npy"));
  EXPECT_TRUE(fs::exists(dir_ + "/transfer_unshadowed.npy"));
  EXPECT_EQ(read("render.png"), "an image of the user's");
  EXPECT_TRUE(fs::exists(dir_ + "/frames/0.png"));
}

TEST_F(PrtDir, ReadersRefuseWhatIsNotTheGeneration) {
  auto refused = [&](const std::vector<std::string>& need, const SceneKeys& keys,
                     const std::string& field, const std::string& words) {
    try {
      open_generation(dir_, need, keys);
      ADD_FAILURE() << "accepted " << words;
    } catch (const InputError& e) {
      const std::string what = e.what();
      EXPECT_EQ(e.field(), field) << what;
      EXPECT_NE(what.find(words), std::string::npos) << what;
      EXPECT_NE(what.find("re-run prtlab precompute"), std::string::npos) << what;
    }
  };
  // No meta.json: arrays alone are not a generation.
  fs::create_directories(dir_);
  std::vector<double> v{1};
  write_npy(dir_ + "/light.npy", v.data(), {1});
  refused({"light.npy"}, {}, "", "missing");
  publish_generation(dir_, {array_file("light.npy", {1})},
                     {{"scene_keys", SceneKeys{"mesh-1", "albedo-1", "env-1", ""}.to_json()}});
  refused({"transfer_shadowed.npy"}, {}, "", "is not part of the last precompute");
  refused({"light.npy"}, SceneKeys{"mesh-2", "", "", ""}, "scene_keys/mesh", "another geometry");
  refused({"light.npy"}, SceneKeys{"", "albedo-2", "", ""}, "scene_keys/albedo", "another albedo");
  refused({"light.npy"}, SceneKeys{"", "", "env-2", ""}, "scene_keys/envmap",
          "another environment map");
  // An array changed after publishing (same size: caught by the hash).
  {
    std::vector<double> w{7};
    write_npy(dir_ + "/light.npy", w.data(), {1});
  }
  refused({"light.npy"}, {}, "sha256", "does not match meta.json");
  // An array removed after publishing.
  fs::remove(dir_ + "/light.npy");
  refused({"light.npy"}, {}, "", "missing");
}

// meta.json is not hashed: an edit of it (by hand, by another tool) must be refused by field
// like a bad array, not escape as a JSON type error (exit 3). Before: nlohmann's type_error.302
// for "format": 2 or "sha256": 5, type_error.306 for a file entry that is a number; "files":
// null made `info DIR` call an empty directory a valid generation; a listed "../x.npy" made
// `info DIR` hash a file outside DIR.
TEST_F(PrtDir, AnEditedMetaJsonIsRefusedByField) {
  const std::vector<GenerationFile> files{array_file("light.npy", {1, 2, 3})};
  auto edited = [&](const std::function<void(nlohmann::json&)>& edit, const std::string& field) {
    publish_generation(dir_, files, {{"scene_keys", SceneKeys{"m", "a", "e", ""}.to_json()}});
    nlohmann::json meta = nlohmann::json::parse(read("meta.json"));
    edit(meta);
    std::ofstream(dir_ + "/meta.json") << meta.dump();
    try {
      open_generation(dir_, {"light.npy"}, SceneKeys{"m", "a", "e", ""});
      ADD_FAILURE() << "accepted " << meta.dump();
    } catch (const InputError& e) {
      EXPECT_EQ(e.field(), field) << e.what();
      EXPECT_NE(std::string(e.what()).find("re-run prtlab precompute"), std::string::npos)
          << e.what();
    } catch (const std::exception& e) {
      ADD_FAILURE() << "not an InputError: " << e.what() << " for " << meta.dump();
    }
  };
  using J = nlohmann::json;
  edited([](J& m) { m["format"] = 2; }, "format");
  edited([](J& m) { m["files"] = nullptr; }, "files");
  edited([](J& m) { m["files"] = J::array(); }, "files");
  edited([](J& m) { m["files"]["light.npy"] = 5; }, "files/light.npy");
  edited([](J& m) { m["files"]["light.npy"]["sha256"] = 5; }, "files/light.npy/sha256");
  edited([](J& m) { m["files"]["light.npy"]["bytes"] = -1; }, "files/light.npy/bytes");
  edited([](J& m) { m["files"]["light.npy"]["bytes"] = "344"; }, "files/light.npy/bytes");
  edited([](J& m) { m["files"]["light.npy"]["shape"] = "x"; }, "files/light.npy/shape");
  edited([](J& m) { m["files"]["light.npy"]["shape"] = J::array({-4}); },
         "files/light.npy/shape/0");
  edited([](J& m) { m["files"]["../light.npy"] = m["files"]["light.npy"]; }, "files/../light.npy");
  edited([](J& m) { m["files"]["light.npy"]["dtype"] = 8; }, "files/light.npy/dtype");
  edited([](J& m) { m["scene_keys"] = 5; }, "scene_keys");
  edited([](J& m) { m["scene_keys"]["mesh"] = 5; }, "scene_keys/mesh");
  edited([](J& m) { m["stages"] = 5; }, "stages");
  edited(
      [](J& m) {
        m["stages"] = J::array({J{{"name", "lights"}, {"status", 5}}});
      },
      "stages/0/status");
  edited([](J& m) { m["stages"] = J::array({7}); }, "stages/0");
}

// DIR is replaced whole, so it must be a directory of its own. Before: "--out ." staged inside
// DIR and copied DIR into the staging directory within it ("cannot carry over: File exists");
// "--out .." and "--out /" hard-linked every entry of the parent (of /) into a staging
// directory, stopped only by the first entry that could not be linked.
TEST_F(PrtDir, TheRootAndTheWorkingDirectoryAreNoDir) {
  auto refused = [&](const std::string& dir, const std::string& words) {
    try {
      publish_generation(dir, {array_file("light.npy", {1})}, {});
      ADD_FAILURE() << "published into " << dir;
    } catch (const InputError& e) {
      EXPECT_EQ(e.file(), dir);
      EXPECT_NE(std::string(e.what()).find(words), std::string::npos) << e.what();
    }
  };
  const fs::path work = root_ / "work";
  fs::create_directories(work / "sub");
  std::ofstream(work / "notes.txt") << "the user's";
  const fs::path before = fs::current_path();
  fs::current_path(work / "sub");
  refused("/", "root directory");
  refused("..", "working directory or one above it");
  refused(".", "working directory or one above it");
  refused("./", "working directory or one above it");
  refused((work / "sub").string(), "working directory or one above it");
  refused(root_.string(), "working directory or one above it");
  EXPECT_THROW(check_generation_dir("../notes.txt"), InputError);  // a file
  // Nothing was staged or swapped: the tree is as it was.
  EXPECT_TRUE(fs::exists(work / "notes.txt"));
  size_t entries = 0;
  for (const auto& e : fs::directory_iterator(work)) entries += e.path().filename() != "" ? 1 : 0;
  EXPECT_EQ(entries, 2u);  // notes.txt, sub
  // A sibling of the working directory is fine, given relative to it.
  publish_generation("../prt", {array_file("light.npy", {1})}, {});
  EXPECT_TRUE(fs::exists(work / "prt" / "meta.json"));
  EXPECT_EQ(check_generation_dir("../prt"), (work / "prt").string());
  fs::current_path(before);
}

// A reader racing a writer: precompute publishing into DIR while render opens it. Every open
// must see one whole generation. Before: now and then "light.npy: sha256: does not match
// meta.json (changed since precompute wrote it): re-run prtlab precompute" — meta.json of one
// generation against the array of the next (1 of 40 renders racing 40 precomputes by hand).
TEST_F(PrtDir, AReaderRacingAWriterSeesOneGeneration) {
  publish_generation(dir_, {array_file("light.npy", {0})}, {});
  std::atomic<bool> stop{false};
  std::thread writer([&] {
    for (int i = 1; !stop; ++i)
      publish_generation(dir_, {array_file("light.npy", {double(i), double(i)})}, {});
  });
  int opened = 0, refused = 0;
  std::string first_refusal;
  const auto t0 = std::chrono::steady_clock::now();
  while (std::chrono::steady_clock::now() - t0 < std::chrono::milliseconds(1500)) {
    try {
      open_generation(dir_, {"light.npy"});
      ++opened;
    } catch (const InputError& e) {
      if (!refused++) first_refusal = e.what();
    }
  }
  stop = true;
  writer.join();
  EXPECT_GT(opened, 0);
  EXPECT_EQ(refused, 0) << first_refusal;
}

// Two arrays read after open_generation verified them: a publish in between (or between the
// two reads) mixes generations of the same shapes, which no later check can see. The writer's
// generation i holds i in both files; a reader must never see two different values.
TEST_F(PrtDir, ArraysReadWhileAWriterPublishesComeFromOneGeneration) {
  publish_generation(dir_, {array_file("a.npy", {0}), array_file("b.npy", {0})}, {});
  std::atomic<bool> stop{false};
  std::thread writer([&] {
    for (int i = 1; !stop; ++i)
      publish_generation(dir_, {array_file("a.npy", {double(i)}), array_file("b.npy", {double(i)})},
                         {});
  });
  auto read_both = [&](const Generation& g) {
    return std::pair{read_npy(g.path("a.npy")).to_f64()[0], read_npy(g.path("b.npy")).to_f64()[0]};
  };
  int reads = 0, mixed = 0, unprotected_mixed = 0, refused = 0;
  std::string refusal;
  const auto t0 = std::chrono::steady_clock::now();
  while (std::chrono::steady_clock::now() - t0 < std::chrono::milliseconds(1500)) {
    try {
      const auto [a, b] = read_one_generation(dir_, {"a.npy", "b.npy"}, {}, read_both);
      mixed += a != b;
      ++reads;
      const auto [ua, ub] = read_both(open_generation(dir_, {"a.npy", "b.npy"}));
      unprotected_mixed += ua != ub;  // what a reader without the recheck gets (not asserted)
    } catch (const InputError& e) {
      if (!refused++) refusal = e.what();
    }
  }
  stop = true;
  writer.join();
  EXPECT_GT(reads, 0);
  EXPECT_EQ(mixed, 0) << "of " << reads << " reads";
  EXPECT_EQ(refused, 0) << refusal;
  std::printf("%d reads, %d mixed; without the recheck %d mixed\n", reads, mixed,
              unprotected_mixed);
}

TEST(SceneKeysOf, MeshAndEnvmapKeysChangeWithTheirContent) {
  Mesh a = make_plane(1.0, 2), b = a;
  b.positions[0].x += 1e-3f;
  EXPECT_NE(mesh_key(a), mesh_key(b));
  EXPECT_EQ(mesh_key(a), mesh_key(make_plane(1.0, 2)));
  std::vector<float> rgb(8 * 4 * 3, 1.0f);
  const EnvMap e1 = EnvMap::latlong(8, 4, rgb, "x");
  rgb[5] = 2.0f;
  const EnvMap e2 = EnvMap::latlong(8, 4, rgb, "x");
  EXPECT_NE(envmap_key(e1), envmap_key(e2));
}

}  // namespace
}  // namespace prt
