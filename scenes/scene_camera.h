// The camera of a scene at an animation frame: the eye turned by the turntable and the OpenGL
// view-projection (gluPerspective + gluLookAt, clip z in [-1, 1]) for a viewport's aspect ratio.
// The rasterizing scene renderer and the ray-marched reference both take their camera from here, so
// their pixels see the same rays.
#pragma once

#include <glm/glm.hpp>

#include "scenes/scene.h"

namespace knurl {

// Frame f turns the eye about the target by 360 degrees * f / frame_count; frame 0 (or a scene
// without turntable) is the scene's own eye.
glm::vec3 EyeAtFrame(const Scene& scene, int frame);
glm::mat4 ViewProjectionAtFrame(const Scene& scene, int width, int height, int frame);

}  // namespace knurl
