// prtlab/envmap/envmap_convert.h — baking a radiance function into a cubemap or lat-long map,
// and resampling between the two layouts (a bake of the source's bilinear lookup).
//
// Each destination texel is the average of ss×ss sub-samples on a regular grid inside it
// (ss = supersample ≥ 1; ss = 1 is the texel centre), each read from the source with
// the radiance function (EnvMap::lookup_bilinear when resampling) and weighted by the solid-angle
// Jacobian at the sub-sample:
//   lat-long destination: sin θ           (dΩ = sin θ dθ dφ)
//   cube destination:     (1+x²+y²)^{−3/2} (dΩ on the face plane, texel_weights.h)
// so that a sub-texel-sized light keeps its power when ss is large enough to resolve it.
// Bilinear reads blur by up to one source texel; a light at direction d stays centred on d
// (within one destination texel). Use ss ≈ ceil(source texel density / destination texel
// density) when shrinking, to avoid dropping small bright lights between samples.
// Conversions go through directions only (cube_faces.h and the lat-long formulas of envmap.h),
// so they inherit those conventions and cannot invent a third one.
#pragma once

#include <functional>
#include <string>

#include <glm/vec3.hpp>

#include "envmap/envmap.h"

namespace prt {

/// L(ω) for a unit direction ω, linear RGB. The bakes call it from several threads at once
/// (core/parallel.h, rows in parallel): it must not write shared state.
using RadianceFn = std::function<glm::dvec3(const glm::dvec3&)>;

/// `fn` baked into a cubemap with face_res² texels per face (ss×ss weighted sub-samples per
/// texel, as above). source names the map ("procedural:sky", or the resampled file).
EnvMap bake_cubemap(int face_res, int supersample, const RadianceFn& fn, std::string source);
/// `fn` baked into a width×height lat-long map (ss×ss weighted sub-samples per texel).
EnvMap bake_latlong(int width, int height, int supersample, const RadianceFn& fn,
                    std::string source);

/// `src` (either layout) resampled to a width×height lat-long map.
EnvMap resample_to_latlong(const EnvMap& src, int width, int height, int supersample = 1);
/// `src` (either layout) resampled to a cubemap with face_res² texels per face.
EnvMap resample_to_cubemap(const EnvMap& src, int face_res, int supersample = 1);

}  // namespace prt
