// prtlab/envmap/envmap_convert.h — resampling between cubemap and lat-long layouts.
//
// Each destination texel is the average of ss×ss sub-samples on a regular grid inside it
// (ss = supersample ≥ 1; ss = 1 is the texel centre), each read from the source with
// EnvMap::lookup_bilinear and weighted by the solid-angle Jacobian at the sub-sample:
//   lat-long destination: sin θ           (dΩ = sin θ dθ dφ)
//   cube destination:     (1+x²+y²)^{−3/2} (dΩ on the face plane, texel_weights.h)
// so that a sub-texel-sized light keeps its power when ss is large enough to resolve it.
// Bilinear reads blur by up to one source texel; a light at direction d stays centred on d
// (within one destination texel). Use ss ≈ ceil(source texel density / destination texel
// density) when shrinking, to avoid dropping small bright lights between samples.
// Conversions go through directions only (cube_faces.h and the lat-long formulas of envmap.h),
// so they inherit those conventions and cannot invent a third one.
#pragma once

#include "envmap/envmap.h"

namespace prt {

/// `src` (either layout) resampled to a width×height lat-long map.
EnvMap resample_to_latlong(const EnvMap& src, int width, int height, int supersample = 1);
/// `src` (either layout) resampled to a cubemap with face_res² texels per face.
EnvMap resample_to_cubemap(const EnvMap& src, int face_res, int supersample = 1);

}  // namespace prt
