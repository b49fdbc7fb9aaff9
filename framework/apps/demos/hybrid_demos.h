// prtlab/apps/demos/hybrid_demos.h — the lecture's "industrial solution" to environment shadows
// as two `prtlab demo` figures (docs/lecture-demos.md, docs/hybrid.md):
//
//   hybrid-shadow      one shadow from the brightest light: PRT alone / the hybrid (PRT of the
//                      residual + the sun, shadow-mapped) / the truth side by side, order 2, with
//                      each one's relative RMS error against the truth
//   shadow-map-cost    shadow maps cost linearly in #lights: frame time at 1280×720 and error
//                      against k = 0…4 lights, as cost_vs_lights.svg (+ .json)
//
// Scene: bunny_city (the scanned bunny under city.exr's sun) when `make models` and `make
// envmaps` put its files under assets/; else the default scene (a ball on a floor under the
// procedural sky's 4° sun: synthetic). The caption says which. Truth: apps/common/
// hybrid_truth.h. Images and frame times come from the renderer (apps/common/vulkan_frame.h:
// lavapipe here) when it is available, else the CPU (hybrid_reference.h, shadow rays) and no
// frame time; the errors are of the images shown. Each demo also writes <name>.json: the numbers
// of its caption, for tests and for a lecture's own slides.
#pragma once

#include <string>

#include "apps/demos/lecture_demos.h"

namespace prt {

DemoResult demo_hybrid_shadow(const std::string& out, const std::string& root,
                              const Lesson& lesson);
DemoResult demo_shadow_map_cost(const std::string& out, const std::string& root,
                                const Lesson& lesson);

}  // namespace prt
