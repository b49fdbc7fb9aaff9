// prtlab render SCENE --prt DIR --out IMAGE: one headless frame of the scene (docs/cli.md).
//
// Reads the scene (mesh, envmap, camera, render settings), DIR/light.npy and
// DIR/transfer_<mode>.npy (and the glossy and hybrid arrays it needs, all from one generation
// of DIR: render/prt_arrays.h load_render_arrays), renders with the lesson's shader
// (render/renderer.h) and writes
//   .exr  linear radiance, float RGB (exposure is not applied: the numbers are the radiance)
//   .png  the tone map of image/tonemap.h with the exposure (--exposure, else the scene's)
// Same inputs → same bytes. --validate runs under VK_LAYER_KHRONOS_validation and fails
// (exit 3) on any validation message. A NaN or Inf pixel fails with exit 5 naming the first
// one, and nothing is written.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "cli/command.h"
#include "cli/render_args.h"
#include "core/error.h"
#include "core/file_io.h"
#include "core/limits.h"
#include "envmap/envmap_convert.h"
#include "image/exr_image.h"
#include "image/png_io.h"
#include "prtdir/prt_dir.h"
#include "render/prt_arrays.h"
#include "render/renderer.h"
#include "scene/scene.h"
#include "sh/sh_rotation.h"
#include "transfer/light_rotation.h"

