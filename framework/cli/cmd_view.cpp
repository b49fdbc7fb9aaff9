// prtlab view SCENE [--prt DIR] [--prt-ref DIR] [--frames N --screenshot FILE.png]: the
// interactive viewer (viewer/viewer.h). --frames/--screenshot make it scriptable for tests
// (under `xvfb-run -a` on a machine without a display).
#include <string>
#include <vector>

#include "cli/command.h"
#include "transfer/lesson.h"
#include "viewer/viewer.h"

namespace prt::cli {
namespace {

int run_view(const std::vector<std::string>& argv) {
  Args args(argv, {"--prt", "--prt-ref", "--frames", "--screenshot"}, {"--validate"});
  args.expect_positional(1, "one scene file");
  ViewerOptions o;
  o.scene = args.positional()[0];
  o.prt_dir = args.get("--prt");
  o.prt_ref_dir = args.get("--prt-ref");
  if (!o.prt_ref_dir.empty() && o.prt_dir.empty())
    throw UsageError{"--prt-ref needs --prt (the student results to compare with)"};
  o.frames = static_cast<int>(args.get_int("--frames", 0, 0, 1000000));
  o.screenshot = args.get("--screenshot");
  if (!o.screenshot.empty() && o.frames == 0)
    throw UsageError{"--screenshot FILE.png needs --frames N (the frame to capture is the last)"};
  o.lesson_shader_dir = lesson().shader_dir;
  o.validate = args.has("--validate");
  return run_viewer(o);
}

}  // namespace

Command command_view() {
  return {"view", "interactive viewer (GLFW window, ImGui panel, shader hot reload)",
          "prtlab view SCENE [--prt DIR] [--prt-ref DIR] [--frames N --screenshot FILE.png] "
          "[--validate]",
          "--prt DIR        precomputed results (light.npy, transfer_<mode>.npy); without it the\n"
          "                 mesh is Lambert-shaded\n"
          "--prt-ref DIR    reference results: switch student / reference / difference\n"
          "--frames N       draw N frames, then exit; --screenshot FILE.png saves the last one\n"
          "Mouse: left drag orbit, wheel zoom, right drag rotate the light. Keys: P screenshot,\n"
          "R reload shaders, Esc quit. The lesson's shaders/prt_diffuse.glsl reloads on save.",
          run_view};
}

}  // namespace prt::cli
