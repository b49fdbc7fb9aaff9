// prtlab view SCENE [--prt DIR] [--prt-ref DIR] [--no-ui] [--frames N --screenshot FILE.png
// [--screenshot-after-reload FILE2.png]]: the interactive viewer (apps/viewer/viewer.h).
// --frames/--screenshot make it scriptable for tests (under `xvfb-run -a` on a machine without a
// display; apps/viewer/viewer_script.h); --screenshot-after-reload scripts the hot-reload loop.
#include <string>
#include <vector>

#include "apps/viewer/viewer.h"
#include "cli/command.h"
#include "cli/render_args.h"

namespace prt::cli {
namespace {

int run_view(const Context& ctx, const std::vector<std::string>& argv) {
  Args args(
      argv,
      {"--prt", "--prt-ref", "--frames", "--screenshot", "--screenshot-after-reload", "--shading"},
      {"--validate", "--no-ui"});
  args.expect_positional(1, "one scene file");
  ViewerOptions o;
  o.scene = args.positional()[0];
  o.prt_dir = args.get("--prt");
  o.prt_ref_dir = args.get("--prt-ref");
  if (!o.prt_ref_dir.empty() && o.prt_dir.empty())
    throw UsageError{"--prt-ref needs --prt (the student results to compare with)"};
  viewer::ViewerScript script;
  script.frames = static_cast<int>(args.get_int("--frames", 0, 0, 1000000));
  script.screenshot = args.get("--screenshot");
  if (!script.screenshot.empty() && script.frames == 0)
    throw UsageError{"--screenshot FILE.png needs --frames N (the frame to capture is the last)"};
  script.screenshot_after_reload = args.get("--screenshot-after-reload");
  if (!script.screenshot_after_reload.empty() && script.screenshot.empty())
    throw UsageError{
        "--screenshot-after-reload FILE2.png needs --frames N --screenshot FILE.png "
        "(the reload is waited for after that screenshot)"};
  o.shaders = lesson_shader_library(ctx.lesson.name, ctx.lesson.shaders);
  o.rotate_light = lesson_light_rotation(ctx.lesson);
  o.validate = args.has("--validate");
  o.show_panel = !args.has("--no-ui");
  if (args.has("--shading") && !parse_hybrid_mode(args.get("--shading"), &o.shading))
    throw UsageError{"--shading: unknown shading '" + args.get("--shading") +
                     "' (expected prt, hybrid or lights)"};
  return run_viewer(o, script.frames > 0 ? &script : nullptr);
}

}  // namespace

Command command_view() {
  return {"view", "interactive viewer (GLFW window, ImGui panel, shader hot reload)",
          "prtlab view SCENE [--prt DIR] [--prt-ref DIR] [--no-ui] [--frames N --screenshot "
          "FILE.png [--screenshot-after-reload FILE2.png]] [--shading S] [--validate]",
          "--prt DIR        precomputed results (light.npy, transfer_<mode>.npy); without it the\n"
          "                 mesh is Lambert-shaded\n"
          "--prt-ref DIR    reference results: switch student / reference / difference\n"
          "--no-ui          start with the panel hidden (H toggles it), e.g. for screenshots\n"
          "--shading S      start as prt (default) | hybrid | lights when DIR has lights.npy\n"
          "                 (docs/hybrid.md; L or the panel toggles)\n"
          "--frames N       draw N frames, then exit; --screenshot FILE.png saves the last one\n"
          "--screenshot-after-reload FILE2.png\n"
          "                 after that screenshot keep running until a shader reload compiles,\n"
          "                 save the first frame drawn with it, exit 0 (exit 1 if none within\n"
          "                 60 s; a failed compile is printed and waited out). For tests: point\n"
          "                 $PRTLAB_SHADER_DIR at a copy of the shaders and save into it\n"
          "Mouse: left drag orbit, wheel zoom, right drag rotate the light. Keys: P screenshot,\n"
          "R reload shaders and data, H hide/show the panel, L shading, Esc quit. The lesson's\n"
          "shaders/prt_diffuse.glsl reloads on save. The panel's frame time is the median\n"
          "interval of the last 60 frames (wall clock, not GPU time); the median is also\n"
          "printed on exit.",
          run_view};
}

}  // namespace prt::cli
