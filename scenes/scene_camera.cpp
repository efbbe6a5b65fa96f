#include "scenes/scene_camera.h"

#include <glm/gtc/matrix_transform.hpp>
#include <numbers>

namespace knurl {

glm::vec3 EyeAtFrame(const Scene& scene, int frame) {
  const CameraSettings& c = scene.camera;
  if (!scene.turntable.enabled || frame == 0) return c.eye;
  const float angle =
      2.0f * std::numbers::pi_v<float> * static_cast<float>(frame) / scene.turntable.frame_count;
  const glm::mat4 rotation = glm::rotate(glm::mat4(1.0f), angle, scene.turntable.axis);
  return c.target + glm::vec3(rotation * glm::vec4(c.eye - c.target, 0.0f));
}

glm::mat4 ViewProjectionAtFrame(const Scene& scene, int width, int height, int frame) {
  const CameraSettings& c = scene.camera;
  const glm::mat4 projection = glm::perspective(
      glm::radians(c.fov_y_degrees), static_cast<float>(width) / height, c.near_plane, c.far_plane);
  return projection * glm::lookAt(EyeAtFrame(scene, frame), c.target, c.up);
}

}  // namespace knurl
