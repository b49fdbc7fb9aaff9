// Stiff and extreme cases of the transfer pipeline: interreflection with albedo close to 1 in a
// closed box (geometric convergence, bounce count), albedo ≥ 1 rejected, degenerate and extreme
// geometry, SH order 0, and NaN/Inf never leaving a stage (each error names where).
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include <glm/geometric.hpp>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "analysis/error_metrics.h"
#include "core/error.h"
#include "envmap/exr_io.h"
#include "envmap/procedural_envmap.h"
#include "mesh/procedural_mesh.h"
#include "precompute/precompute.h"
#include "sampling/sample_set.h"
#include "scene/scene.h"
#include "transfer/lesson_table.h"
#include "transfer/light.h"
#include "transfer/transfer_solver.h"
#include "visibility/visibility.h"

namespace prt {
namespace {

/// The reference lesson (this test binary links it).
const Lesson& test_lesson() {
  static const Lesson l = parts_lesson();
  return l;
}

/// The reference lesson whose shadowed transfer of vertex v is NaN: checks that the framework's
/// stage checks name the stage, vertex and coefficient.
Lesson nan_lesson(size_t nan_vertex) {
  Lesson l = test_lesson();
  l.transfer_shadowed = [base = l.transfer_shadowed, nan_vertex](
                            const TransferVertex& v, const SampleSet& s,
                            const VertexVisibility& vis, double* out) {
    base(v, s, vis, out);
    if (v.index == nan_vertex) out[0] = std::nan("");
  };
  return l;
}

double norm(const std::vector<double>& v) {
  double s = 0;
  for (double x : v) s += x * x;
  return std::sqrt(s);
}

TEST(Interreflection, AlbedoNearOneConvergesGeometrically) {
  // Inside a closed box every ray hits a wall, so the light a bounce passes on is ρ times what
  // it received (form factors sum to 1): |T^b| ≈ ρ^b |T^0| for a uniform T^0. We seed T^0 with
  // the unshadowed transfer (walls that glow) — the shadowed one is ~0 in a closed room — and
  // iterate until the increment |T^b| / |Σ_{0..b}| drops below tol. For the geometric series the
  // increment is ρ^b (1−ρ)/(1−ρ^{b+1}) ≈ ρ^b (1−ρ), so the count is b ≈ ln(tol/(1−ρ)) / ln ρ
  // (76 for ρ = 0.95, tol = 1e-3) — and the part still missing is ρ^{b+1} ≈ tol/(1−ρ) = 2%
  // of the total: near ρ = 1 the increment criterion understates the error by 1/(1−ρ).
  // MC error of the weight Σcos·4π/N is ~1e-3 at N = 1024 stratified: measured per-bounce ratio
  // within 0.02 of ρ.
  const double rho = 0.95, tol = 1e-3;
  const Mesh box = make_closed_box(2.0, 4);
  const std::vector<double> albedo(box.vertex_count(), rho);
  const Visibility vis(box);
  const SampleSet set = make_sample_set(0, 1024, 3);
  TransferSolver solver(box, albedo, set, &vis);
  const auto T0s = solver.shadowed(test_lesson(), true);
  const std::vector<double> T0 = solver.unshadowed(test_lesson());
  // Closed: almost no light gets in (rays from vertices on an edge can slip out between the
  // two walls they lie on: a small leak, see assignments/scenes/closed_box.json).
  std::printf("[stability] closed box: shadowed/unshadowed = %.2e (edge-vertex leak)\n",
              norm(T0s) / norm(T0));
  EXPECT_LT(norm(T0s), 0.01 * norm(T0));
  std::vector<double> prev = T0, sum = prev;
  int bounces = 0;
  double last_ratio = 0, inc = 1;
  for (int b = 1; b <= 1000 && inc >= tol; ++b) {
    auto Tb = solver.bounce(test_lesson(), prev, "bounce_" + std::to_string(b));
    last_ratio = norm(Tb) / norm(prev);
    for (size_t i = 0; i < sum.size(); ++i) sum[i] += Tb[i];
    inc = norm(Tb) / norm(sum);
    prev = std::move(Tb);
    bounces = b;
  }
  const double predicted = std::log(tol / (1 - rho)) / std::log(rho);
  const double missing = 1 - norm(sum) * (1 - rho) / norm(T0);
  std::printf(
      "[stability] closed box, albedo %.2f: increment < %.0e after %d bounces (geometric estimate "
      "%.0f), "
      "per-bounce ratio %.4f, still missing %.1f%% of the converged sum\n",
      rho, tol, bounces, predicted, last_ratio, 100 * missing);
  EXPECT_NEAR(last_ratio, rho, 0.02);
  EXPECT_NEAR(bounces, predicted, 0.1 * predicted);
  EXPECT_NEAR(missing, std::pow(rho, bounces + 1), 0.01);
}

TEST(Interreflection, AlbedoOneRejectedByTheSceneParser) {
  for (double a : {1.0, 1.5}) {
    const nlohmann::json j = {{"envmap", {{"procedural", "constant"}}},
                              {"materials", {{"white", {{"type", "diffuse"}, {"albedo", a}}}}},
                              {"objects", {{{"primitive", "sphere"}, {"material", "white"}}}}};
    try {
      parse_scene(j, "room.json", "");
      FAIL() << "albedo " << a << " accepted";
    } catch (const InputError& e) {
      EXPECT_EQ(e.field(), "/materials/white/albedo");
      EXPECT_NE(std::string(e.what()).find("[0, 1)"), std::string::npos) << e.what();
    }
  }
}

/// Shadowed transfer of a sphere on a plane, after the mesh positions are mapped by p → s·p + t.
std::vector<double> sphere_on_plane_transfer(double scale, glm::dvec3 shift, int order = 2) {
  Mesh m = make_sphere_on_plane(1.0, 6.0, 8, 16, 8);
  for (auto& p : m.positions) p = glm::vec3(glm::dvec3(p) * scale + shift);
  const std::vector<double> albedo(m.vertex_count(), 0.7);
  const Visibility vis(m);
  const SampleSet set = make_sample_set(order, 256, 5);
  TransferSolver solver(m, albedo, set, &vis);
  return solver.shadowed(test_lesson(), false);
}

TEST(Geometry, FarAwayAndTinyMeshesGiveTheSameTransfer) {
  // Transfer is invariant under translation and uniform scale; visibility.h recentres the BVH
  // and scales the ray offset with the diagonal, so only a few rays at grazing contact may
  // differ (float positions of 1e5 carry ~1e-2 absolute rounding: <1% of this unit mesh).
  const auto ref = sphere_on_plane_transfer(1.0, {0, 0, 0});
  for (auto [s, t] : {std::pair<double, glm::dvec3>{1.0, {1e5, 1e5, -1e5}},
                      {1e-4, {0, 0, 0}},
                      {1e-4, {3, 0, 0}}}) {
    const auto T = sphere_on_plane_transfer(s, t);
    for (double v : T) ASSERT_TRUE(std::isfinite(v));
    const double e = relative_rms_error(T, ref);
    std::printf("[stability] scale %.0e, shift %.0e: transfer differs by %.2e (relative RMS)\n", s,
                t.x, e);
    EXPECT_LT(e, 2e-2);
  }
}

TEST(Geometry, ZeroAreaTrianglesAndDuplicatedVertices) {
  Mesh m = make_plane(2.0, 4);
  const size_t n0 = m.vertex_count();
  // Duplicate every vertex (unreferenced copies), and add degenerate triangles: a repeated
  // index, and three collinear points.
  for (size_t i = 0; i < n0; ++i) {
    m.positions.push_back(m.positions[i]);
    m.normals.push_back(m.normals[i]);
    m.vertex_material.push_back(0);
  }
  m.indices.insert(m.indices.end(), {0, 0, 1, 0, 1, 2});  // 0,1,2 lie on one grid row
  const MeshStats st = validate_mesh(m);
  EXPECT_EQ(st.zero_area_triangles, 2u);
  const Visibility vis(m);
  const SampleSet set = make_sample_set(2, 256, 1);
  TransferSolver solver(m, std::vector<double>(m.vertex_count(), 0.5), set, &vis);
  const auto T = solver.shadowed(test_lesson(), false);
  const auto U = solver.unshadowed(test_lesson());
  for (size_t i = 0; i < T.size(); ++i) ASSERT_TRUE(std::isfinite(T[i]));
  // A flat plane does not shadow itself: shadowed == unshadowed for every vertex.
  EXPECT_LT(relative_rms_error(T, U), 1e-12);
}

TEST(Geometry, ThinOccluderJustAboveTheFloorStillShadows) {
  // A 1×1 sheet 1e-3 above a 4×4 floor: 1e-3 is ~50x the ray offset (1.5e-5·diagonal,
  // visibility.h), so the floor vertex under the sheet's centre must be almost fully shadowed
  // (sheet half-width 0.5 at height 1e-3: it covers all but ~0.2% of the projected hemisphere).
  Mesh floor = make_plane(4.0, 8);
  Mesh sheet = make_plane(1.0, 2);
  for (auto& p : sheet.positions) p.y += 1e-3f;
  for (auto& n : sheet.normals) n = -n;  // facing down (winding does not matter for rays)
  floor.append(sheet);
  const Visibility vis(floor);
  const SampleSet set = make_sample_set(0, 1024, 2);
  TransferSolver solver(floor, std::vector<double>(floor.vertex_count(), 0.8), set, &vis);
  const auto T = solver.shadowed(test_lesson(), false);
  const auto U = solver.unshadowed(test_lesson());
  const size_t centre = 4 * 9 + 4;  // grid vertex (4, 4) of the 9×9 floor: the origin
  ASSERT_NEAR(floor.positions[centre].x, 0.0f, 1e-6f);
  ASSERT_NEAR(floor.positions[centre].z, 0.0f, 1e-6f);
  EXPECT_LT(T[centre], 0.01 * U[centre]);
  EXPECT_GT(T[0], 0.9 * U[0]);  // a corner of the floor, far from the sheet, is lit
}

TEST(Orders, OrderZeroTransferOfAPlane) {
  // T_00 = (ρ/π) ∫ max(0, cosθ) Y00 dω = ρ · Y00 = ρ · 0.282095 (∫cos = π); MC at 1024
  // stratified samples: ~1e-3 relative.
  const Mesh m = make_plane(1.0, 1);
  const SampleSet set = make_sample_set(0, 1024, 1);
  TransferSolver solver(m, std::vector<double>(m.vertex_count(), 0.5), set, nullptr);
  for (double t : solver.unshadowed(test_lesson()))
    EXPECT_NEAR(t, 0.5 * 0.28209479177387814, 2e-3 * 0.5 * 0.2821);
}

TEST(NanGuard, TransferStageNamesVertexAndCoefficient) {
  const Mesh m = make_sphere_on_plane(1.0, 4.0, 4, 8, 4);
  const Visibility vis(m);
  const SampleSet set = make_sample_set(1, 64, 1);
  TransferSolver solver(m, std::vector<double>(m.vertex_count(), 0.5), set, &vis);
  try {
    solver.shadowed(nan_lesson(7), false);
    FAIL() << "NaN left the shadowed stage";
  } catch (const NumericError& e) {
    const std::string w = e.what();
    EXPECT_NE(w.find("transfer_shadowed"), std::string::npos) << w;
    EXPECT_NE(w.find("vertex 7"), std::string::npos) << w;
    EXPECT_NE(w.find("coefficient 0"), std::string::npos) << w;
  }
}

TEST(NanGuard, PrecomputeDriverStopsAtTheStage) {
  PrecomputeInputs in;
  in.lesson = nan_lesson(3);
  in.mesh = make_sphere_on_plane(1.0, 4.0, 4, 8, 4);
  in.albedo.assign(in.mesh.vertex_count(), 0.5);
  in.env = make_procedural_envmap("sky", 4, {});
  in.prt.modes = {TransferMode::Shadowed};
  in.prt.samples = 64;
  PrecomputeOptions opt;
  opt.use_cache = false;
  EXPECT_THROW(
      {
        try {
          run_precompute(in, opt);
        } catch (const NumericError& e) {
          EXPECT_NE(std::string(e.what()).find("vertex 3"), std::string::npos) << e.what();
          throw;
        }
      },
      NumericError);
}

TEST(NanGuard, LightStageAndEnvmapInputNameWhere) {
  // A lesson whose projection yields Inf: compute_light names the stage and the coefficient.
  Lesson bad = test_lesson();
  bad.project_light = [](const EnvMap&, int, double* out) { out[4 * 3 + 1] = INFINITY; };
  try {
    compute_light(bad, make_procedural_envmap("constant", 2, {}), 2);
    FAIL() << "Inf left the light stage";
  } catch (const NumericError& e) {
    const std::string w = e.what();
    EXPECT_NE(w.find("light"), std::string::npos) << w;
    EXPECT_NE(w.find("coefficient 4"), std::string::npos) << w;
  }
  // A NaN texel in an input map is rejected by the loader's validation, naming the field.
  std::vector<float> rgb(4 * 2 * 3, 1.0f);
  rgb[5] = std::nanf("");
  try {
    validate_radiance("bad.exr", rgb, {});
    FAIL() << "NaN texel accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "pixels");
    EXPECT_NE(std::string(e.what()).find("NaN"), std::string::npos) << e.what();
  }
  // A NaN vertex position is rejected by mesh validation.
  Mesh m = make_plane(1.0, 1);
  m.positions[2].y = std::nanf("");
  EXPECT_THROW(validate_mesh(m), InputError);
}

}  // namespace
}  // namespace prt
