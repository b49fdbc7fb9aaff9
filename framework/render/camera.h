// prtlab/render/camera.h — the scene camera as Vulkan matrices.
//
// View: glm::lookAt (right-handed, the camera looks down its −Z). Projection: perspective with
// a *vertical* field of view fov_deg, depth mapped to [0, 1] (Vulkan, glm's *_ZO form, so no
// GLM_FORCE_DEPTH_ZERO_TO_ONE macro has to agree across translation units) and Y flipped,
// because Vulkan's framebuffer y grows downwards: row 0 of the image is the top of the view.
// A pixel (x, y) of a W×H image looks along
//   d ∝ forward + (2(x+½)/W − 1)·tan(fov/2)·(W/H)·right − (2(y+½)/H − 1)·tan(fov/2)·up'
// with up' = right × forward (tests use this formula to check the background independently).
#pragma once

#include <glm/mat4x4.hpp>

#include "scene/scene.h"

namespace prt {

/// Near and far planes chosen from the scene size: near = 1e-3·far, far = 100·radius.
struct CameraClip {
  float near_plane = 0.01f, far_plane = 100.0f;
};
CameraClip camera_clip_for(const Camera& cam, double scene_radius);

glm::mat4 camera_view(const Camera& cam);
glm::mat4 camera_projection(const Camera& cam, int width, int height, const CameraClip& clip);
/// inverse(projection · rotation part of view): maps NDC (x, y, 1, 1) to a world direction.
glm::mat4 camera_ray_from_ndc(const Camera& cam, int width, int height);

}  // namespace prt
