// prtlab demo --list | NAME --out DIR | all --out DIR: the lecture's figures as images with a
// caption each, and DIR/index.html (framework/apps/demos/lecture_demos.h; docs/lecture-demos.md).
// light-rotation also writes DIR/light-rotation.gif through <repo>/.venv/bin/python
// tools/report/make_gif.py when the venv exists (the PNG frames are written either way).
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "analysis/error_metrics.h"
#include "apps/common/machine_info.h"
#include "apps/demos/lecture_demos.h"
#include "cli/command.h"
#include "transfer/lesson_table.h"

namespace prt::cli {
namespace {

std::string quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

void make_gif(const std::string& root, const std::string& dir, const DemoResult& r) {
  const std::string py = root + "/.venv/bin/python";
  if (!std::filesystem::exists(py)) {
    std::fprintf(stderr, "prtlab demo: %s not found: %s.gif skipped (frames written)\n", py.c_str(),
                 r.name.c_str());
    return;
  }
  std::string cmd = quote(py) + " " + quote(root + "/tools/report/make_gif.py") + " " +
                    quote(dir + "/" + r.name + ".gif");
  for (const auto& f : r.images) cmd.append(" ").append(quote(dir + "/" + f));
  if (std::system(cmd.c_str()) != 0)
    std::fprintf(stderr, "prtlab demo: make_gif.py failed; frames kept\n");
}

int run_demo(const Context& ctx, const std::vector<std::string>& argv) {
  Args args(argv, {"--out"}, {"--list"});
  if (args.has("--list")) {
    for (const auto& d : lecture_demos()) std::printf("%-16s %s\n", d.name, d.summary);
    return 0;
  }
  args.expect_positional(1, "one demo NAME (or all; --list shows them)");
  if (!args.has("--out")) throw UsageError{"missing --out DIR"};
  const std::string name = args.positional()[0], dir = args.get("--out"), root = repo_root();
  std::vector<std::string> names;
  if (name == "all")
    for (const auto& d : lecture_demos()) names.push_back(d.name);
  else
    names.push_back(name);
  std::vector<DemoResult> results;
  for (const auto& n : names) {
    Stopwatch sw;
    DemoResult r = run_lecture_demo(n, dir, ctx.lesson, root);
    if (r.name == "light-rotation") make_gif(root, dir, r);
    std::printf("%-16s %5.1f s  %s\n", r.name.c_str(), sw.seconds(), r.caption.c_str());
    results.push_back(std::move(r));
  }
  write_demo_gallery(dir, results);
  std::printf("prtlab demo: %s/index.html\n", dir.c_str());
  return 0;
}

}  // namespace

Command command_demo() {
  return {"demo", "lecture figures as images + captions -> DIR/index.html",
          "prtlab demo --list | prtlab demo NAME|all --out DIR",
          "Reproduces the figures of the PRT lecture (docs/lecture-demos.md): SH basis lobes,\n"
          "envmap at orders 0..8, irradiance at orders 0/1/2 with RMS error, filtering by the\n"
          "cosine kernel, unshadowed/shadowed/interreflected, brute force vs PRT, light rotation.\n"
          "  --list     the demo names\n"
          "  --out DIR  where the PNGs and index.html go",
          run_demo};
}

}  // namespace prt::cli
