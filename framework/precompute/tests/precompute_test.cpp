// Tests of the precompute driver with a fake lesson (a value built here, so the framework's
// tests depend neither on reference/ nor on a student's code): stage selection, the planner,
// the cache, --inputs-from through the replay lesson, NaN reporting, what the lesson is handed
// (visibility only above the horizon, hits only for interreflection), TODO notes kept with
// cached results, and DIR as one generation.
// Long on purpose: every case drives the same fake lesson and fixtures defined at the top.
#include "precompute/precompute.h"

#include <atomic>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <unistd.h>

#include <glm/geometric.hpp>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "core/error.h"
#include "core/npy.h"
#include "core/todo.h"
#include "mesh/procedural_mesh.h"
#include "precompute/memory_plan.h"
#include "precompute/plan.h"
#include "prtdir/prt_dir.h"
#include "sampling/sample_set.h"
#include "transfer/lesson_table.h"
#include "transfer/transfer_solver.h"

namespace prt {
namespace {

// ---- the fake lesson: simple, checkable outputs and call counters -----------------------------
std::atomic<int> g_light_calls{0}, g_unshadowed_calls{0}, g_shadowed_calls{0}, g_bounce_calls{0};
std::atomic<long> g_nan_vertex{-1};       // unshadowed writes NaN here (coefficient 2)
std::atomic<long> g_bad_visibility{0};    // shadowed: occluded flags set below the horizon
std::atomic<long> g_hits_in_shadowed{0};  // shadowed: vis.hits was not null

void fake_project(const EnvMap& env, int order, double* out) {
  ++g_light_calls;
  for (size_t i = 0; i < env.texel_count(); ++i) {
    EnvTexel t = env.texel(i);
    for (int c = 0; c < 3; ++c) out[c] += t.radiance[c] * t.solid_angle;  // ∫L: k = 0 only
  }
}
void fake_unshadowed(const TransferVertex& v, const SampleSet& s, double* out) {
  ++g_unshadowed_calls;
  for (int k = 0; k < s.coeffs; ++k) out[k] = v.albedo * (k + 1);
  if (static_cast<long>(v.index) == g_nan_vertex) out[2] = std::nan("");
}
void fake_shadowed(const TransferVertex& v, const SampleSet& s, const VertexVisibility& vis,
                   double* out) {
  ++g_shadowed_calls;
  if (vis.hits) ++g_hits_in_shadowed;
  size_t open = 0;
  for (size_t i = 0; i < s.count(); ++i) {
    const bool above = glm::dot(v.normal, s.dirs[i]) > 0;
    if (!above && vis.occluded[i]) ++g_bad_visibility;
    open += above && !vis.occluded[i];
  }
  out[0] = v.albedo * static_cast<double>(open);  // unblocked samples above the horizon
}
void fake_bounce(const TransferVertex& v, const SampleSet& s, const VertexVisibility& vis,
                 const TransferField& prev, double* out) {
  ++g_bounce_calls;
  std::vector<double> at_hit(static_cast<size_t>(prev.coeffs()));
  for (size_t i = 0; i < s.count(); ++i)
    if (vis.occluded[i] != 0) {  // 1e-3 of T⁰_0 at each hit point
      const SampleHit& hit = vis.hits[i];
      prev.interpolate(hit, at_hit.data());
      out[0] += 1e-3 * at_hit[0];
    }
}
void reset_counters() {
  g_light_calls = g_unshadowed_calls = g_shadowed_calls = g_bounce_calls = 0;
  g_bad_visibility = g_hits_in_shadowed = 0;
  g_nan_vertex = -1;
}

/// Part 7 for this file's maps only: the texels brighter than 1 (sun_env's sun on a sky of
/// 0.5, by construction) are the light, cut back to the sky's 0.5; none → a texel of the sky
/// reported as not compact, which the framework's peak test then stops at.
void fake_extract_light(const EnvMap& env, const LightSearch& s, float* residual, FoundLight* f) {
  glm::dvec3 sum_dir(0.0);
  for (size_t i = 0, n = env.texel_count(); i < n; ++i) {
    if (s.skip[i]) continue;
    const EnvTexel x = env.texel(i);
    if (x.radiance.x <= 1.0) continue;
    f->peak = i;
    f->power += (x.radiance - glm::dvec3(0.5)) * x.solid_angle;
    sum_dir += x.solid_angle * x.dir;
    for (int c = 0; c < 3; ++c) residual[3 * i + c] = 0.5f;
  }
  if (f->peak == FoundLight::kNoTexel) {
    f->peak = 0;
    return;
  }
  f->cone_radius = 0.2, f->angular_radius = 0.1;
  f->direction = glm::normalize(sum_dir);
}

Lesson fake_lesson() {
  Lesson l;
  l.name = "fake";
  l.extract_light = fake_extract_light;
  l.project_light = fake_project;
  l.transfer_unshadowed = fake_unshadowed;
  l.transfer_shadowed = fake_shadowed;
  l.transfer_bounce = fake_bounce;
  return l;
}

namespace fs = std::filesystem;

EnvMap constant_env(float r, float g, float b, int res = 8) {
  std::array<std::vector<float>, 6> faces;
  for (auto& f : faces) {
    f.resize(static_cast<size_t>(res) * res * 3);
    for (size_t i = 0; i < f.size(); i += 3) f[i] = r, f[i + 1] = g, f[i + 2] = b;
  }
  return EnvMap::cubemap(res, std::move(faces), "procedural:constant");
}

PrecomputeInputs sphere_on_plane_inputs() {
  PrecomputeInputs in;
  in.lesson = fake_lesson();
  in.mesh = make_sphere_on_plane(1.0, 6.0, 8, 16, 8);
  in.albedo.assign(in.mesh.vertex_count(), 0.5);
  in.env = constant_env(1, 1, 1);
  in.prt.order = 2;
  in.prt.samples = 64;
  in.prt.bounces = 2;
  in.prt.modes = {TransferMode::Unshadowed, TransferMode::Shadowed, TransferMode::Interreflected};
  return in;
}

class TempDir : public ::testing::Test {
 protected:
  void SetUp() override {
    reset_counters();
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() / ("prtlab_precompute_test_" + std::string(info->name()) +
                                        "_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  PrecomputeOptions options() const {
    PrecomputeOptions o;
    o.cache_dir = (dir_ / "cache").string();
    return o;
  }
  fs::path dir_;
};

std::string status(const PrecomputeResult& r, const std::string& stage) {
  const StageRecord* s = r.stage(stage);
  return s ? to_string(s->status) : "(absent)";
}

TEST_F(TempDir, UnshadowedOnlyBuildsNoEmbreeScene) {
  PrecomputeInputs in = sphere_on_plane_inputs();
  in.prt.modes = {TransferMode::Unshadowed};
  PrecomputeResult r = run_precompute(in, options());
  EXPECT_FALSE(r.built_visibility);
  EXPECT_EQ(r.rays_traced, 0u);
  EXPECT_EQ(status(r, "visibility"), "skipped");
  EXPECT_NE(r.stage("visibility")->reason.find("no requested mode"), std::string::npos);
  EXPECT_EQ(status(r, "transfer_shadowed"), "skipped");
  EXPECT_EQ(g_shadowed_calls, 0);
  EXPECT_EQ(g_unshadowed_calls, static_cast<int>(in.mesh.vertex_count()));
  ASSERT_EQ(r.transfers.size(), 1u);
  // Fake unshadowed: T_k = ρ(k + 1); float32 holds 0.5·k exactly.
  EXPECT_EQ(r.transfers[0].second[4], 0.5f * 5);
}

TEST_F(TempDir, RaysOnlyAboveTheHorizonAndHitsOnlyForInterreflection) {
  PrecomputeInputs in = sphere_on_plane_inputs();
  in.prt.modes = {TransferMode::Shadowed};
  PrecomputeResult r = run_precompute(in, options());
  EXPECT_TRUE(r.built_visibility);
  EXPECT_EQ(g_bad_visibility, 0);
  EXPECT_EQ(g_hits_in_shadowed, 0);
  EXPECT_EQ(g_bounce_calls, 0);
  // Count the samples above each vertex's horizon independently.
  const SampleSet s = make_sample_set(in.prt.order, in.prt.samples, in.prt.seed);
  uint64_t expected = 0;
  for (size_t v = 0; v < in.mesh.vertex_count(); ++v)
    for (const auto& d : s.dirs)
      expected += glm::dot(glm::normalize(glm::dvec3(in.mesh.normals[v])), d) > 0;
  EXPECT_EQ(r.rays_traced, expected);
  EXPECT_EQ(status(r, "transfer_interreflected"), "skipped");
}

TEST_F(TempDir, CacheRecomputesOnlyWhatChanged) {
  PrecomputeInputs in = sphere_on_plane_inputs();
  PrecomputeResult a = run_precompute(in, options());
  for (const char* s :
       {"light", "transfer_unshadowed", "transfer_shadowed", "transfer_interreflected"})
    EXPECT_EQ(status(a, s), "computed") << s;

  reset_counters();
  PrecomputeResult b = run_precompute(in, options());
  for (const char* s :
       {"light", "transfer_unshadowed", "transfer_shadowed", "transfer_interreflected"})
    EXPECT_EQ(status(b, s), "cached") << s;
  EXPECT_EQ(status(b, "visibility"), "skipped");
  EXPECT_FALSE(b.built_visibility);
  EXPECT_EQ(g_light_calls + g_unshadowed_calls + g_shadowed_calls + g_bounce_calls, 0);
  ASSERT_EQ(b.transfers.size(), 3u);
  for (size_t m = 0; m < 3; ++m) EXPECT_EQ(a.transfers[m].second, b.transfers[m].second);
  EXPECT_EQ(a.light, b.light);

  // A new envmap: only the light.
  in.env = constant_env(2, 1, 1);
  PrecomputeResult c = run_precompute(in, options());
  EXPECT_EQ(status(c, "light"), "computed");
  for (const char* s : {"transfer_unshadowed", "transfer_shadowed", "transfer_interreflected"})
    EXPECT_EQ(status(c, s), "cached") << s;
  EXPECT_NE(c.light, a.light);

  // A new albedo: transfer, not the light.
  in.albedo[0] = 0.25;
  PrecomputeResult d = run_precompute(in, options());
  EXPECT_EQ(status(d, "light"), "cached");
  EXPECT_EQ(status(d, "transfer_shadowed"), "computed");

  // More bounces: only interreflected.
  in.prt.bounces = 3;
  PrecomputeResult e = run_precompute(in, options());
  EXPECT_EQ(status(e, "transfer_unshadowed"), "cached");
  EXPECT_EQ(status(e, "transfer_interreflected"), "computed");
  EXPECT_EQ(status(e, "bounce_3"), "computed");

  // --force recomputes; --no-cache neither reads nor writes.
  PrecomputeOptions force = options();
  force.force = true;
  EXPECT_EQ(status(run_precompute(in, force), "light"), "computed");
  PrecomputeOptions none = options();
  none.use_cache = false;
  none.cache_dir = (dir_ / "nocache").string();
  EXPECT_EQ(status(run_precompute(in, none), "transfer_unshadowed"), "computed");
  EXPECT_FALSE(fs::exists(dir_ / "nocache"));
}

TEST_F(TempDir, NanNamesStageVertexCoefficient) {
  PrecomputeInputs in = sphere_on_plane_inputs();
  in.prt.modes = {TransferMode::Unshadowed};
  g_nan_vertex = 7;
  PrecomputeOptions o = options();
  o.use_cache = false;
  try {
    run_precompute(in, o);
    FAIL();
  } catch (const NumericError& e) {
    EXPECT_STREQ(e.what(), "transfer_unshadowed: vertex 7, coefficient 2 is NaN");
  }
}

TEST_F(TempDir, InputsFromReadsTheLightAndBounceZero) {
  PrecomputeInputs in = sphere_on_plane_inputs();
  const size_t nv = in.mesh.vertex_count();
  const fs::path ref = dir_ / "ref";
  fs::create_directories(ref);
  std::vector<double> light(27, 0.0);
  light[0] = 42;
  write_npy((ref / "light.npy").string(), light.data(), {9, 3});
  std::vector<float> t0(nv * 9, 0.0f);
  for (size_t v = 0; v < nv; ++v) t0[v * 9] = 1.0f;  // T⁰_0 = 1 everywhere
  write_npy((ref / "transfer_shadowed.npy").string(), t0.data(), {nv, 9});

  in.prt.modes = {TransferMode::Interreflected};
  in.prt.bounces = 1;
  PrecomputeOptions o = options();
  o.inputs_from = ref.string();
  PrecomputeResult r = run_precompute(in, o);
  EXPECT_EQ(status(r, "light"), "input");
  EXPECT_EQ(status(r, "transfer_shadowed"), "input");
  EXPECT_EQ(r.light[0], 42);
  EXPECT_EQ(g_light_calls, 0);
  EXPECT_EQ(g_shadowed_calls, 0);  // bounce 0 is the input: the lesson's shadowed is not run
  EXPECT_GT(g_bounce_calls, 0);
  ASSERT_EQ(r.transfers.size(), 1u);
  // Fake bounce: 1e-3 per occluded sample with T⁰_0 = 1; interreflected = 1 + that.
  bool some_occluded = false;
  for (size_t v = 0; v < nv; ++v) {
    const float x = r.transfers[0].second[v * 9];
    EXPECT_GE(x, 1.0f);
    some_occluded = some_occluded || x > 1.0f;
  }
  EXPECT_TRUE(some_occluded);

  // A bounce-0 file of the wrong shape is bad input naming the file.
  write_npy((ref / "transfer_shadowed.npy").string(), t0.data(), {nv - 1, 9});
  EXPECT_THROW(run_precompute(in, o), InputError);
}

TEST_F(TempDir, WritesArraysAndMeta) {
  PrecomputeInputs in = sphere_on_plane_inputs();
  PrecomputeResult r = run_precompute(in, options());
  const std::string out = (dir_ / "out").string();
  write_precompute(out, r, "scene.json");
  EXPECT_EQ(read_npy_checked(out + "/light.npy", {9, 3}).type, NpyType::F64);
  for (const char* m : {"unshadowed", "shadowed", "interreflected"}) {
    NpyArray a = read_npy_checked(out + "/transfer_" + m + ".npy",
                                  {static_cast<long>(in.mesh.vertex_count()), 9});
    EXPECT_EQ(a.type, NpyType::F32) << m;
  }
  std::ifstream f(out + "/meta.json");
  nlohmann::json j = nlohmann::json::parse(f);
  EXPECT_EQ(j["order"], 2);
  EXPECT_EQ(j["coeffs"], 9);
  EXPECT_EQ(j["lesson"], "fake");
  EXPECT_EQ(j["vertices"], in.mesh.vertex_count());
  EXPECT_EQ(j["modes"], nlohmann::json({"unshadowed", "shadowed", "interreflected"}));
  EXPECT_EQ(j["samples"], 64);
  EXPECT_EQ(j["bounces"], 2);
  EXPECT_TRUE(j["keys"].contains("light") && j["keys"].contains("executable"));
  std::vector<std::string> names;
  for (const auto& s : j["stages"]) names.push_back(s["name"]);
  EXPECT_EQ(names,
            (std::vector<std::string>{"light", "lights", "samples", "visibility",
                                      "transfer_unshadowed", "transfer_shadowed", "bounce_1",
                                      "bounce_2", "transfer_interreflected", "transfer_glossy"}));
  // One generation: meta.json lists every array with its SHA-256 (checked independently by
  // open_generation reading the files back) and the keys of what it was computed from.
  EXPECT_EQ(j["format"], kPrtDirFormat);
  EXPECT_EQ(j["files"].size(), 4u);
  const SceneKeys keys = scene_keys(in.mesh, in.albedo, in.env);
  EXPECT_NO_THROW(open_generation(out, {"light.npy", "transfer_shadowed.npy"}, keys));
  EXPECT_EQ(j["files"]["light.npy"]["sha256"], file_sha256(out + "/light.npy"));
}

TEST_F(TempDir, PlanSaysWhatTheRunWillDoWithoutCallingTheLesson) {
  PrecomputeInputs in = sphere_on_plane_inputs();
  const Plan cold = plan_precompute(in, options());
  EXPECT_EQ(g_light_calls + g_unshadowed_calls + g_shadowed_calls + g_bounce_calls, 0);
  EXPECT_EQ(cold.compute.size(), 3u);
  EXPECT_TRUE(cold.trace);
  EXPECT_EQ(to_string(cold.stage("transfer_interreflected")->status), std::string("computed"));
  run_precompute(in, options());
  const Plan warm = plan_precompute(in, options());
  EXPECT_EQ(warm.cached.size(), 3u);
  EXPECT_FALSE(warm.trace);
  EXPECT_FALSE(warm.need_samples());
  for (const char* st :
       {"light", "transfer_unshadowed", "transfer_shadowed", "transfer_interreflected"})
    EXPECT_EQ(to_string(warm.stage(st)->status), std::string("cached")) << st;
  EXPECT_EQ(to_string(warm.stage("visibility")->status), std::string("skipped"));
  EXPECT_EQ(warm.stage("transfer_glossy")->reason, "no glossy materials in the scene");
}

TEST_F(TempDir, CachedShadowedServesAsBounceZeroOfANewInterreflection) {
  PrecomputeInputs in = sphere_on_plane_inputs();
  in.prt.modes = {TransferMode::Shadowed, TransferMode::Interreflected};
  in.prt.bounces = 1;
  PrecomputeResult a = run_precompute(in, options());
  in.prt.bounces = 2;  // interreflected misses the cache, shadowed does not
  reset_counters();
  PrecomputeResult b = run_precompute(in, options());
  EXPECT_EQ(status(b, "transfer_shadowed"), "cached");
  EXPECT_EQ(status(b, "transfer_interreflected"), "computed");
  EXPECT_EQ(g_shadowed_calls, 0);  // the rays are traced again, the lesson's shadowed is not run
  EXPECT_GT(g_bounce_calls, 0);
  EXPECT_GT(b.rays_traced, 0u);
  // The same numbers as a run that computes everything.
  PrecomputeOptions none = options();
  none.use_cache = false;
  PrecomputeResult c = run_precompute(in, none);
  ASSERT_EQ(b.transfers.size(), 2u);
  EXPECT_EQ(b.transfers[1].second, c.transfers[1].second);
}

// A lesson with a TODO in its unshadowed part: the stage says so, and so does a later run that
// serves the stub's zeros from the cache (the warning is repeated once, marked as cached).
void todo_unshadowed(const TransferVertex&, const SampleSet&, double*) {
  PRT_TODO("transfer_unshadowed", "docs/handout.md#part-2");
}

TEST_F(TempDir, ATodoIsRememberedWithItsCachedResult) {
  PrecomputeInputs in = sphere_on_plane_inputs();
  in.prt.modes = {TransferMode::Unshadowed};
  in.lesson.transfer_unshadowed = todo_unshadowed;
  const size_t before = todo_messages().size();
  PrecomputeResult a = run_precompute(in, options());
  ASSERT_EQ(todo_messages().size(), before + 1);
  EXPECT_TRUE(a.stage("transfer_unshadowed")->todo);
  EXPECT_NE(a.stage("transfer_unshadowed")->reason.find("TODO"), std::string::npos);
  PrecomputeResult b = run_precompute(in, options());
  EXPECT_EQ(status(b, "transfer_unshadowed"), "cached");
  EXPECT_TRUE(b.stage("transfer_unshadowed")->todo);
  EXPECT_NE(b.stage("transfer_unshadowed")->reason.find("TODO"), std::string::npos);
  EXPECT_NE(b.meta("s.json")["stages"][4].value("todo", false), false);
  EXPECT_EQ(b.meta("s.json")["stages"][4]["name"], "transfer_unshadowed");
  // A lesson that implements the part: no note, no TODO (the key changes with the lesson).
  in.lesson.identity = "implemented";
  in.lesson.transfer_unshadowed = fake_unshadowed;
  PrecomputeResult c = run_precompute(in, options());
  EXPECT_FALSE(c.stage("transfer_unshadowed")->todo);
}

TEST_F(TempDir, ANewGenerationReplacesTheOldOneWhole) {
  PrecomputeInputs in = sphere_on_plane_inputs();
  const std::string out = (dir_ / "out").string();
  write_precompute(out, run_precompute(in, options()), "scene.json");
  std::ofstream(out + "/notes.txt") << "mine";  // a user's file in DIR is kept
  in.prt.modes = {TransferMode::Unshadowed};    // fewer modes than the last run
  write_precompute(out, run_precompute(in, options()), "scene.json");
  EXPECT_TRUE(fs::exists(out + "/transfer_unshadowed.npy"));
  EXPECT_FALSE(fs::exists(out + "/transfer_shadowed.npy"));  // no stale array left to render
  EXPECT_FALSE(fs::exists(out + "/transfer_interreflected.npy"));
  EXPECT_TRUE(fs::exists(out + "/notes.txt"));
  const Generation g = open_generation(out, {"light.npy", "transfer_unshadowed.npy"});
  EXPECT_FALSE(g.lists("transfer_shadowed.npy"));
  EXPECT_THROW(open_generation(out, {"transfer_shadowed.npy"}), InputError);
  for (const auto& e : fs::directory_iterator(dir_))  // no staging directory left behind
    EXPECT_EQ(e.path().filename().string().find(".out.new"), std::string::npos) << e.path();
}

// ---- the hybrid's lights (docs/hybrid.md) ------------------------------------------------------

/// constant_env with a 2x2-texel sun of radiance s on face +Y's centre (res 16): one compact light.
EnvMap sun_env(float s) {
  constexpr int res = 16;
  std::array<std::vector<float>, 6> faces;
  for (auto& f : faces) f.assign(static_cast<size_t>(res) * res * 3, 0.5f);
  for (int y = res / 2 - 1; y <= res / 2; ++y)
    for (int x = res / 2 - 1; x <= res / 2; ++x)
      for (int c = 0; c < 3; ++c) faces[2][(static_cast<size_t>(y) * res + x) * 3 + c] = s;
  return EnvMap::cubemap(res, std::move(faces), "test:sun");
}

TEST_F(TempDir, LightsAreExtractedAndTheResidualProjectedByTheLesson) {
  PrecomputeInputs in = sphere_on_plane_inputs();
  in.prt.modes = {TransferMode::Unshadowed};
  in.env = sun_env(5000);
  const PrecomputeResult r = run_precompute(in, options());
  EXPECT_EQ(status(r, "lights"), "computed");
  ASSERT_EQ(r.lights.size(), 1u) << r.lights_note;
  EXPECT_GT(r.lights[0].direction.y, 0.999);  // the +Y face's centre
  EXPECT_EQ(g_light_calls, 2);                // the map and the residual, by the same part
  // The fake part's L_0 is ∫L per channel: the full light = the residual + the light's power.
  for (int c = 0; c < 3; ++c)
    EXPECT_NEAR(r.light[c], r.light_residual[c] + r.lights[0].power[c], 1e-9 * r.light[c]);
  const std::string out = (dir_ / "prt").string();
  write_precompute(out, r, "s.json");
  const Generation g = open_generation(out, {"lights.npy", "light_residual.npy"});
  EXPECT_EQ(g.meta["files"]["lights.npy"]["shape"], nlohmann::json({1, 7}));
  EXPECT_EQ(g.meta["lights"]["count"], 1);
  const auto back = lights_from_array(read_npy(g.path("lights.npy")).to_f64(), "lights.npy");
  ASSERT_EQ(back.size(), 1u);
  EXPECT_EQ(back[0].power, r.lights[0].power);
  EXPECT_NEAR(back[0].solid_angle, r.lights[0].solid_angle, 1e-15);
}

TEST_F(TempDir, NoLightsExtractedComputesAndStoresNothingNew) {
  PrecomputeInputs in = sphere_on_plane_inputs();
  in.prt.modes = {TransferMode::Unshadowed};
  const PrecomputeResult r = run_precompute(in, options());  // a constant map: overcast
  EXPECT_EQ(status(r, "lights"), "skipped");
  EXPECT_EQ(r.stage("lights")->reason.rfind("no lights extracted", 0), 0u)
      << r.stage("lights")->reason;
  EXPECT_EQ(g_light_calls, 1);
  const std::string out = (dir_ / "prt").string();
  write_precompute(out, r, "s.json");
  EXPECT_FALSE(fs::exists(out + "/lights.npy") || fs::exists(out + "/light_residual.npy"));
  const Generation g = open_generation(out, {});
  EXPECT_FALSE(g.meta.contains("lights"));
  // Asked for none, or grading with --inputs-from: not even looked for.
  in.env = sun_env(5000);
  in.prt.lights = 0;
  EXPECT_EQ(run_precompute(in, options()).stage("lights")->reason,
            "no lights asked for (prt.lights = 0): plain PRT");
  PrecomputeOptions o = options();
  o.lights = 1;
  EXPECT_EQ(run_precompute(in, o).lights.size(), 1u);  // the option overrides the scene
  // A later generation without lights drops the old lights files.
  write_precompute(out, run_precompute(in, o), "s.json");
  EXPECT_TRUE(fs::exists(out + "/lights.npy"));
  write_precompute(out, r, "s.json");
  EXPECT_FALSE(fs::exists(out + "/lights.npy"));
}

TEST(LightsArray, RejectsBadRows) {
  EXPECT_THROW(lights_from_array(std::vector<double>(6, 0.0), "l.npy"), InputError);
  EXPECT_THROW(lights_from_array({0, 0, 2, 1e-4, 1, 1, 1}, "l.npy"), InputError);  // not unit
  EXPECT_THROW(lights_from_array({0, 1, 0, -1, 1, 1, 1}, "l.npy"), InputError);    // solid angle
  EXPECT_THROW(lights_from_array(std::vector<double>(35, 0.0), "l.npy"), InputError);  // k = 5
  EXPECT_EQ(lights_from_array({0, 1, 0, 1e-4, 1, 2, 3}, "l.npy")[0].power, glm::dvec3(1, 2, 3));
}

// ---- chunked hit records (memory_plan.h, hit_store.h) -----------------------------------------
// A bounce that depends on every field of every hit record and on its sample: a record given
// to the wrong vertex or sample, or a barycentric rounded on its way through the scratch file,
// changes the output.
void record_bounce(const TransferVertex& v, const SampleSet& s, const VertexVisibility& vis,
                   const TransferField& prev, double* out) {
  std::vector<double> at_hit(static_cast<size_t>(prev.coeffs()));
  for (size_t i = 0; i < s.count(); ++i) {
    if (vis.occluded[i] == 0) continue;
    const SampleHit& hit = vis.hits[i];
    prev.interpolate(hit, at_hit.data());
    const double w = static_cast<double>(i + 1);
    out[0] += 1e-3 * at_hit[0];
    out[1] += w * hit.u;
    out[2] += w * hit.v;
    out[3] += w * hit.triangle + static_cast<double>(v.index);
  }
}

std::vector<uint8_t> bytes_of(const std::vector<float>& a) {
  const auto* p = reinterpret_cast<const uint8_t*>(a.data());
  return {p, p + a.size() * sizeof(float)};
}

TEST_F(TempDir, ChunkedHitRecordsGiveTheSameBits) {
  PrecomputeInputs in = sphere_on_plane_inputs();
  in.lesson.transfer_bounce = record_bounce;
  in.prt.samples = 256;
  in.prt.modes = {TransferMode::Shadowed, TransferMode::Interreflected};
  PrecomputeOptions one = options();
  one.use_cache = false;
  one.memory_budget = uint64_t(1) << 40;  // everything in one chunk, in memory
  const Plan plan_one = plan_precompute(in, one);
  ASSERT_EQ(plan_one.memory.chunks, 1u);
  const PrecomputeResult a = run_precompute(in, one);
  EXPECT_NE(a.stage("transfer_shadowed")->reason.find("in 1 chunk, in memory"), std::string::npos)
      << a.stage("transfer_shadowed")->reason;

  // A budget that holds the fixed arrays and 48 vertices' records: chunks of 48, the last short.
  PrecomputeOptions many = one;
  many.scratch_dir = (dir_ / "scratch").string();
  many.memory_budget = plan_one.memory.fixed_bytes + 50 * plan_one.memory.record_bytes_per_vertex;
  const Plan plan_many = plan_precompute(in, many);
  ASSERT_EQ(plan_many.memory.chunk_vertices, 48u);
  const size_t nv = in.mesh.vertex_count();
  ASSERT_EQ(plan_many.memory.chunks, (nv + 47) / 48);
  ASSERT_GE(plan_many.memory.chunks, 3u) << nv << " vertices";
  ASSERT_NE(nv % 48, 0u) << "the last chunk should be a short one";
  EXPECT_NE(plan_many.memory.line.find("spilled"), std::string::npos) << plan_many.memory.line;
  const PrecomputeResult b = run_precompute(in, many);
  EXPECT_NE(b.stage("transfer_shadowed")->reason.find("chunks, spilled"), std::string::npos)
      << b.stage("transfer_shadowed")->reason;
  ASSERT_EQ(a.transfers.size(), 2u);
  ASSERT_EQ(b.transfers.size(), 2u);
  for (size_t m = 0; m < 2; ++m) {
    EXPECT_EQ(a.transfers[m].first, b.transfers[m].first);
    EXPECT_TRUE(bytes_of(a.transfers[m].second) == bytes_of(b.transfers[m].second))
        << to_string(a.transfers[m].first) << " differs between 1 and " << plan_many.memory.chunks
        << " chunks";
  }
  EXPECT_EQ(a.rays_traced, b.rays_traced);
  // The interreflected result saw hits at all (else the comparison above proves little).
  const auto& ir = a.transfers[1].second;
  EXPECT_NE(ir[3], a.transfers[0].second[3]);
  // The spill file had no name: nothing is left in (or was ever listed in) the scratch dir.
  ASSERT_TRUE(fs::exists(many.scratch_dir));
  EXPECT_TRUE(fs::is_empty(many.scratch_dir));
}

TEST_F(TempDir, AMemoryBudgetTooSmallIsRefusedBeforeAnyWork) {
  PrecomputeInputs in = sphere_on_plane_inputs();
  PrecomputeOptions o = options();
  o.memory_budget = 1000;
  try {
    run_precompute(in, o);
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("--memory-budget"), std::string::npos) << what;
    EXPECT_NE(what.find("needs at least"), std::string::npos) << what;
  }
  EXPECT_EQ(g_light_calls + g_unshadowed_calls + g_shadowed_calls + g_bounce_calls, 0);
  // Without interreflection no records are kept: the same budget is not about them.
  in.prt.modes = {TransferMode::Unshadowed};
  EXPECT_NE(plan_precompute(in, o).memory.line.find("no hit records"), std::string::npos);
}

TEST(MemorySize, ParsesUnitsAndRefusesNonsense) {
  uint64_t b = 0;
  EXPECT_TRUE(parse_memory_size("4G", &b));
  EXPECT_EQ(b, 4ull << 30);
  EXPECT_TRUE(parse_memory_size("512MiB", &b));
  EXPECT_EQ(b, 512ull << 20);
  EXPECT_TRUE(parse_memory_size("1.5gb", &b));
  EXPECT_EQ(b, 3ull << 29);
  EXPECT_TRUE(parse_memory_size("123456", &b));
  EXPECT_EQ(b, 123456u);
  for (const char* bad : {"", "G", "-1G", "4X", "0", "1..2G", "4 G"})
    EXPECT_FALSE(parse_memory_size(bad, &b)) << bad;
}

}  // namespace
}  // namespace prt
