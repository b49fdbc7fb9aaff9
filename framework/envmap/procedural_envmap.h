// prtlab/envmap/procedural_envmap.h — deterministic environment maps made in code.
//
// Each map is a radiance function L(ω) (linear RGB) baked into a cubemap of res² texels per
// face or a lat-long map of 4res × 2res, each texel the solid-angle-weighted mean of 4×4
// sub-samples (envmap_convert.h explains the weighting) — so hard-edged lights keep their
// power to within a few percent at modest resolution. Same name + params + res → same bytes.
//
// Directions of lights are given by elevation (degrees above the horizon, +Y up) and azimuth
// (degrees from −Z towards +X): az 0 = −Z, 90 = +X, 180 = +Z, −90 = −X, so that in the lat-long
// image u = 0.5 + az/360 (envmap.h):  ω = (cos el · sin az, sin el, −cos el · cos az).
//
// Maps and parameters (params: numbers only, as EnvSpec::params in scene/scene.h). Unknown
// names → InputError(file, "/envmap/params/<name>", …); intensities must be ≥ 0.
//   constant       r, g, b = 1, 1, 1                     uniform radiance
//   sky            zenith_r/g/b = 0.3, 0.5, 1.0           sky radiance straight up
//                  horizon_r/g/b = 0.9, 0.95, 1.0         sky radiance at the horizon;
//                                                         above it L = horizon + (zenith −
//                                                         horizon)·ω_y
//                  ground_r/g/b = 0.25, 0.22, 0.2         uniform radiance below the horizon
//                  sun_elevation_deg = 35, sun_azimuth_deg = 30
//                  sun_radius_deg = 3 (angular radius, in (0, 90])
//                  sun_intensity = 100                    radiance of the sun disc (white), added
//                                                         on top; its power is ≈ I·2π(1 − cos r)
//   studio         background = 0.03                      grey everywhere
//                  key = 10   rectangle, az 45°, el 30°, 24° × 16° (in its own tangent plane)
//                  fill = 3   disc, az −70°, el 10°, radius 15°
//                  rim = 6    rectangle, az 180°, el 45°, 40° × 6° (a strip behind)
//                  (each value the white radiance of that light, added to the background)
//   colored-faces  intensity = 1: each cube face one colour, for face-convention tests:
//                  +X red (1,0,0), −X cyan (0,1,1), +Y green (0,1,0), −Y magenta (1,0,1),
//                  +Z blue (0,0,1), −Z yellow (1,1,0) — each colour pair is complementary,
//                  so an X/Y/Z or sign mix-up changes a channel.
#pragma once

#include <functional>
#include <map>
#include <string>
#include <vector>

#include <glm/vec3.hpp>

#include "envmap/envmap.h"
#include "envmap/envmap_convert.h"

namespace prt {

// RadianceFn (L(ω), linear RGB) is declared in envmap_convert.h, beside the bakers.

/// Bake `fn` into a cubemap (res² per face) or a lat-long map (4res × 2res) with ss×ss
/// Jacobian-weighted sub-samples per texel (bake_cubemap / bake_latlong of envmap_convert.h).
/// source names the map ("procedural:sky").
EnvMap bake_envmap(const RadianceFn& fn, EnvLayout layout, int res, int supersample,
                   std::string source);

/// The named map (table above). res in [1, 4096], else InputError(file, "/envmap/resolution").
/// file_for_errors: the scene file, for the messages ("" if none).
EnvMap make_procedural_envmap(const std::string& name, int res,
                              const std::map<std::string, double>& params,
                              EnvLayout layout = EnvLayout::Cubemap,
                              const std::string& file_for_errors = "");

/// The names make_procedural_envmap accepts: constant, sky, studio, colored-faces.
std::vector<std::string> procedural_envmap_names();

/// The radiance function behind a named map (params checked as above), for tests and for
/// rendering a reference background without texels.
RadianceFn procedural_radiance(const std::string& name, const std::map<std::string, double>& params,
                               const std::string& file_for_errors = "");

/// A test map whose radiance in all three channels is the real SH basis function Y_l^m(ω)
/// (sh/sh.h conventions) at each texel centre — signed values, so it bypasses the negative
/// check of exr_io.h; for projection tests only (its projection is ≈ the unit vector e_k).
EnvMap sh_basis_envmap(int res, int l, int m);

}  // namespace prt