namespace prt::cli {

std::string transfer_mode_arg(const Args& args, const Scene& scene) {
  if (!args.has("--mode")) return to_string(scene.prt.modes.front());
  const std::string m = args.get("--mode");
  for (TransferMode t :
       {TransferMode::Unshadowed, TransferMode::Shadowed, TransferMode::Interreflected})
    if (m == to_string(t)) return m;
  throw UsageError{"--mode: unknown transfer mode '" + m +
                   "' (expected unshadowed, shadowed or interreflected)"};
}

Shading hybrid_shading_arg(const Args& args) {
  const std::string m = args.get("--shading");
  if (m.empty() || m == "prt") return Shading::Prt;
  if (m == "hybrid") return Shading::Hybrid;
  if (m == "lights") return Shading::Lights;
  throw UsageError{"--shading: unknown shading '" + m + "' (expected prt, hybrid or lights)"};
}

void set_hybrid(HeadlessRenderer& renderer, const HybridArrays& h, const std::string& dir,
                const Scene& scene, const Mesh& mesh) {
  if (h.residual.empty())
    throw InputError(dir + "/meta.json", "files",
                     "--shading hybrid/lights needs DIR/lights.npy but precompute wrote none (" +
                         h.note +
                         "); set the scene's prt.lights (docs/hybrid.md) and re-run prtlab "
                         "precompute");
  renderer.set_lights(h.lights, h.residual, vertex_albedo(scene, mesh), h.source);
}

LightRotation lesson_light_rotation(const Lesson& lesson) {
  return [lesson](const glm::dmat3& R, int order, const double* in, double* out) {
    rotate_light_rgb(lesson, R, order, in, out);
  };
}

RendererOptions renderer_options(const Lesson& lesson, bool validate) {
  RendererOptions o;
  o.validate = validate;
  o.shaders = lesson_shader_library(lesson.name, lesson.shaders);
  o.rotate_light = lesson_light_rotation(lesson);
  return o;
}

namespace {

/// --latlong: the whole envmap as a lat-long panorama (envmap.h's convention: +Y at the top, u = 0
/// looking towards +Z), turned by the light rotation as the background is, so that every light
/// of the map is in view (a camera sees only part of the sky). Baked on the CPU: no GPU needed.
Image envmap_panorama(const EnvMap& env, int width, int height, const glm::dmat3& light_rotation) {
  const glm::dmat3 env_from_world = glm::transpose(light_rotation);  // L'(ω) = L(R⁻¹ω)
  const EnvMap pano = bake_latlong(
      width, height, 1,
      [&](const glm::dvec3& d) { return env.lookup_bilinear(env_from_world * d); }, env.source());
  Image img;
  img.width = width;
  img.height = height;
  img.rgb = pano.pixels();
  return img;
}

int run_render(const Context& ctx, const std::vector<std::string>& argv) {
  Args args(argv,
            {"--prt", "--out", "--width", "--height", "--mode", "--order", "--exposure",
             "--light-rotation", "--shading", "--lights"},
            {"--background-only", "--latlong", "--validate"});
  args.expect_positional(1, "one scene file");
  const std::string out = args.get("--out");
  if (out.empty()) throw UsageError{"--out IMAGE(.exr|.png) is required"};
  const bool exr = out.ends_with(".exr"), png = out.ends_with(".png");
  if (!exr && !png) throw UsageError{"--out must end in .exr or .png, got '" + out + "'"};
  check_output_path(out);  // a device or directory is refused before any work
  const bool latlong = args.has("--latlong");
  const bool background_only = args.has("--background-only") || latlong;
  if (!background_only && !args.has("--prt"))
    throw UsageError{"--prt DIR is required (the output of `prtlab precompute`)"};

  const Scene scene = load_scene(args.positional()[0]);
  FrameSettings f;
  f.camera = scene.camera;
  f.width =
      static_cast<int>(args.get_int("--width", latlong ? 1024 : scene.camera.width, 1, 16384));
  f.height = static_cast<int>(
      args.get_int("--height", latlong ? (f.width + 1) / 2 : scene.camera.height, 1, 16384));
  // The image is one EXR: within the limit any EXR read here has (core/limits.h). 16384 x 16384
  // passed the per-side bounds and failed in lavapipe (VK_ERROR_OUT_OF_DEVICE_MEMORY, exit 3).
  const uint64_t pixels = uint64_t(f.width) * uint64_t(f.height);
  if (pixels > limit_value(Limit::ImagePixels))
    throw UsageError{"--width x --height = " + std::to_string(f.width) + " x " +
                     std::to_string(f.height) + " = " + std::to_string(pixels) +
                     " pixels, more than one image may have: " + limit_note(Limit::ImagePixels)};
  f.order = static_cast<int>(args.get_int("--order", -1, 0, 100));
  f.background_only = background_only;
  f.shading = hybrid_shading_arg(args);
  f.lights = static_cast<int>(args.get_int("--lights", -1, 0, 4));
  const glm::dvec3 deg = args.get_angles_deg("--light-rotation", scene.render.light_rotation_deg);
  f.light_rotation = rotation_from_euler_xyz_deg(deg);
  const double exposure = args.get_double("--exposure", scene.render.exposure);
  if (!(std::fabs(exposure) <= 64))  // as the scene's render.exposure (docs/scenes.md)
    throw UsageError{"--exposure must be in [-64, 64] stops"};

  if (latlong) {
    const Image img =
        envmap_panorama(build_scene_envmap(scene), f.width, f.height, f.light_rotation);
    exr ? write_exr(out, img) : write_png(out, img, exposure);
    std::fprintf(stderr, "prtlab render: wrote %s (%dx%d, the whole envmap, lat-long)\n",
                 out.c_str(), f.width, f.height);
    return 0;
  }
  HeadlessRenderer renderer(renderer_options(ctx.lesson, args.has("--validate")));
  const EnvMap env = build_scene_envmap(scene);
  renderer.set_envmap(env);
  if (!background_only) {
    const Mesh mesh = build_scene_mesh(scene);
    renderer.set_mesh(mesh);
    // Every array from one generation of DIR, computed for this scene (prtdir/prt_dir.h):
    // diffuse, glossy (glossy materials only, docs/glossy.md) and the hybrid's (--shading).
    const std::string dir = args.get("--prt");
    const RenderArrays a =
        load_render_arrays(dir, transfer_mode_arg(args, scene), scene, mesh,
                           scene_keys(scene, mesh, env), f.shading != Shading::Prt);
    renderer.set_prt(a.prt);
    const GlossyRenderArrays& g = a.glossy;
    if (g.precision == GlossyPrecision::F16)  // bound as binary16 (docs/glossy.md#float16)
      renderer.set_glossy_f16(g.half_matrices, g.row_of_vertex, g.factors, g.bands, g.source);
    else if (!g.empty())
      renderer.set_glossy(g.matrices, g.row_of_vertex, g.factors, g.bands, g.source);
    if (f.shading != Shading::Prt) set_hybrid(renderer, a.hybrid, dir, scene, mesh);
  }
  const Image img = renderer.render(f);
  // Finite in, finite out: the inputs were checked at load (core/limits.h), so a NaN or Inf
  // pixel was computed here — by the lesson's shader, usually. Nothing is written (exit 5).
  for (size_t i = 0; i < img.rgb.size(); ++i)
    if (!std::isfinite(img.rgb[i])) {
      const size_t p = i / 3;
      throw NumericError("render", "pixel (" + std::to_string(p % size_t(img.width)) + ", " +
                                       std::to_string(p / size_t(img.width)) + ") channel " +
                                       "RGB"[i % 3] + " is " +
                                       (std::isnan(img.rgb[i]) ? "NaN" : "Inf") +
                                       " (x right, y down; " + out + " not written)");
    }
  if (exr)
    write_exr(out, img);
  else
    write_png(out, img, exposure);
  std::fprintf(stderr, "prtlab render: wrote %s (%dx%d, %s)\n", out.c_str(), f.width, f.height,
               renderer.device_name().c_str());
  return 0;
}

}  // namespace

Command command_render() {
  return {"render", "render a scene with its precomputed transfer (headless Vulkan)",
          "prtlab render SCENE --prt DIR --out IMAGE(.exr|.png) [--width W --height H --mode M "
          "--order K --exposure E --light-rotation X,Y,Z --shading S --lights K --background-only "
          "--latlong --validate]",
          "Reads DIR/light.npy and DIR/transfer_<mode>.npy (from `prtlab precompute`), renders\n"
          "the scene's mesh with the lesson's PRT shader (shaders/prt_diffuse.glsl; the env\n"
          "PRTLAB_SHADER_DIR overrides the directory) over the envmap background, and writes\n"
          "  .exr  linear radiance (float RGB; --exposure is not applied)\n"
          "  .png  8-bit sRGB after exposure and clamp (image/tonemap.h)\n"
          "--width/--height   image size (default: the scene camera's)\n"
          "--mode M           unshadowed | shadowed | interreflected (default: the scene's first)\n"
          "--order K          use only SH bands 0..K ((K+1)^2 coefficients) of the data\n"
          "--shading S        prt (default) | hybrid: PRT of DIR/light_residual.npy + the\n"
          "                   lights of DIR/lights.npy with shadow maps | lights: those alone\n"
          "                   (docs/hybrid.md; lights turn with --light-rotation)\n"
          "--lights K         hybrid/lights: the first K lights only (default: all)\n"
          "--exposure E       stops, PNG only (default: the scene's render.exposure)\n"
          "--light-rotation X,Y,Z  degrees, R = Rz*Ry*Rx turns light and background\n"
          "                   (default: the scene's render.light_rotation_deg)\n"
          "--background-only  the envmap only, as the camera sees it (no --prt needed)\n"
          "--latlong          the whole envmap as a lat-long panorama, +Y at the top, turned by\n"
          "                   the light rotation (default 1024x512; no --prt, no GPU needed)\n"
          "--validate         Vulkan validation layer; any message fails the run (exit 3)\n"
          "Device: a discrete GPU if present, else lavapipe; PRTLAB_VK_DEVICE=<name part> picks.",
          run_render};
}

}  // namespace prt::cli
