// prtlab/apps/common/hybrid_truth.h — the per-pixel truth the report's hybrid section and the
// hybrid lecture demos compare with (docs/hybrid.md).
//
// The brute force with visibility (analysis/pixel_reference.h) over env, evaluated as the sum of
// two exact parts of the same integral (it is linear in L): the brute force over the residual of
// extract_lights(count = 4), resampled to a 32² cubemap (the residual is smooth: its suns are
// gone), plus the brute force over every texel the extraction changed, at the map's own
// resolution (L − L_res there: the suns, texel by texel). All texels at full resolution would
// cost a 1024×512 map's half a million shadow rays per pixel.
#pragma once

#include <vector>

#include <glm/vec3.hpp>

#include "analysis/pixel_reference.h"
#include "envmap/envmap.h"
#include "transfer/lesson_table.h"
#include "visibility/visibility.h"

namespace prt {

/// Σ (ρ/π)(L − L_res) ΔΩ V (n·ω)⁺ over the texels where env and residual differ, per pixel.
std::vector<glm::dvec3> changed_texels_pixels(const std::vector<PixelSurface>& px,
                                              const EnvMap& env, const EnvMap& residual,
                                              const Visibility& vis);

/// The truth above, per pixel (0 where nothing was hit). The split is the lesson's (Part 7,
/// lights/light_extraction.h); the sum is exact whatever it cut out, the residual's share and
/// the changed texels' add up to env.
std::vector<glm::dvec3> hybrid_truth_pixels(const Lesson& lesson,
                                            const std::vector<PixelSurface>& px, const EnvMap& env,
                                            const Visibility& vis);

}  // namespace prt
