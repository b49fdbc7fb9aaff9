// prtlab report --out DIR [--quick] [--error-budget E] [--scene SCENE] [--no-html]
//
// Runs the sweeps of docs/report.md (framework/analysis/), writes DIR/data.json, then draws the
// plots and DIR/report.html with <repo>/.venv/bin/python tools/report/make_report.py DIR.
// Each section is timed and fails on its own: an exception in one (e.g. a student lesson that
// still has TODOs) is recorded in data.json under "errors" and the others still run.
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "analysis/error_metrics.h"
#include "apps/common/machine_info.h"
#include "apps/report/glossy_sweep.h"
#include "apps/report/hybrid_sweep.h"
#include "apps/report/report_sweeps.h"
#include "apps/report/scene_sweeps.h"
#include "cli/command.h"
#include "core/file_io.h"
#include "transfer/lesson_table.h"

namespace prt::cli {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

std::string shell_quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

int run_report(const Context& ctx, const std::vector<std::string>& argv) {
  Args args(argv, {"--out", "--error-budget", "--scene"}, {"--quick", "--no-html"});
  args.expect_positional(0, "no positional arguments");
  if (!args.has("--out")) throw UsageError{"missing --out DIR"};
  const double budget = args.get_double("--error-budget", 0.0);
  if (budget < 0) throw UsageError{"--error-budget must be > 0"};
  const std::string dir = args.get("--out");
  const std::string root = repo_root();
  const std::string scene = args.get("--scene", root + "/assignments/scenes/default.json");
  SweepOptions opt;
  opt.quick = args.has("--quick");
  make_directories(dir);

  json data = {{"prtlab_report", 1},
               {"quick", opt.quick},
               {"lesson", ctx.lesson.name},
               {"machine", machine_info()},
               {"sections", json::object()},
               {"errors", json::object()},
               {"section_seconds", json::object()}};
  auto section = [&](const char* name, const std::function<json()>& fn) {
    std::fprintf(stderr, "prtlab report: %s ...\n", name);
    Stopwatch sw;
    try {
      data["sections"][name] = fn();
    } catch (const std::exception& e) {
      data["errors"][name] = e.what();
      std::fprintf(stderr, "prtlab report: %s failed: %s\n", name, e.what());
    }
    data["section_seconds"][name] = sw.seconds();
  };
  Stopwatch total;
  section("quadrature", [&] { return sweep_quadrature(ctx.lesson, opt); });
  section("monte_carlo", [&] { return sweep_monte_carlo(opt); });
  section("irradiance", [&] {
    std::string note;
    const auto maps = report_envmaps(root, opt, &note);
    json j = sweep_irradiance(ctx.lesson, maps, opt);
    j["note"] = note;
    return j;
  });
  section("ringing", [&] { return sweep_ringing(opt); });
  section("precision", [&] { return sweep_precision(ctx.lesson, opt); });
  section("transfer", [&] { return sweep_transfer(ctx.lesson, opt); });
  section("image", [&] { return sweep_image(ctx.lesson, scene, opt, budget); });
  section("glossy", [&] { return sweep_glossy(ctx.lesson, opt); });
  section("hybrid",
          [&] {  // docs/hybrid.md: needs `make models envmaps`, else skipped with the reason
            return sweep_hybrid(ctx.lesson, root + "/assignments/scenes/bunny_city.json", opt);
          });
  section("scenes", [&] {
    std::vector<std::string> scenes;
    std::error_code ec;
    for (const auto& e : fs::directory_iterator(root + "/assignments/scenes", ec))
      if (e.path().extension() == ".json") scenes.push_back(e.path().string());
    std::sort(scenes.begin(), scenes.end());
    return scene_stages(ctx.lesson, scenes, opt);
  });
  data["total_seconds"] = total.seconds();
  write_file_atomic(dir + "/data.json", data.dump(1));
  std::printf("prtlab report: %s/data.json (%.1f s)\n", dir.c_str(), total.seconds());
  if (data["sections"].contains("image") && data["sections"]["image"].contains("error_budget")) {
    const json& b = data["sections"]["image"]["error_budget"];
    if (b.value("met", false))
      std::printf("  --error-budget %g: order %d, %d samples (error %.4g)\n", budget,
                  b["order"].get<int>(), b["samples"].get<int>(), b["error"].get<double>());
    else
      std::printf("  --error-budget %g: not met (%s)\n", budget, b.value("note", "").c_str());
  }

  if (args.has("--no-html")) return data["errors"].empty() ? 0 : 1;
  const std::string py = root + "/.venv/bin/python", script = root + "/tools/report/make_report.py";
  std::error_code ec;
  if (!fs::exists(py, ec)) {
    std::fprintf(stderr,
                 "prtlab report: %s not found (run `make setup`): plots and report.html skipped, "
                 "data.json kept\n",
                 py.c_str());
    return 1;
  }
  const std::string cmd = shell_quote(py) + " " + shell_quote(script) + " " + shell_quote(dir);
  const int rc = std::system(cmd.c_str());
  if (rc != 0) {
    std::fprintf(stderr, "prtlab report: make_report.py failed (status %d); data.json kept\n", rc);
    return 3;
  }
  std::printf("prtlab report: %s/report.html\n", dir.c_str());
  return data["errors"].empty() ? 0 : 1;
}

}  // namespace

Command command_report() {
  return {
      "report", "error-vs-time sweeps, stability figures -> DIR/data.json + report.html",
      "prtlab report --out DIR [--quick] [--error-budget E] [--scene SCENE] [--no-html]",
      "Runs the sweeps of docs/report.md: light projection vs resolution and MC samples,\n"
      "irradiance maps vs exact irradiance on every envmap (assets/envmaps/*.exr when present),\n"
      "ringing and windows, float vs double accumulation, transfer vs samples and bounces,\n"
      "PRT image vs per-pixel brute force for orders 1..8 (with the headless Vulkan frame\n"
      "time per order), brute force vs PRT per frame, glossy\n"
      "transfer matrices (error, precompute time and memory vs order), and\n"
      "the stages each shipped scene runs. Writes DIR/data.json, then the plots and\n"
      "DIR/report.html via .venv/bin/python tools/report/make_report.py DIR.\n"
      "  --quick           fewer, smaller points (about a minute)\n"
      "  --error-budget E  pick the smallest SH order, then sample count, with image error <= E\n"
      "  --scene SCENE     the scene of the image section (default "
      "assignments/scenes/default.json)\n"
      "  --no-html         data.json only\n"
      "Exit 1 if a section failed (its error is in data.json), 3 if the HTML step failed.",
      run_report};
}

}  // namespace prt::cli
